// laplace_spectrum: the smallest eigenpairs of L phi = lambda M phi on the unit-area mesh. Checked
// against the definition (residuals, M-orthonormality, unit mass) on the Krylov path, against an
// independent dense solve, against the continuous spectrum of the sphere (no member of a
// multiplet missed), for invariance under rigid motion and scaling, on several components and
// isolated vertices, on the dense small-mesh path (the regular tetrahedron's exact spectrum),
// for its errors, for determinism, and against scipy's eigsh on three TOSCA models. The synthetic
// meshes above 256 vertices take the Krylov path, the ones below the dense path.
#include "core/error.h"
#include "geometry/laplace_spectrum.h"
#include "geometry/laplacian.h"
#include "io/mesh_io.h"
#include "mesh/repair.h"
#include "mesh/surface_mesh.h"
#include "support/meshes.h"
#include "support/shared_data.h"
#include "synth/primitives.h"

#include "support/missing.h"
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace topomatch {
namespace {

using testing::kPi;
using testing::make_mesh;

// The soup with every position moved by x -> scale * R x + t.
TriangleSoup transformed(TriangleSoup soup, const Eigen::Matrix3d& R, const Vec3& t, double scale) {
  for (auto& p : soup.positions) {
    const Vec3 q = scale * (R * Vec3(p[0], p[1], p[2])) + t;
    p = {q.x(), q.y(), q.z()};
  }
  return soup;
}

// Both soups in one, b's vertices after a's.
TriangleSoup merged(const TriangleSoup& a, const TriangleSoup& b) {
  TriangleSoup out = a;
  const uint32_t base = static_cast<uint32_t>(a.positions.size());
  out.positions.insert(out.positions.end(), b.positions.begin(), b.positions.end());
  for (const auto& t : b.triangles) out.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return out;
}

// The soup's mesh with one more vertex, referenced by no triangle, inserted at index `at`.
SurfaceMesh with_isolated_vertex(const TriangleSoup& soup, uint32_t at) {
  std::vector<Vec3> p;
  for (const auto& q : soup.positions) p.emplace_back(q[0], q[1], q[2]);
  p.insert(p.begin() + at, Vec3(5.0, 5.0, 5.0));
  std::vector<std::array<uint32_t, 3>> triangles = soup.triangles;
  for (auto& t : triangles)
    for (uint32_t& v : t)
      if (v >= at) ++v;
  return SurfaceMesh::from_triangles(std::move(p), triangles);
}

ErrorCode error_code_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const Error& e) {
    return e.code();
  }
  ADD_FAILURE() << "no Error thrown";
  return ErrorCode{0};
}

double area_of(const SurfaceMesh& mesh) {
  double area = 0;
  for (double m : lumped_mass(mesh)) area += m;
  return area;
}

// max_ij |(Phi^T diag(mass) Phi - I)_ij|.
double orthonormality_error(const LaplaceSpectrum& s) {
  const Eigen::VectorXd m = Eigen::VectorXd::Map(s.mass.data(), static_cast<Eigen::Index>(s.mass.size()));
  const Eigen::MatrixXd G = s.vectors.transpose() * m.asDiagonal() * s.vectors;
  return (G - Eigen::MatrixXd::Identity(G.rows(), G.cols())).cwiseAbs().maxCoeff();
}

void expect_ascending_non_negative(const std::vector<double>& values) {
  for (size_t i = 0; i < values.size(); ++i) {
    EXPECT_GE(values[i], 0.0) << i;
    if (i > 0) {
      EXPECT_LE(values[i - 1], values[i]) << i;
    }
  }
}

// ||L phi_i - lambda_i M phi_i|| <= relative lambda_i ||M phi_i|| + 1e-10 for every pair, M the
// unit-area mass (the absolute term is for the zero eigenvalue: measured 6e-13 there).
void expect_small_residuals(const SurfaceMesh& mesh, const LaplaceSpectrum& s, double relative) {
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(mesh);
  const Eigen::VectorXd m = Eigen::VectorXd::Map(s.mass.data(), static_cast<Eigen::Index>(s.mass.size()));
  for (Eigen::Index i = 0; i < s.vectors.cols(); ++i) {
    const Eigen::VectorXd phi = s.vectors.col(i);
    const Eigen::VectorXd Mphi = m.cwiseProduct(phi);
    EXPECT_LE((L * phi - s.values[i] * Mphi).norm(), relative * s.values[i] * Mphi.norm() + 1e-10)
        << "pair " << i << ", lambda " << s.values[i];
  }
}

