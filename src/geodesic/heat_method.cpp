#include "geodesic/heat_method.h"

#include "core/error.h"
#include "geometry/laplacian.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace topomatch {
namespace {

// L + diag(extra), with the rows and columns of `identity` vertices replaced by the identity
// (Dirichlet or pinned values) and any empty row (isolated vertex) made 1 so the factor exists.
Eigen::SparseMatrix<double> assemble(const Eigen::SparseMatrix<double>& L, const std::vector<double>& extra,
                                     const std::vector<uint8_t>& identity) {
  const Eigen::Index n = L.rows();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(L.nonZeros()) + static_cast<size_t>(n));
  std::vector<double> diag(static_cast<size_t>(n), 0.0);
  for (Eigen::Index c = 0; c < L.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, c); it; ++it) {
      const auto r = it.row();
      if (identity[r] || identity[c]) continue;
      if (r == c)
        diag[r] += it.value();
      else
        entries.emplace_back(r, c, it.value());
    }
  for (Eigen::Index v = 0; v < n; ++v) {
    double d = identity[v] ? 1.0 : diag[v] + extra[v];
    if (!(d != 0.0)) d = 1.0;
    entries.emplace_back(v, v, d);
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  return A;
}

}  // namespace

HeatMethodSolver::HeatMethodSolver(const SurfaceMesh& mesh, const HeatMethodOptions& options)
    : n_(mesh.n_vertices()),
      triangles_(mesh.triangles()),
      positions_(mesh.positions()),
      adjacency_offsets_(mesh.adjacency_offsets()),
      adjacency_targets_(mesh.adjacency_targets()),
      boundary_(options.boundary) {
  if (adjacency_offsets_.size() != static_cast<size_t>(n_) + 1)
    fail(ErrorCode::kInvalidMesh, "heat method: mesh has no vertex adjacency");
  if (!(options.time_factor > 0.0) || !std::isfinite(options.time_factor))
    fail(ErrorCode::kInvalidArgument, "heat method: time_factor must be positive");
  const auto& p = mesh.positions();
  const double h = mean_edge_length(mesh);
  t_ = options.time_factor * h * h;

  face_weights_.resize(triangles_.size() * 3);
  for (size_t f = 0; f < triangles_.size(); ++f) {
    const auto& t = triangles_[f];
    const Vec3 normal = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    const double len = normal.norm();
    const Vec3 unit = len > 0.0 ? Vec3(normal / len) : Vec3::Zero();
    for (int i = 0; i < 3; ++i)  // edge opposite corner i, counter-clockwise
      face_weights_[3 * f + i] = 0.5 * unit.cross(p[t[(i + 2) % 3]] - p[t[(i + 1) % 3]]);
  }

  mass_ = lumped_mass(mesh);
  components_ = vertex_components(mesh);
  component_mass_.assign(components_.count, 0.0);
  pinned_.assign(components_.count, kInvalidIndex);
  std::vector<uint8_t> pinned_mask(n_, 0);
  for (uint32_t v = 0; v < n_; ++v) {
    const uint32_t c = components_.label[v];
    component_mass_[c] += mass_[v];
    if (pinned_[c] == kInvalidIndex) {
      pinned_[c] = v;
      pinned_mask[v] = 1;
    }
  }
  on_boundary_.assign(n_, 0);
  for (uint32_t v = 0; v < n_; ++v)
    if (!mesh.is_isolated(Vertex(v)) && mesh.is_boundary(Vertex(v))) on_boundary_[v] = has_boundary_ = true;

  const Eigen::SparseMatrix<double> L = cotangent_laplacian(mesh);
  std::vector<double> heat_extra(n_);
  for (uint32_t v = 0; v < n_; ++v) heat_extra[v] = mass_[v];
  Eigen::SparseMatrix<double> heat = L * t_;  // Crane Eq. (M + t L) u = delta, one backward Euler step
  const std::vector<uint8_t> none(n_, 0);

  auto factorise = [](const Eigen::SparseMatrix<double>& A, const char* what) {
    auto f = std::make_unique<Factor>();
    f->compute(A);
    if (f->info() != Eigen::Success)
      fail(ErrorCode::kInvalidMesh, std::string("heat method: factorisation of the ") + what + " failed");
    return f;
  };
  heat_neumann_ = factorise(assemble(heat, heat_extra, none), "heat system");
  if (has_boundary_ && boundary_ != HeatBoundary::kNeumann)
    heat_dirichlet_ = factorise(assemble(heat, heat_extra, on_boundary_), "Dirichlet heat system");
  poisson_ = factorise(assemble(L, std::vector<double>(n_, 0.0), pinned_mask), "Poisson system");

  rhs_.setZero(n_);
  u_.setZero(n_);
  u_dirichlet_.setZero(n_);
  div_.setZero(n_);
  phi_.setZero(n_);
  source_sum_.assign(components_.count, 0.0);
  source_count_.assign(components_.count, 0);
}

