// Integral geodesic (Hilaga 2001; thesis Eq. 4.1): G(v) = integral over S of g(v, q) dS(q),
// discretised as sum_q g(v, q) * area(q) with the lumped vertex area, over v's component.
// Small at the "centre" of a shape, large at its extremities; Eq. 5.11 normalises it to [0, 1].
#pragma once

#include <functional>

#include "geodesic/dijkstra.h"
#include "geodesic/fast_marching.h"
#include "geodesic/heat_method.h"
#include "mesh/surface_mesh.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace topomatch {

enum class GeodesicSolver {
  kDijkstra,      // edge graph: fast, overestimates by a few percent
  kHeatMethod,    // accurate to about 1% on reasonable meshes
  kFastMarching,  // well under 1%, robust on every valid mesh (fast_marching.h)
};

struct IntegralGeodesicOptions {
  GeodesicSolver solver = GeodesicSolver::kHeatMethod;
  HeatMethodOptions heat;
  // Called before every field evaluate() computes; it may throw (describe's progress callback
  // throws Error(kCancelled) from here, so a long surface-centre search stops within one field).
  std::function<void()> check;
};

// Holds the distance solver (factorised or precomputed once) and the vertex areas, so G can be evaluated at
// many vertices cheaply. Owns an edge-graph DijkstraSolver as well, for callers that need graph
// sweeps on the same mesh. Not thread-safe.
class IntegralGeodesicSolver {
 public:
  explicit IntegralGeodesicSolver(const SurfaceMesh& mesh, const IntegralGeodesicOptions& options = {});

  // Eq. 4.1 at v. Throws Error(kInvalidArgument) if v is out of range.
  double evaluate(Vertex v);

  uint32_t evaluations() const { return evaluations_; }
  // Runs the options' check (if any): for searches that sweep fields of their own through graph().
  void check() const {
    if (check_) check_();
  }
  const std::vector<double>& vertex_area() const { return mass_; }
  // The distance field of the last evaluate() (+inf off v's component).
  const std::vector<double>& last_distances() const { return field_; }
  DijkstraSolver& graph() { return graph_; }

 private:
  GeodesicSolver kind_;
  std::function<void()> check_;
  std::vector<double> mass_;
  DijkstraSolver graph_;
  std::unique_ptr<HeatMethodSolver> heat_;
  std::unique_ptr<FastMarchingSolver> marching_;
  std::vector<double> field_;
  uint32_t evaluations_ = 0;
};

// G(v) with a solver built for this call.
double integral_geodesic(const SurfaceMesh& mesh, Vertex v, const IntegralGeodesicOptions& options = {});

// G at every vertex (one field per vertex: O(n) fields, for references and small meshes).
std::vector<double> integral_geodesic_all(const SurfaceMesh& mesh, const IntegralGeodesicOptions& options = {});

// Eq. 5.11: (G - Gmin) / (Gmax - Gmin), clamped to [0, 1]; 0 when Gmax <= Gmin.
double normalized_integral_geodesic(double g, double g_min, double g_max);

}  // namespace topomatch
