// LSD's diameter heuristic (Lazarus 1999; thesis Sec. 4.2.1.2): sweep Dijkstra from a vertex,
// jump to the farthest vertex found and sweep again, until the distance stops growing. The
// result is a lower bound on the edge-graph diameter that is exact on trees and close on meshes.
#pragma once

#include "geodesic/dijkstra.h"
#include "mesh/surface_mesh.h"

#include <cstdint>
#include <vector>

namespace topomatch {

struct FarthestPairOptions {
  uint32_t max_sweeps = 8;  // the thesis uses two; more only ever lengthens the pair
};

struct FarthestPair {
  Vertex a;
  Vertex b;
  double distance = 0.0;      // edge-graph distance between a and b
  std::vector<Vertex> path;   // a shortest edge path from a to b, both included
};

// On the vertices reachable from start (within restrict.region if set); uses and overwrites the
// solver's state. Deterministic: ties go to the vertex the sweep settles last.
FarthestPair farthest_pair(DijkstraSolver& solver, Vertex start, const DijkstraOptions& restrict = {},
                           const FarthestPairOptions& options = {});

// On the component of start. Throws Error(kInvalidArgument) if start is out of range.
FarthestPair farthest_pair(const SurfaceMesh& mesh, Vertex start, const FarthestPairOptions& options = {});

// One pair per edge-connected component (isolated vertices give a = b, distance 0), in the order
// of vertex_components(), each swept from its lowest-index vertex.
std::vector<FarthestPair> farthest_pairs(const SurfaceMesh& mesh, const FarthestPairOptions& options = {});

}  // namespace topomatch
