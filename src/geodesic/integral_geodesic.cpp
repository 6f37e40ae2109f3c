#include "geodesic/integral_geodesic.h"

#include "core/error.h"
#include "geometry/laplacian.h"

#include <algorithm>
#include <cmath>

namespace topomatch {

IntegralGeodesicSolver::IntegralGeodesicSolver(const SurfaceMesh& mesh, const IntegralGeodesicOptions& options)
    : kind_(options.solver), check_(options.check), mass_(lumped_mass(mesh)), graph_(mesh) {
  if (kind_ == GeodesicSolver::kHeatMethod) heat_ = std::make_unique<HeatMethodSolver>(mesh, options.heat);
  if (kind_ == GeodesicSolver::kFastMarching) marching_ = std::make_unique<FastMarchingSolver>(mesh);
  field_.reserve(mesh.n_vertices());
}

double IntegralGeodesicSolver::evaluate(Vertex v) {
  if (v.idx >= mass_.size()) fail(ErrorCode::kInvalidArgument, "integral geodesic: vertex out of range");
  if (check_) check_();
  if (heat_) {
    heat_->compute({v}, field_);
  } else if (marching_) {
    marching_->run(v);
    field_ = marching_->distances();  // same size every time: copies without allocating
  } else {
    graph_.run(v);
    field_ = graph_.distances();
  }
  ++evaluations_;
  double sum = 0.0;  // Eq. 4.1 as an area-weighted sum; other components (+inf) are left out
  for (size_t q = 0; q < field_.size(); ++q)
    if (field_[q] != kInfiniteDistance) sum += field_[q] * mass_[q];
  return sum;
}

double integral_geodesic(const SurfaceMesh& mesh, Vertex v, const IntegralGeodesicOptions& options) {
  IntegralGeodesicSolver solver(mesh, options);
  return solver.evaluate(v);
}

std::vector<double> integral_geodesic_all(const SurfaceMesh& mesh, const IntegralGeodesicOptions& options) {
  IntegralGeodesicSolver solver(mesh, options);
  std::vector<double> g(mesh.n_vertices());
  for (uint32_t v = 0; v < mesh.n_vertices(); ++v) g[v] = solver.evaluate(Vertex(v));
  return g;
}

double normalized_integral_geodesic(double g, double g_min, double g_max) {
  if (!(g_max > g_min)) return 0.0;
  return std::clamp((g - g_min) / (g_max - g_min), 0.0, 1.0);  // Eq. 5.11
}

}  // namespace topomatch
