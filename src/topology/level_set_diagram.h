// Modified Level Set Diagram (thesis Sec. 4.2.1.2, after Lazarus & Verroust 1999): a waterfront
// (Dijkstra's priority queue) grows from a source; the tree of its critical points - the source
// (minimum), maxima where a front closes, saddles where a front splits or two fronts merge - is the
// diagram. The modification: before a saddle is registered, a search along the waterfronts counts
// the unvisited vertices beyond each of them (good saddle / bad saddle with good maximum / bad
// saddle), and two critical points one vertex apart are noise.
#pragma once

#include "mesh/surface_mesh.h"

#include <cstdint>
#include <vector>

namespace topomatch {

enum class CriticalKind : uint8_t {
  kSource = 0,       // the minimum the waterfront starts from
  kMaximum = 1,      // a waterfront closes (or a bad saddle whose fronts all died: case B)
  kSaddle = 2,       // a waterfront splits into fronts that each still reach unvisited vertices
  kMergeSaddle = 3,  // two fronts of different branches meet (genus, or around a boundary hole)
};

struct CriticalNode {
  uint32_t vertex = kInvalidIndex;
  CriticalKind kind = CriticalKind::kSource;
  uint32_t parent = kInvalidIndex;  // index into LevelSetDiagram::nodes, always smaller than this
                                    // node's own; kInvalidIndex for the source only
  double distance = 0;              // sweep distance of vertex from the source
};

struct LevelSetDiagram {
  uint32_t source = kInvalidIndex;
  std::vector<CriticalNode> nodes;  // nodes[0] is the source; in order of registration
  std::vector<double> distance;     // per vertex, from the source; +inf outside its component
};

struct MlsdOptions {
  // A waterfront needs at least this many unvisited vertices next to it to count as a real front
  // at a split ("more than one unvisited vertex", case A of Fig. 4.2).
  uint32_t min_unvisited = 2;
  // Two critical points one vertex apart are noise (Sec. 4.2.1.2): a saddle and a maximum in each
  // other's one-ring are both dropped (a one-vertex bump); of two of the same kind the later one is.
  bool noise_filter = true;
  // Borrowed; when set (n_vertices() entries, finite on the source's component), the front is
  // swept in the order of this field (e.g. heat-method distances) instead of edge Dijkstra.
  const std::vector<double>* distance_field = nullptr;
};

// Throws Error(kInvalidArgument) for a source out of range or a distance field of the wrong size.
// Sweeps only the component of source. O(n log n) plus the front searches at split candidates.
LevelSetDiagram modified_level_set_diagram(const SurfaceMesh& mesh, Vertex source, const MlsdOptions& options = {});

}  // namespace topomatch
