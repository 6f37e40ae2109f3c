// Zero level set of a scalar field sampled on a regular grid, by marching tetrahedra: every grid
// cube is split into the 6 tetrahedra of its Kuhn triangulation (all sharing the main diagonal),
// which matches across neighbouring cubes and makes the piecewise-linear level set a manifold
// without the ambiguity tables marching cubes needs.
#pragma once

#include "io/triangle_soup.h"

#include <array>
#include <cstdint>
#include <vector>

namespace topomatch {

// Samples of a field that is negative inside the shape and positive outside.
struct ScalarGrid {
  std::array<double, 3> origin{{0.0, 0.0, 0.0}};  // position of sample (0, 0, 0)
  double spacing = 1.0;                            // distance between neighbouring samples
  std::array<uint32_t, 3> size{{0, 0, 0}};         // samples per axis, each >= 2
  std::vector<double> values;                      // value(x, y, z) = values[x + size[0] * (y + size[1] * z)]
};

struct IsoSurfaceOptions {
  double iso_value = 0.0;  // samples >= iso_value count as outside (so exact zeros never make a crossing at a sample)
  // A crossing is kept at least this fraction of its edge away from both samples, so no two
  // crossings coincide and no triangle has zero area; the shift is at most this fraction of a cell.
  double min_edge_fraction = 1e-3;
};

// One vertex per crossed edge of the tetrahedral grid, shared by every triangle that uses it;
// triangles are oriented with normals pointing from the inside to the outside. The result is a
// closed, edge- and vertex-manifold mesh whenever every sample on the grid border is outside
// (otherwise the surface has boundary where it meets the border). Throws Error(kInvalidArgument)
// on a malformed grid, Error(kNonFinite) on a NaN or infinite sample, Error(kLimitExceeded) if the
// grid is too large to index with 32-bit vertex ids.
TriangleSoup extract_iso_surface(const ScalarGrid& grid, const IsoSurfaceOptions& options = {});

}  // namespace topomatch
