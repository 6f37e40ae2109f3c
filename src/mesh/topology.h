// Topological statistics of a SurfaceMesh: connected components, boundary loops, Euler
// characteristic and genus.
#pragma once

#include "mesh/surface_mesh.h"

#include <vector>

namespace topomatch {

struct MeshTopology {
  uint32_t components = 0;      // connected components with at least one face
  uint32_t boundary_loops = 0;
  int64_t euler_characteristic = 0;  // V - E + F over non-isolated vertices
  int64_t genus = 0;            // sum over components of (2 - b - chi) / 2
  bool closed = false;          // no boundary halfedge
};

// Component id per vertex (kInvalidIndex for isolated vertices), numbered in order of the lowest
// vertex index in each component.
std::vector<uint32_t> vertex_components(const SurfaceMesh& mesh, uint32_t* count = nullptr);

MeshTopology mesh_topology(const SurfaceMesh& mesh);

}  // namespace topomatch
