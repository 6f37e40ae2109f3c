// Test meshes: a SurfaceMesh straight from a generated soup, without repair, so a test also
// checks that the generator's output is already a valid half-edge mesh.
#pragma once

#include "io/triangle_soup.h"
#include "mesh/surface_mesh.h"

#include <utility>
#include <vector>

namespace topomatch::testing {

constexpr double kPi = 3.14159265358979323846;

inline SurfaceMesh make_mesh(const TriangleSoup& soup) {
  std::vector<Vec3> p;
  p.reserve(soup.positions.size());
  for (const auto& q : soup.positions) p.emplace_back(q[0], q[1], q[2]);
  return SurfaceMesh::from_triangles(std::move(p), soup.triangles);
}

}  // namespace topomatch::testing
