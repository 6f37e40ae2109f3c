// Topological statistics of a SurfaceMesh: connected components, boundary loops, Euler
// characteristic and genus.
#pragma once

#include "mesh/surface_mesh.h"

#include <vector>

namespace topomatch {

struct MeshTopology {
  uint32_t components = 0;      // connected components with at least one face (isolated vertices not counted)
  uint32_t boundary_loops = 0;
  int64_t euler_characteristic = 0;  // V - E + F over non-isolated vertices
  int64_t genus = 0;            // sum over components of (2 - b - chi) / 2
  bool closed = false;          // no boundary halfedge
};

// Edge-connected components: label[v] in [0, count), numbered in order of their lowest vertex;
// an isolated vertex is a component of its own.
struct VertexComponents {
  std::vector<uint32_t> label;
  uint32_t count = 0;
};
VertexComponents vertex_components(const SurfaceMesh& mesh);

MeshTopology mesh_topology(const SurfaceMesh& mesh);

}  // namespace topomatch