double HeatMethodSolver::source_level(uint32_t s) const {
  // phi is least reliable at the source itself, where X is singular; the one-ring, whose geodesic
  // distance is its edge length, fixes the constant better (halves the error near the source).
  double sum = 0.0;
  uint32_t count = 0;
  for (uint32_t k = adjacency_offsets_[s]; k < adjacency_offsets_[s + 1]; ++k) {
    const uint32_t w = adjacency_targets_[k];
    sum += phi_[w] - (positions_[w] - positions_[s]).norm();
    ++count;
  }
  return count ? sum / count : phi_[s];
}

std::vector<double> HeatMethodSolver::compute(const std::vector<Vertex>& sources) {
  std::vector<double> distance;
  compute(sources, distance);
  return distance;
}

void HeatMethodSolver::compute(const std::vector<Vertex>& sources, std::vector<double>& distance) {
  if (sources.empty()) fail(ErrorCode::kInvalidArgument, "heat method: no source");
  bool source_on_boundary = false;
  for (Vertex s : sources) {
    if (s.idx >= n_) fail(ErrorCode::kInvalidArgument, "heat method: source " + std::to_string(s.idx) + " out of range");
    source_on_boundary |= on_boundary_[s.idx] != 0;
  }

  // Step I: heat flow from the sources.
  rhs_.setZero();
  for (Vertex s : sources) rhs_[s.idx] = 1.0;
  u_ = heat_neumann_->solve(rhs_);
  // A Dirichlet solution would pin a border source to zero heat; Neumann alone is used then.
  if (heat_dirichlet_ && !source_on_boundary) {
    u_dirichlet_ = heat_dirichlet_->solve(rhs_);
    if (boundary_ == HeatBoundary::kDirichlet)
      u_.swap(u_dirichlet_);
    else
      u_ = 0.5 * (u_ + u_dirichlet_);
  }

  // Step II: X = -grad u / |grad u| per face; Step III: the right-hand side sum_f w_i . X_f,
  // which is -div X in Crane's sign convention (our L is positive semi-definite).
  div_.setZero();
  for (size_t f = 0; f < triangles_.size(); ++f) {
    const auto& t = triangles_[f];
    const Vec3* w = &face_weights_[3 * f];
    const Vec3 g = u_[t[0]] * w[0] + u_[t[1]] * w[1] + u_[t[2]] * w[2];
    const double len = g.norm();
    if (!(len > 0.0) || !std::isfinite(len)) continue;
    const Vec3 x = -g / len;
    for (int i = 0; i < 3; ++i) div_[t[i]] += w[i].dot(x);
  }
  // With open borders the flux does not sum to zero; remove the inconsistent constant part
  // (mass-weighted) so the pinned Poisson system is exactly solvable on every component.
  std::fill(source_sum_.begin(), source_sum_.end(), 0.0);
  for (uint32_t v = 0; v < n_; ++v) source_sum_[components_.label[v]] += div_[v];
  for (uint32_t v = 0; v < n_; ++v) {
    const uint32_t c = components_.label[v];
    if (component_mass_[c] > 0.0) div_[v] -= mass_[v] * source_sum_[c] / component_mass_[c];
  }
  for (uint32_t v : pinned_) div_[v] = 0.0;
  phi_ = poisson_->solve(div_);

  // Shift each component so its sources read zero; components without a source are unreachable.
  std::fill(source_sum_.begin(), source_sum_.end(), 0.0);
  std::fill(source_count_.begin(), source_count_.end(), 0u);
  for (Vertex s : sources) {
    source_sum_[components_.label[s.idx]] += source_level(s.idx);
    ++source_count_[components_.label[s.idx]];
  }
  distance.resize(n_);
  for (uint32_t v = 0; v < n_; ++v) {
    const uint32_t c = components_.label[v];
    distance[v] = source_count_[c] ? std::max(0.0, phi_[v] - source_sum_[c] / source_count_[c]) : kInfiniteDistance;
  }
  for (Vertex s : sources) distance[s.idx] = 0.0;
}

std::vector<double> heat_method_distances(const SurfaceMesh& mesh, const std::vector<Vertex>& sources,
                                          const HeatMethodOptions& options) {
  HeatMethodSolver solver(mesh, options);
  return solver.compute(sources);
}

}  // namespace topomatch
