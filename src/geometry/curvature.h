// Discrete Gaussian curvature by the angle deficit over the mixed Voronoi area (Meyer et al. 2002),
// and the thesis's [0,1] normalisation of it (Eq. 4.5).
#pragma once

#include "mesh/surface_mesh.h"

#include <vector>

namespace topomatch {

// Mixed Voronoi area per vertex (Meyer 2002, Fig. 4): Voronoi area inside non-obtuse triangles,
// half / quarter of the triangle at and beside an obtuse corner. Sums to the total area.
std::vector<double> mixed_voronoi_areas(const SurfaceMesh& mesh);

// K(v) = (2 pi - sum of corner angles) / A_mixed(v) at interior vertices and
// (pi - sum of corner angles) / A_mixed(v) at boundary vertices (the geodesic-curvature term of
// Gauss-Bonnet for a boundary point). Isolated vertices get 0.
std::vector<double> gaussian_curvature(const SurfaceMesh& mesh);

// Eq. 4.5: 1 - 1 / (1 + |K|), with K measured on the mesh scaled to total area 1 so that the
// value does not depend on the model's size.
std::vector<double> normalized_gaussian_curvature(const SurfaceMesh& mesh);

}  // namespace topomatch