TEST(LaplaceSpectrum, pairs_satisfy_the_generalised_problem_on_a_capsule) {
  const SurfaceMesh mesh = make_mesh(capsule(0.6, 2.0, 40, 32, 10));
  ASSERT_GE(mesh.n_vertices(), 2000u);
  const LaplaceSpectrum s = laplace_spectrum(mesh);
  ASSERT_EQ(s.values.size(), 60u);
  ASSERT_EQ(s.vectors.rows(), mesh.n_vertices());
  ASSERT_EQ(s.vectors.cols(), 60);
  EXPECT_GT(s.basis, 0u);  // the Krylov path, not the dense one

  // The mass is lumped_mass on the unit-area mesh.
  const std::vector<double> mass = lumped_mass(mesh);
  const double area = area_of(mesh);
  EXPECT_NEAR(s.area, area, 1e-12 * area);
  ASSERT_EQ(s.mass.size(), mass.size());
  double total = 0;
  for (size_t v = 0; v < mass.size(); ++v) {
    EXPECT_NEAR(s.mass[v], mass[v] / area, 1e-15) << v;
    total += s.mass[v];
  }
  EXPECT_NEAR(total, 1.0, 1e-12);

  // The tolerance bounds the residual of the shift-inverted operator; in L - lambda M the
  // remainder, which lies in high-frequency directions, comes out 30-40 times larger (measured:
  // 1.4e-5 at tolerance 1e-6, 1.6e-8 at 1e-9, on the highest pairs; 1e-11 on the low ones).
  // 100 times the tolerance leaves room for that; a wrong pair is off by the spectral gap, 1e-2
  // and more. The tighter run shows the residual follows the tolerance.
  expect_small_residuals(mesh, s, 100 * 1e-6);
  LaplaceSpectrumOptions tight;
  tight.tolerance = 1e-9;
  expect_small_residuals(mesh, laplace_spectrum(mesh, tight), 100 * 1e-9);

  EXPECT_LT(orthonormality_error(s), 1e-8);  // measured 2e-14
  expect_ascending_non_negative(s.values);
  EXPECT_LT(s.values[0], 1e-8);
  EXPECT_GT(s.values[1], 1.0);
}

TEST(LaplaceSpectrum, agrees_with_a_dense_generalised_eigensolver) {
  // A torus: genus 1 and pairs of equal eigenvalues from its rotational symmetry.
  const SurfaceMesh mesh = make_mesh(torus(2.0, 0.7, 40, 20));
  ASSERT_GT(mesh.n_vertices(), 256u);  // past the dense limit: the Krylov path
  const LaplaceSpectrum s = laplace_spectrum(mesh);
  ASSERT_EQ(s.values.size(), 60u);
  EXPECT_GT(s.basis, 0u);

  const std::vector<double> mass = lumped_mass(mesh);
  const double area = area_of(mesh);
  Eigen::VectorXd m(mass.size());
  for (size_t v = 0; v < mass.size(); ++v) m[v] = mass[v] / area;
  const Eigen::MatrixXd A = Eigen::MatrixXd(cotangent_laplacian(mesh));
  const Eigen::MatrixXd B = m.asDiagonal().toDenseMatrix();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense(A, B, Eigen::EigenvaluesOnly | Eigen::Ax_lBx);
  ASSERT_EQ(dense.info(), Eigen::Success);
  // Relative, except near the zero eigenvalue (measured: 4e-12 at worst).
  for (int i = 0; i < 60; ++i) {
    const double want = std::max(0.0, dense.eigenvalues()[i]);
    EXPECT_NEAR(s.values[i], want, 1e-8 * std::max(want, 1.0)) << i;
  }
}

