// Geodesic distance by fast marching on the triangle mesh (Kimmel & Sethian 1998, "Computing
// geodesic paths on manifolds"): Dijkstra's label-setting order, but a vertex is updated from two
// accepted corners of a triangle by the first-order planar wave that fits both values (Sec. 3),
// accepted only when its characteristic enters the vertex through the opposite edge, otherwise by
// the edges. An obtuse corner is split by a virtual edge to a vertex found by unfolding the
// triangles beyond it into its plane (Sec. 4), so every triangle update is acute.
// First-order accurate: about 0.5% mean relative error on regular meshes, where edge Dijkstra is
// ~8%. Needs no linear solve and no positive weights, so it is robust on every valid mesh (the heat
// method is not, see heat_method.h). The field never exceeds the edge-graph (Dijkstra) distance.
#pragma once

#include "geodesic/dijkstra.h"
#include "mesh/surface_mesh.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace topomatch {

struct FastMarchingOptions {
  // Radius limit: vertices farther than this from every source are not entered (stay +inf); the
  // others get exactly the values of an unlimited run.
  double max_distance = kInfiniteDistance;
};

// Per-corner update stencils (with the unfolded virtual edges) and scratch buffers, so repeated
// fields on one mesh allocate nothing (every buffer is sized at construction) and cost time
// proportional to the vertices they reach (the last run's state is reset lazily). Independent of
// the mesh object after construction. Deterministic. Not thread-safe; use one solver per thread.
class FastMarchingSolver {
 public:
  explicit FastMarchingSolver(const SurfaceMesh& mesh);

  // Multi-source field; no source gives +inf everywhere. Throws Error(kInvalidArgument) for a
  // source out of range or a NaN radius.
  void run(const std::vector<Vertex>& sources, const FastMarchingOptions& options = {});
  void run(Vertex source, const FastMarchingOptions& options = {});

  uint32_t n_vertices() const { return static_cast<uint32_t>(distance_.size()); }
  // Distance of every vertex from the last run's nearest source; +inf where not reached (other
  // components, beyond the radius). Sources read exactly 0.
  const std::vector<double>& distances() const { return distance_; }
  double distance(Vertex v) const { return distance_[v.idx]; }
  // Vertices reached by the last run in order of non-decreasing distance (sources first).
  const std::vector<uint32_t>& settled() const { return settled_; }

  // Geometry statistics of the construction (for tests and diagnostics).
  uint32_t obtuse_corners() const { return obtuse_corners_; }
  uint32_t unfolded_corners() const { return unfolded_corners_; }      // obtuse corners split by a virtual edge
  uint32_t degenerate_corners() const { return degenerate_corners_; }  // no triangle update, edges only

 private:
  // One planar triangle update of `target` from corners a and b. In the triangle's plane the
  // target C is the origin, A = (length_a, 0) and B = (bx, by) with by > 0.
  struct Stencil {
    uint32_t target, a, b;
    uint8_t virtual_a, virtual_b;  // CA or CB is a virtual edge of an unfolded corner
    double length_a, bx, by;
    double length_b, length_ab;  // |CB|, |AB|
  };
  void add_stencil(uint32_t target, uint32_t a, uint32_t b, const double A[2], const double B[2], bool virtual_a,
                   bool virtual_b);
  void add_corner(const SurfaceMesh& mesh, Halfedge opposite_edge);
  double update(const Stencil& s) const;
  void relax(uint32_t v, double d);
  void march(const Vertex* sources, size_t count, const FastMarchingOptions& options);
  bool before(uint32_t v, uint32_t w) const;  // heap order: distance, then vertex index
  void sift_up(uint32_t i);
  void sift_down(uint32_t i);

  std::vector<Stencil> stencils_;
  std::vector<uint32_t> dependent_offsets_, dependents_;  // stencils in which a vertex is a or b
  std::vector<uint32_t> edge_offsets_, edge_targets_;
  std::vector<double> edge_lengths_;

  std::vector<double> distance_;
  std::vector<uint8_t> accepted_;
  std::vector<uint32_t> settled_;
  std::vector<uint32_t> touched_;
  // Indexed binary heap of the trial vertices keyed by distance_ (decrease-key in place: on a
  // triangle mesh a vertex is lowered ~3 times before it is accepted, and stale entries of a
  // lazy heap cost a third of the run time).
  std::vector<uint32_t> heap_;
  std::vector<uint32_t> heap_position_;  // kInvalidIndex when not in the heap
  double limit_ = kInfiniteDistance;

  uint32_t obtuse_corners_ = 0, unfolded_corners_ = 0, degenerate_corners_ = 0;
};

// One field as a fresh vector (convenience over FastMarchingSolver).
std::vector<double> fast_marching_distances(const SurfaceMesh& mesh, const std::vector<Vertex>& sources,
                                            const FastMarchingOptions& options = {});

}  // namespace topomatch
