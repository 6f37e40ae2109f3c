// The surface centre o = argmin_v G(v) (thesis Eq. 5.10), the reference point of the normalised
// geodesic sum. The hierarchical search of Sec. 5.3.2.2 evaluates G at one vertex per partition
// of shrinking geodesic radius instead of at all n vertices.
#pragma once

#include "geodesic/integral_geodesic.h"
#include "mesh/surface_mesh.h"

#include <cstdint>

namespace topomatch {

struct SurfaceCentreOptions {
  // Dijkstra by default: on some TOSCA meshes the heat method's field collapses for a few sources
  // (see heat_method.h), and those vertices then look like a spurious minimum of G.
  // GeodesicSolver::kFastMarching is as robust and ~10x more accurate at ~2.5x the cost per field.
  IntegralGeodesicOptions integral = {GeodesicSolver::kDijkstra, {}, nullptr};
  // First partition radius r = radius_factor * sqrt(area(S)). The thesis writes 0.1 x area(S),
  // which is not a length; the square root keeps its factor and makes r scale with the shape.
  double radius_factor = 0.1;
  double stop_area_fraction = 0.005;  // stop once the chosen partition is below this share of S
  // Component searched; invalid selects the component of largest area.
  Vertex component;
};

struct SurfaceCentre {
  Vertex centre;
  double integral_geodesic = 0.0;  // G(centre), Eq. 4.1
  uint32_t evaluations = 0;        // G evaluations (full distance fields) used
  uint32_t levels = 0;             // partitioning rounds (hierarchical search only)
};

// Sec. 5.3.2.2 Hierarchical_Partitioning. Deterministic: each partition grows from the lowest
// unvisited vertex index. Uses (and counts on) the given solver.
SurfaceCentre hierarchical_surface_centre(IntegralGeodesicSolver& solver, const SurfaceMesh& mesh,
                                          const SurfaceCentreOptions& options = {});
SurfaceCentre hierarchical_surface_centre(const SurfaceMesh& mesh, const SurfaceCentreOptions& options = {});

// A faster search for the same minimum, for describing many models (Hilaga 2001's sampling):
// base vertices by farthest-point sampling, G approximated everywhere as the sum of the bases'
// distances weighted by the areas of their geodesic Voronoi cells, then from the approximate
// argmin a descent with exact evaluations to a vertex no 1-ring neighbour of which has a
// smaller G. Costs about samples + 10 fields; tests hold it to 1% of the exact minimum.
SurfaceCentre sampled_surface_centre(IntegralGeodesicSolver& solver, const SurfaceMesh& mesh,
                                     const SurfaceCentreOptions& options = {}, uint32_t samples = 24);

// The exact argmin of G over the component (one field per vertex; the reference for tests).
SurfaceCentre exact_surface_centre(const SurfaceMesh& mesh, const SurfaceCentreOptions& options = {});

}  // namespace topomatch