TEST(LaplaceSpectrum, sphere_multiplets_come_whole) {
  const SurfaceMesh mesh = make_mesh(icosphere(4));
  ASSERT_GE(mesh.n_vertices(), 2000u);
  const LaplaceSpectrum s = laplace_spectrum(mesh);
  ASSERT_EQ(s.values.size(), 60u);
  // Unit area: r^2 = 1 / (4 pi), so lambda_l = l (l + 1) / r^2 = 4 pi l (l + 1), 2l + 1 times;
  // the multiplet of l takes the indices l^2 .. (l+1)^2 - 1. Measured on this 2562-vertex
  // icosphere: every value lies below its exact one by 0.12% (l = 1) growing to 1.7% (l = 6), the
  // discretisation error of order (l h)^2, and a multiplet spreads over at most 0.7% (the
  // icosahedral symmetry splits l >= 3 into 3-, 4- and 5-fold groups). 2.5% allows for that,
  // while a missed member shifts the next multiplet's lowest value into the group, 30% (l = 6)
  // to 200% (l = 1) above it. The gap check catches the opposite, a value returned twice.
  for (uint32_t l = 0; l <= 6; ++l) {
    const double exact = 4.0 * kPi * l * (l + 1);
    double hi = 0;
    for (uint32_t i = l * l; i < (l + 1) * (l + 1); ++i) {
      hi = std::max(hi, s.values[i]);
      EXPECT_NEAR(s.values[i], exact, 0.025 * exact + 1e-8) << "l " << l << " index " << i;
    }
    EXPECT_GT(s.values[(l + 1) * (l + 1)], 1.2 * hi + 1.0) << "l " << l << ": more than 2l + 1 values";
  }
}

TEST(LaplaceSpectrum, values_are_invariant_under_rigid_motion_and_scaling) {
  const TriangleSoup soup = capsule(0.5, 1.5, 24, 12, 6);  // 554 vertices
  const LaplaceSpectrum ref = laplace_spectrum(make_mesh(soup));
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(-1.9, Vec3(0, 1, 0))).toRotationMatrix();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  // Rotated, translated, scaled up, and all three at once with a scale down.
  for (const TriangleSoup& copy : {transformed(soup, R, Vec3(0, 0, 0), 1.0), transformed(soup, I, Vec3(30, -12, 7), 1.0),
                                   transformed(soup, I, Vec3(0, 0, 0), 7.3), transformed(soup, R, Vec3(-4, 100, 2), 0.013)}) {
    const LaplaceSpectrum s = laplace_spectrum(make_mesh(copy));
    ASSERT_EQ(s.values.size(), ref.values.size());
    for (size_t i = 0; i < s.values.size(); ++i)
      EXPECT_NEAR(s.values[i], ref.values[i], 1e-6 * std::max(ref.values[i], 1.0)) << i;  // measured 4e-13
  }
}

TEST(LaplaceSpectrum, two_components_give_two_zero_eigenvalues) {
  const TriangleSoup a = icosphere(3, 1.0);
  const TriangleSoup b = transformed(icosphere(3, 0.5), Eigen::Matrix3d::Identity(), Vec3(4, 0, 0), 1.0);
  // 1284 vertices; the smaller sphere's lambda_1 on the unit-area union is 31.3.
  const SurfaceMesh mesh = make_mesh(merged(a, b));
  ASSERT_GT(mesh.n_vertices(), 256u);
  const LaplaceSpectrum s = laplace_spectrum(mesh);
  ASSERT_EQ(s.values.size(), 60u);
  EXPECT_LT(s.values[0], 1e-8);
  EXPECT_LT(s.values[1], 1e-8);
  EXPECT_GT(s.values[2], 1.0);
  expect_ascending_non_negative(s.values);
  EXPECT_LT(orthonormality_error(s), 1e-8);
  // The null space is spanned by the two components' indicator functions: both vectors are
  // constant on each sphere.
  const Eigen::Index na = static_cast<Eigen::Index>(a.positions.size());
  for (int i = 0; i < 2; ++i) {
    const Eigen::VectorXd phi = s.vectors.col(i);
    const Eigen::VectorXd pa = phi.head(na), pb = phi.tail(phi.size() - na);
    EXPECT_LT(pa.maxCoeff() - pa.minCoeff(), 1e-6 * phi.cwiseAbs().maxCoeff()) << i;
    EXPECT_LT(pb.maxCoeff() - pb.minCoeff(), 1e-6 * phi.cwiseAbs().maxCoeff()) << i;
  }
}

