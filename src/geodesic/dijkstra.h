// Shortest paths along mesh edges (the thesis's g_v and g_vs: distance from a vertex or a vertex
// set, Sec. 4.2.1 and 5.3.2.2). Overestimates true geodesics by a few percent on irregular
// triangulations (the zig-zag metric); use heat_method.h where accuracy matters.
#pragma once

#include "mesh/surface_mesh.h"
#include "mesh/topology.h"  // vertex_components, used with the solvers

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace topomatch {

constexpr double kInfiniteDistance = std::numeric_limits<double>::infinity();

struct DijkstraOptions {
  // Radius limit: vertices farther than this from every source are not entered (stay +inf).
  double max_distance = kInfiniteDistance;
  // Borrowed mask of n_vertices() entries; when set, only vertices with region[v] != 0 are
  // entered. Sources are entered regardless.
  const uint8_t* region = nullptr;
};

// Edge lengths and scratch buffers, so that repeated fields on one mesh allocate nothing and
// cost time proportional to the vertices they reach (the state of the last run is reset
// lazily). Independent of the mesh object after construction. Not thread-safe; use one per thread.
class DijkstraSolver {
 public:
  explicit DijkstraSolver(const SurfaceMesh& mesh);

  // Multi-source field. Throws Error(kInvalidArgument) for a source out of range.
  void run(const std::vector<Vertex>& sources, const DijkstraOptions& options = {});
  void run(Vertex source, const DijkstraOptions& options = {});

  uint32_t n_vertices() const { return static_cast<uint32_t>(distance_.size()); }
  // Distance of every vertex from the last run's source set; +inf where not reached.
  const std::vector<double>& distances() const { return distance_; }
  double distance(Vertex v) const { return distance_[v.idx]; }
  // The previous vertex on a shortest path; invalid for sources and unreached vertices.
  Vertex predecessor(Vertex v) const { return Vertex(predecessor_[v.idx]); }
  // Vertices reached by the last run in order of non-decreasing distance (sources first).
  const std::vector<uint32_t>& settled() const { return settled_; }
  // Vertices of a shortest path from the nearest source to v (source first); empty if unreached.
  std::vector<Vertex> path_to(Vertex v) const;

 private:
  struct Arc {
    uint32_t to;
    double length;
  };
  std::vector<uint32_t> offsets_;
  std::vector<Arc> arcs_;
  std::vector<double> distance_;
  std::vector<uint32_t> predecessor_;
  std::vector<uint32_t> settled_;
  std::vector<uint32_t> touched_;
  std::vector<std::pair<double, uint32_t>> heap_;
};

// One field as a fresh vector (convenience over DijkstraSolver).
std::vector<double> dijkstra_distances(const SurfaceMesh& mesh, const std::vector<Vertex>& sources,
                                       const DijkstraOptions& options = {});



}  // namespace topomatch
