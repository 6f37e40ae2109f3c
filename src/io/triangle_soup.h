// What every loader produces and what repair consumes: positions and triangles, nothing else.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace topomatch {

struct TriangleSoup {
  std::vector<std::array<double, 3>> positions;
  std::vector<std::array<uint32_t, 3>> triangles;  // indices into positions, already range-checked
  uint32_t polygons_triangulated = 0;              // input faces with more than 3 corners
};

}  // namespace topomatch