TEST(LaplaceSpectrum, isolated_vertex_gets_no_mass_and_a_zero_row) {
  // On the Krylov path (an icosphere) and on the dense one (a tetrahedron).
  for (const TriangleSoup& soup : {icosphere(3), tetrahedron()}) {
    const LaplaceSpectrum ref = laplace_spectrum(make_mesh(soup));
    const uint32_t at = static_cast<uint32_t>(soup.positions.size() / 2);
    const SurfaceMesh mesh = with_isolated_vertex(soup, at);
    ASSERT_EQ(mesh.n_vertices(), soup.positions.size() + 1);
    ASSERT_TRUE(mesh.is_isolated(Vertex(at)));
    const LaplaceSpectrum s = laplace_spectrum(mesh);
    ASSERT_EQ(s.values.size(), ref.values.size());
    ASSERT_EQ(s.vectors.rows(), mesh.n_vertices());
    EXPECT_EQ(s.mass[at], 0.0);
    EXPECT_TRUE((s.vectors.row(at).array() == 0.0).all());
    EXPECT_NEAR(s.area, ref.area, 1e-12 * ref.area);
    EXPECT_LT(orthonormality_error(s), 1e-8);
    for (size_t i = 0; i < s.values.size(); ++i)
      EXPECT_NEAR(s.values[i], ref.values[i], 1e-8 * std::max(ref.values[i], 1.0)) << i;
  }
}

TEST(LaplaceSpectrum, tetrahedron_gives_its_four_exact_pairs) {
  const LaplaceSpectrum s = laplace_spectrum(make_mesh(tetrahedron(2.0)));
  ASSERT_EQ(s.values.size(), 4u);  // 60 asked, 4 vertices
  EXPECT_EQ(s.vectors.rows(), 4);
  EXPECT_EQ(s.vectors.cols(), 4);
  EXPECT_EQ(s.basis, 0u);  // the dense path
  expect_ascending_non_negative(s.values);
  // Every edge has two opposite 60-degree corners: L = (4 I - J) / sqrt(3), and each vertex a
  // quarter of the unit area, so lambda = 0 once and 4 / sqrt(3) / (1/4) = 16 / sqrt(3) thrice.
  EXPECT_NEAR(s.values[0], 0.0, 1e-12);
  for (int i = 1; i < 4; ++i) EXPECT_NEAR(s.values[i], 16.0 / std::sqrt(3.0), 1e-10) << i;
  for (double m : s.mass) EXPECT_NEAR(m, 0.25, 1e-15);
  EXPECT_LT(orthonormality_error(s), 1e-12);
}

