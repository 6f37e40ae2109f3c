#include "geometry/laplace_spectrum.h"

#include "core/error.h"
#include "core/random.h"
#include "geometry/laplacian.h"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <string>

namespace topomatch {
namespace {

constexpr int kBlock = 8;
// The shift s of L + s M on the unit-area mesh. lambda_1 * area is about 4-30 on real shapes, so
// the shifted operator's eigenvalues 1 / (lambda + s) put the constant mode far ahead (1 / s) and
// keep the factorisation positive definite with a condition number near lambda_max / s.
constexpr double kShift = 1e-2;
constexpr int kMaxRestarts = 200;

void fill_random(Eigen::Ref<Eigen::VectorXd> x, uint64_t& state) {
  for (Eigen::Index i = 0; i < x.size(); ++i)
    x[i] = static_cast<double>(splitmix64_next(state) >> 11) * 0x1p-52 - 1.0;  // uniform in [-1, 1)
}

uint32_t dense_limit(uint32_t count) {
  return std::max<uint32_t>(256, 2 * count);
}

uint32_t basis_limit(uint32_t count, uint32_t max_basis, uint32_t n) {
  uint64_t cap = max_basis ? max_basis : std::max<uint64_t>(5ull * count, count + 200ull);
  cap = (cap + kBlock - 1) / kBlock * kBlock;  // whole blocks, so every coupling is kept (64 bits: no wrap)
  return static_cast<uint32_t>(std::min<uint64_t>(cap, n));
}

// Orthonormalises x against Q's columns [from, to) (two passes of classical Gram-Schmidt, which
// is as accurate as modified Gram-Schmidt) and returns its norm before the final scaling.
double orthonormalise(const Eigen::MatrixXd& Q, Eigen::Index from, Eigen::Index to, Eigen::Ref<Eigen::VectorXd> x) {
  for (int pass = 0; pass < 2 && to > from; ++pass) {
    const Eigen::VectorXd h = Q.middleCols(from, to - from).transpose() * x;
    x.noalias() -= Q.middleCols(from, to - from) * h;
  }
  const double norm = x.norm();
  if (norm > 0) x /= norm;
  return norm;
}

struct Pairs {
  Eigen::VectorXd values;   // ascending lambda
  Eigen::MatrixXd vectors;  // compact rows, M-orthonormal
  uint32_t basis = 0;
};

Pairs dense_pairs(const Eigen::SparseMatrix<double>& L, const Eigen::VectorXd& m, uint32_t want) {
  const Eigen::MatrixXd A = Eigen::MatrixXd(L);
  const Eigen::MatrixXd B = m.asDiagonal().toDenseMatrix();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(A, B, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (solver.info() != Eigen::Success) fail(ErrorCode::kInvalidMesh, "Laplace spectrum: the dense eigensolver failed");
  Pairs p;
  p.values = solver.eigenvalues().head(want);
  p.vectors = solver.eigenvectors().leftCols(want);
  return p;
}

// Block Krylov iteration with Rayleigh-Ritz on the shift-inverted, symmetrised operator
// T = S (L + s M)^-1 S, S = M^1/2. Its largest eigenvalues theta are 1 / (lambda + s) for the
// smallest lambda, with eigenvectors S phi. The basis Q is orthonormal; H = Q^T T Q is filled a
// block column at a time from the projection the reorthogonalisation computes anyway. With the
// newest block's remainder R = T Q_k - Q H_k = Q_next C, a Ritz pair (theta, Q y) has the
// residual |C y_k| (y_k: y's rows of the last block), so convergence costs no extra products.
Pairs krylov_pairs(const Eigen::SparseMatrix<double>& L, const Eigen::VectorXd& m, uint32_t want,
                   const LaplaceSpectrumOptions& options) {
  const Eigen::Index n = m.size();
  Eigen::SparseMatrix<double> K = L;
  for (Eigen::Index i = 0; i < n; ++i) K.coeffRef(i, i) += kShift * m[i];
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(K);
  if (ldlt.info() != Eigen::Success)
    fail(ErrorCode::kInvalidMesh, "Laplace spectrum: the shifted cotangent Laplacian could not be factorised");
  const Eigen::VectorXd s = m.cwiseSqrt();
  const uint32_t cap = basis_limit(want, options.max_basis, static_cast<uint32_t>(n));

  Eigen::MatrixXd Q(n, cap);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(cap, cap);
  uint64_t rng = 0x6865617473706563ull;  // "heatspec"
  Eigen::Index filled = 0;
  // Appends up to `width` orthonormal columns: R's independent columns first (R is orthogonal
  // to the basis already, so only to each other), random ones after (to the whole basis).
  auto append = [&](const Eigen::MatrixXd* R, Eigen::Index width) {
    const Eigen::Index start = filled;
    if (R) {
      for (Eigen::Index c = 0; c < R->cols() && filled - start < width; ++c) {
        Q.col(filled) = R->col(c);
        const double scale = R->col(c).norm();
        if (scale > 0 && orthonormalise(Q, start, filled, Q.col(filled)) > 1e-10 * scale) ++filled;
      }
    }
    while (filled - start < width && filled < n) {
      fill_random(Q.col(filled), rng);
      if (orthonormalise(Q, 0, filled, Q.col(filled)) > 1e-8) ++filled;
    }
  };
  append(nullptr, std::min<Eigen::Index>(kBlock, cap));

  Eigen::Index done = 0;
  Eigen::Index first_check = std::min<Eigen::Index>(cap, 3 * static_cast<Eigen::Index>(want) + 2 * kBlock);
  // A full basis is compressed to its `keep` best Ritz vectors and the iteration goes on from
  // them (thick restart, as Krylov-Schur does): T Q' = Q' Theta + Q_next C S_last still holds,
  // and the next block's explicit projection fills H's coupling rows, so nothing else changes.
  const Eigen::Index keep = static_cast<Eigen::Index>(want) + (static_cast<Eigen::Index>(cap) - want - kBlock) / 2;
  int restarts = 0;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ritz;
  while (true) {
    const Eigen::Index b = filled - done;
    const Eigen::MatrixXd W = s.asDiagonal() * ldlt.solve(s.asDiagonal() * Q.middleCols(done, b));
    if (!W.allFinite()) fail(ErrorCode::kInvalidMesh, "Laplace spectrum: the shifted solve is not finite");
    const Eigen::MatrixXd P = Q.leftCols(filled).transpose() * W;
    H.block(0, done, filled, b) = P;
    H.block(done, 0, b, filled) = P.transpose();
    Eigen::MatrixXd R = W - Q.leftCols(filled) * P;
    R.noalias() -= Q.leftCols(filled) * (Q.leftCols(filled).transpose() * R);
    const Eigen::Index last = done;
    done = filled;

    const bool exhausted = filled == n;
    // No room for the next block (a basis as large as the mesh ends with a partial block instead).
    const bool full = !exhausted && cap - filled < kBlock && cap < n;
    Eigen::MatrixXd C;
    if (!exhausted && !full) {
      const Eigen::Index start = filled;
      append(&R, std::min<Eigen::Index>(kBlock, cap - filled));
      C = Q.middleCols(start, filled - start).transpose() * R;
    }
    // Rayleigh-Ritz costs O(basis^3), more than a block step, so it waits until the basis is
    // large enough to hold the pairs (measured: 216-240 vectors for 60 pairs on 5k-10k meshes).
    if (done >= static_cast<Eigen::Index>(want) && (done >= first_check || exhausted || full)) {
      ritz.compute(H.topLeftCorner(done, done));
      if (ritz.info() != Eigen::Success) fail(ErrorCode::kInternal, "Laplace spectrum: Rayleigh-Ritz failed");
      bool converged = true;
      if (!exhausted) {
        const Eigen::MatrixXd Cr = C.size() ? C : R.transpose() * R;  // basis full: |R y| via R^T R
        for (Eigen::Index i = done - want; i < done && converged; ++i) {
          const Eigen::VectorXd yk = ritz.eigenvectors().col(i).segment(last, b);
          const double residual = C.size() ? (Cr * yk).norm() : std::sqrt(std::max(0.0, yk.dot(Cr * yk)));
          converged = residual <= options.tolerance * std::abs(ritz.eigenvalues()[i]);
        }
      }
      if (converged) break;
    }
    if (full) {
      if (++restarts > kMaxRestarts)
        fail(ErrorCode::kInternal, "Laplace spectrum: " + std::to_string(want) + " eigenpairs did not converge in " +
                                       std::to_string(kMaxRestarts) + " restarts of a " + std::to_string(cap) +
                                       "-vector basis (raise max_basis)");
      const Eigen::MatrixXd kept = Q.leftCols(done) * ritz.eigenvectors().rightCols(keep);
      Q.leftCols(keep) = kept;
      H.setZero();
      H.topLeftCorner(keep, keep).diagonal() = ritz.eigenvalues().tail(keep);
      filled = done = keep;
      append(&R, kBlock);  // R is orthogonal to the old basis, so to its Ritz vectors
      first_check = 0;     // from here on every block is checked
    }
  }

  Pairs p;
  p.basis = static_cast<uint32_t>(done);
  p.values.resize(want);
  p.vectors.resize(n, want);
  for (uint32_t i = 0; i < want; ++i) {
    const Eigen::Index col = done - 1 - i;  // largest theta first: smallest lambda
    p.values[i] = 1.0 / ritz.eigenvalues()[col] - kShift;
    p.vectors.col(i) = (Q.leftCols(done) * ritz.eigenvectors().col(col)).cwiseQuotient(s);
  }
  return p;
}

}  // namespace

uint64_t laplace_spectrum_memory_estimate(uint64_t n, const LaplaceSpectrumOptions& options) {
  const uint64_t count = std::max<uint32_t>(options.count, 1);
  const uint64_t cap = std::min<uint64_t>(n, basis_limit(options.count, options.max_basis, UINT32_MAX));
  // basis, result vectors, a few blocks; the factor (AMD-ordered, about 30 entries a vertex on
  // meshes) and the Laplacian; H and the Ritz vectors of the projected problem.
  return 8 * n * (cap + count + 4 * kBlock) + 16 * 40 * n + 16 * cap * cap;
}

LaplaceSpectrum laplace_spectrum(const SurfaceMesh& mesh, const LaplaceSpectrumOptions& options) {
  if (options.count == 0) fail(ErrorCode::kInvalidArgument, "Laplace spectrum: count must be at least 1");
  if (!(options.tolerance > 0 && options.tolerance <= 1e-2))
    fail(ErrorCode::kInvalidArgument, "Laplace spectrum: tolerance must be in (0, 0.01]");
  if (options.max_basis != 0 && options.max_basis < static_cast<uint64_t>(options.count) + 2 * kBlock)
    fail(ErrorCode::kInvalidArgument, "Laplace spectrum: max_basis must be 0 or at least count + 16");
  if (mesh.n_faces() == 0) fail(ErrorCode::kEmptyMesh, "Laplace spectrum: the mesh has no faces");

  const uint32_t n = mesh.n_vertices();
  for (const Vec3& x : mesh.positions())
    if (!x.allFinite()) fail(ErrorCode::kInvalidMesh, "Laplace spectrum: a vertex position is not finite");
  // Degenerate triangles are left out of both operators: they have no area to carry heat, and
  // their bounded cotangents would make L indefinite once their lone vertices are dropped.
  const std::vector<double> mass = lumped_mass(mesh, true);
  double area = 0;
  for (double x : mass) area += x;
  if (!std::isfinite(area)) fail(ErrorCode::kInvalidMesh, "Laplace spectrum: the mesh area is not finite");
  if (!(area > 0)) fail(ErrorCode::kEmptyMesh, "Laplace spectrum: the mesh has zero area");

  // Vertices in no kept triangle have no mass and an empty row: left out.
  std::vector<int64_t> index(n, -1);
  std::vector<uint32_t> kept;
  for (uint32_t v = 0; v < n; ++v)
    if (mass[v] > 0) {
      index[v] = static_cast<int64_t>(kept.size());
      kept.push_back(v);
    }
  const uint32_t nk = static_cast<uint32_t>(kept.size());
  Eigen::VectorXd m(nk);
  for (uint32_t i = 0; i < nk; ++i) m[i] = mass[kept[i]] / area;
  const Eigen::SparseMatrix<double> full = cotangent_laplacian(mesh, true);
  Eigen::SparseMatrix<double> L(nk, nk);
  {
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(full.nonZeros());
    for (int k = 0; k < full.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(full, k); it; ++it)
        if (index[it.row()] >= 0 && index[it.col()] >= 0)
          entries.emplace_back(index[it.row()], index[it.col()], it.value());
    L.setFromTriplets(entries.begin(), entries.end());
  }
  if (!Eigen::MatrixXd::Map(L.valuePtr(), L.nonZeros(), 1).allFinite())
    fail(ErrorCode::kInvalidMesh, "Laplace spectrum: the cotangent Laplacian is not finite");

  const uint32_t want = std::min(options.count, nk);
  const Pairs p = nk <= dense_limit(want) ? dense_pairs(L, m, want) : krylov_pairs(L, m, want, options);

  LaplaceSpectrum out;
  out.area = area;
  out.basis = p.basis;
  out.mass.assign(n, 0.0);
  for (uint32_t i = 0; i < nk; ++i) out.mass[kept[i]] = m[i];
  out.values.resize(want);
  for (uint32_t i = 0; i < want; ++i) out.values[i] = std::max(0.0, p.values[i]);
  out.vectors = Eigen::MatrixXd::Zero(n, want);
  for (uint32_t i = 0; i < nk; ++i) out.vectors.row(kept[i]) = p.vectors.row(i);
  return out;
}

}  // namespace topomatch