TEST(LaplaceSpectrum, rejects_bad_options_and_unusable_meshes) {
  const SurfaceMesh mesh = make_mesh(icosphere(2));
  auto with = [](uint32_t count, double tolerance, uint32_t max_basis) {
    LaplaceSpectrumOptions o;
    o.count = count;
    o.tolerance = tolerance;
    o.max_basis = max_basis;
    return o;
  };
  EXPECT_EQ(error_code_of([&] { laplace_spectrum(mesh, with(0, 1e-6, 0)); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(error_code_of([&] { laplace_spectrum(mesh, with(10, 0.0, 0)); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(error_code_of([&] { laplace_spectrum(mesh, with(10, -1e-6, 0)); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(error_code_of([&] { laplace_spectrum(mesh, with(10, 0.011, 0)); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(error_code_of([&] { laplace_spectrum(mesh, with(10, std::nan(""), 0)); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(error_code_of([&] { laplace_spectrum(mesh, with(10, 1e-6, 9)); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(error_code_of([&] { laplace_spectrum(mesh, with(10, 1e-6, 25)); }), ErrorCode::kInvalidArgument);
  EXPECT_NO_THROW(laplace_spectrum(mesh, with(10, 1e-2, 26)));  // the limits themselves are allowed

  // No faces: an empty mesh and one with vertices only.
  EXPECT_EQ(error_code_of([&] { laplace_spectrum(SurfaceMesh()); }), ErrorCode::kEmptyMesh);
  EXPECT_EQ(error_code_of([&] {
              laplace_spectrum(SurfaceMesh::from_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, {}));
            }),
            ErrorCode::kEmptyMesh);
  // A face of zero area.
  EXPECT_EQ(error_code_of([&] {
              laplace_spectrum(SurfaceMesh::from_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, {{0, 1, 2}}));
            }),
            ErrorCode::kEmptyMesh);
  // A non-finite position.
  TriangleSoup bad = icosphere(1);
  bad.positions[3][1] = std::nan("");
  EXPECT_EQ(error_code_of([&] { laplace_spectrum(make_mesh(bad)); }), ErrorCode::kInvalidMesh);
}

TEST(LaplaceSpectrum, a_small_basis_converges_by_thick_restarts_to_the_same_pairs) {
  // 60 pairs take 216-240 basis vectors here without a restart; the smallest basis allowed,
  // count + 16 = 76, must restart many times and still reach the same pairs.
  const SurfaceMesh mesh = make_mesh(capsule(0.6, 2.0, 48, 44, 10));
  ASSERT_GE(mesh.n_vertices(), 3000u);
  const LaplaceSpectrum ref = laplace_spectrum(mesh);
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(mesh);
  for (const uint32_t max_basis : {76u, 96u, 160u}) {
    SCOPED_TRACE(max_basis);
    LaplaceSpectrumOptions o;
    o.max_basis = max_basis;
    const LaplaceSpectrum s = laplace_spectrum(mesh, o);
    EXPECT_LE(s.basis, max_basis);
    ASSERT_EQ(s.values.size(), ref.values.size());
    for (size_t i = 0; i < s.values.size(); ++i)
      EXPECT_NEAR(s.values[i], ref.values[i], 1e-8 * std::max(ref.values[i], 1.0)) << i;
    // Still eigenpairs of the unit-area problem, M-orthonormal.
    const Eigen::VectorXd m = Eigen::Map<const Eigen::VectorXd>(s.mass.data(), s.mass.size());
    const Eigen::MatrixXd gram = s.vectors.transpose() * m.asDiagonal() * s.vectors;
    EXPECT_LT((gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff(), 1e-8);
    const double area = s.area;
    for (Eigen::Index i = 0; i < s.vectors.cols(); ++i) {
      // L is of the mesh as given; on the unit-area mesh L is the same (cotangents do not scale).
      // The tolerance (1e-6) bounds the residual of the shift-inverted operator; measured here,
      // that makes |L phi - lambda M phi| up to 108 times 1e-6 of lambda |M phi| on the highest
      // pairs (30-40 times without restarts), so the bound is 300 times.
      const Eigen::VectorXd r = L * s.vectors.col(i) - s.values[i] * m.cwiseProduct(s.vectors.col(i));
      EXPECT_LT(r.norm(), 3e-4 * std::max(1.0, s.values[i]) * (m.cwiseProduct(s.vectors.col(i))).norm() + 1e-10)
          << i << " (area " << area << ")";
    }
  }
}

TEST(LaplaceSpectrum, is_deterministic) {
  const SurfaceMesh mesh = make_mesh(capsule(0.5, 1.5, 24, 12, 6));
  const LaplaceSpectrum a = laplace_spectrum(mesh), b = laplace_spectrum(mesh);
  EXPECT_GT(a.basis, 0u);
  EXPECT_EQ(a.basis, b.basis);
  EXPECT_EQ(a.values, b.values);  // bit for bit
  ASSERT_EQ(a.vectors.rows(), b.vectors.rows());
  ASSERT_EQ(a.vectors.cols(), b.vectors.cols());
  EXPECT_TRUE((a.vectors.array() == b.vectors.array()).all());
}

TEST(LaplaceSpectrum, matches_scipy_eigsh_on_tosca_models) {
  const std::string dir = testing::shared_data_dir();
  if (dir.empty()) TM_SKIP_IF_MISSING("TOPOMATCH_DATA_DIR not set (scripts/test.sh unpacks the data)");
  // scipy.sparse.linalg.eigsh(L, k=100, M=diag(lumped mass), sigma=-1e-8), times the area:
  // values[1], values[10], values[59]. Measured agreement: 1e-12 or better.
  struct Reference {
    const char* name;
    double v1, v10, v59;
  };
  const Reference refs[] = {
      {"cat0", 6.399928918414923, 81.4533512939563, 757.5281574202266},
      {"david0", 4.123904674089516, 76.7086247758757, 721.7675298947571},
      {"michael0", 4.359799585397861, 77.44117635274243, 720.5150335562593},
  };
  for (const Reference& r : refs) {
    SCOPED_TRACE(r.name);
    const std::string path = dir + "/tosca5k/meshes/" + r.name + ".off";
    const SurfaceMesh mesh = repair_mesh(read_mesh_file(path, MeshFormat::kAuto)).mesh;  // 5000 vertices
    const LaplaceSpectrum s = laplace_spectrum(mesh);
    ASSERT_EQ(s.values.size(), 60u);
    EXPECT_NEAR(s.values[1], r.v1, 1e-6 * r.v1);
    EXPECT_NEAR(s.values[10], r.v10, 1e-6 * r.v10);
    EXPECT_NEAR(s.values[59], r.v59, 1e-6 * r.v59);
  }
}

// Regression (found when these tests were written): max_basis was rounded up to whole blocks in
// uint32_t, so values from 2^32 - 7 up wrapped to a basis of 0 vectors and the solve failed with
// kInternal; the basis is at most the vertex count, so the largest max_basis must behave like
// any other one above it, and so must the memory estimate.
TEST(LaplaceSpectrum, largest_max_basis_is_capped_at_the_vertex_count) {
  const SurfaceMesh mesh = make_mesh(icosphere(3));  // 642 vertices
  const LaplaceSpectrum ref = laplace_spectrum(mesh);
  LaplaceSpectrumOptions o;
  for (uint32_t max_basis : {100000u, UINT32_MAX - 7, UINT32_MAX - 6, UINT32_MAX}) {
    SCOPED_TRACE(max_basis);
    o.max_basis = max_basis;
    EXPECT_GE(laplace_spectrum_memory_estimate(mesh.n_vertices(), o), laplace_spectrum_memory_estimate(mesh.n_vertices()));
    try {
      const LaplaceSpectrum s = laplace_spectrum(mesh, o);
      ASSERT_EQ(s.values.size(), ref.values.size());
      for (size_t i = 0; i < s.values.size(); ++i)
        EXPECT_NEAR(s.values[i], ref.values[i], 1e-8 * std::max(ref.values[i], 1.0)) << i;
    } catch (const Error& e) {
      ADD_FAILURE() << "code " << static_cast<int>(e.code()) << ": " << e.what();
    }
  }
}

// Regression (found when these tests were written): a vertex whose only triangle has zero area
// has no mass and is left out, but its triangle's bounded +-1e6 cotangents used to stay in its
// neighbours' rows, so L on the rest was indefinite and the constant no eigenvector (the Krylov
// path returned values[0] = 0.547 with a non-constant phi_0). Degenerate triangles are now left
// out of L and M alike. (repair_mesh removes such faces, so this takes a mesh built directly, as
// here: a grid with a needle triangle on a boundary edge.)
TEST(LaplaceSpectrum, vertex_only_in_a_zero_area_triangle_keeps_the_constant_mode) {
  // 326 vertices: the Krylov path; 29: the dense one.
  for (const auto& [nx, ny] : {std::array<uint32_t, 2>{24, 12}, std::array<uint32_t, 2>{6, 3}}) {
    SCOPED_TRACE(nx);
    TriangleSoup soup = grid_plane(2.0, 1.0, nx, ny);
    // Vertices 0 and 1 span an edge on the boundary y = -0.5; the needle's apex is its midpoint,
    // and the needle runs along the edge opposite to the grid face that uses it.
    const uint32_t apex = static_cast<uint32_t>(soup.positions.size());
    const std::array<double, 3> p0 = soup.positions[0], p1 = soup.positions[1];
    ASSERT_EQ(p0[1], p1[1]);
    soup.positions.push_back({0.5 * (p0[0] + p1[0]), p0[1], 0.0});
    bool forward = false;  // some face has the directed edge 0 -> 1
    for (const auto& t : soup.triangles)
      for (int i = 0; i < 3; ++i) forward = forward || (t[i] == 0 && t[(i + 1) % 3] == 1);
    soup.triangles.push_back(forward ? std::array<uint32_t, 3>{1, 0, apex} : std::array<uint32_t, 3>{0, 1, apex});
    const SurfaceMesh mesh = make_mesh(soup);
    const LaplaceSpectrum s = laplace_spectrum(mesh);
    EXPECT_EQ(s.mass[apex], 0.0);
    EXPECT_TRUE((s.vectors.row(apex).array() == 0.0).all());
    ASSERT_FALSE(s.values.empty());
    EXPECT_LT(s.values[0], 1e-8);  // Krylov path before the fix: 0.547
    // phi_0 is +-1 (unit mass) on every vertex with mass.
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (uint32_t v = 0; v < apex; ++v) {
      lo = std::min(lo, std::abs(s.vectors(v, 0)));
      hi = std::max(hi, std::abs(s.vectors(v, 0)));
    }
    EXPECT_NEAR(lo, 1.0, 1e-6);
    EXPECT_NEAR(hi, 1.0, 1e-6);
  }
}

}  // namespace
}  // namespace topomatch
