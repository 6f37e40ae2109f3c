// The project's half-edge mesh: typed 32-bit handles over plain arrays (after pmp's SurfaceMesh).
// Triangles only. Halfedges come in pairs: opposite(h) = h ^ 1, edge(h) = h / 2. A boundary
// halfedge has no face. Built only from a soup that repair has made edge- and vertex-manifold and
// consistently oriented; from_triangles throws ErrorCode::kInvalidMesh otherwise.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace topomatch {

using Vec3 = Eigen::Vector3d;
constexpr uint32_t kInvalidIndex = std::numeric_limits<uint32_t>::max();

template <class Tag>
struct Handle {
  uint32_t idx = kInvalidIndex;
  constexpr Handle() = default;
  constexpr explicit Handle(uint32_t i) : idx(i) {}
  constexpr bool is_valid() const { return idx != kInvalidIndex; }
  constexpr bool operator==(Handle o) const { return idx == o.idx; }
  constexpr bool operator!=(Handle o) const { return idx != o.idx; }
  constexpr bool operator<(Handle o) const { return idx < o.idx; }
};
struct VertexTag {};
struct HalfedgeTag {};
struct EdgeTag {};
struct FaceTag {};
using Vertex = Handle<VertexTag>;
using Halfedge = Handle<HalfedgeTag>;
using Edge = Handle<EdgeTag>;
using Face = Handle<FaceTag>;

class SurfaceMesh {
 public:
  SurfaceMesh() = default;

  // Builds the connectivity. Unreferenced vertices are kept as isolated vertices (repair removes
  // them before this is called). Throws Error(kInvalidMesh) on a non-manifold or inconsistently
  // oriented input.
  static SurfaceMesh from_triangles(std::vector<Vec3> positions,
                                    const std::vector<std::array<uint32_t, 3>>& triangles);

  uint32_t n_vertices() const { return static_cast<uint32_t>(positions_.size()); }
  uint32_t n_faces() const { return static_cast<uint32_t>(face_halfedge_.size()); }
  uint32_t n_halfedges() const { return static_cast<uint32_t>(to_vertex_.size()); }
  uint32_t n_edges() const { return n_halfedges() / 2; }

  const Vec3& position(Vertex v) const { return positions_[v.idx]; }
  const std::vector<Vec3>& positions() const { return positions_; }
  const std::vector<std::array<uint32_t, 3>>& triangles() const { return triangles_; }

  // Outgoing halfedge of v; for a boundary vertex it is a boundary halfedge. Invalid if isolated.
  Halfedge halfedge(Vertex v) const { return vertex_halfedge_[v.idx]; }
  Halfedge halfedge(Face f) const { return face_halfedge_[f.idx]; }
  Halfedge halfedge(Edge e, int i) const { return Halfedge(e.idx * 2 + static_cast<uint32_t>(i)); }

  Vertex to_vertex(Halfedge h) const { return to_vertex_[h.idx]; }
  Vertex from_vertex(Halfedge h) const { return to_vertex_[opposite(h).idx]; }
  Halfedge next(Halfedge h) const { return next_[h.idx]; }
  Halfedge prev(Halfedge h) const { return prev_[h.idx]; }
  static Halfedge opposite(Halfedge h) { return Halfedge(h.idx ^ 1u); }
  static Edge edge(Halfedge h) { return Edge(h.idx >> 1); }
  Face face(Halfedge h) const { return face_[h.idx]; }

  bool is_boundary(Halfedge h) const { return !face_[h.idx].is_valid(); }
  bool is_boundary(Edge e) const {
    return is_boundary(halfedge(e, 0)) || is_boundary(halfedge(e, 1));
  }
  bool is_boundary(Vertex v) const {
    Halfedge h = halfedge(v);
    return !h.is_valid() || is_boundary(h);
  }
  bool is_isolated(Vertex v) const { return !halfedge(v).is_valid(); }

  // Next outgoing halfedge around the from-vertex, counter-clockwise: opposite(prev(h)).
  Halfedge ccw_rotated(Halfedge h) const { return opposite(prev(h)); }

  std::array<Vertex, 3> face_vertices(Face f) const {
    const auto& t = triangles_[f.idx];
    return {Vertex(t[0]), Vertex(t[1]), Vertex(t[2])};
  }

  // Calls fn(Halfedge out) for every outgoing halfedge of v, starting at halfedge(v).
  template <class Fn>
  void for_each_outgoing(Vertex v, Fn&& fn) const {
    const Halfedge start = halfedge(v);
    if (!start.is_valid()) return;
    Halfedge h = start;
    do {
      fn(h);
      h = ccw_rotated(h);
    } while (h != start);
  }

  // Calls fn(Vertex w) for every neighbour of v.
  template <class Fn>
  void for_each_neighbor(Vertex v, Fn&& fn) const {
    for_each_outgoing(v, [&](Halfedge h) { fn(to_vertex(h)); });
  }

  uint32_t valence(Vertex v) const {
    uint32_t n = 0;
    for_each_outgoing(v, [&](Halfedge) { ++n; });
    return n;
  }

  // Compressed vertex adjacency (CSR) for fast graph sweeps: neighbours of v are
  // adjacency_targets()[adjacency_offsets()[v] .. adjacency_offsets()[v+1]).
  const std::vector<uint32_t>& adjacency_offsets() const { return adj_offsets_; }
  const std::vector<uint32_t>& adjacency_targets() const { return adj_targets_; }

  // Checks every connectivity invariant; returns false on the first violation (used by tests).
  bool is_valid() const;

 private:
  std::vector<Vec3> positions_;
  std::vector<std::array<uint32_t, 3>> triangles_;
  std::vector<Halfedge> vertex_halfedge_;
  std::vector<Halfedge> face_halfedge_;
  std::vector<Vertex> to_vertex_;
  std::vector<Halfedge> next_;
  std::vector<Halfedge> prev_;
  std::vector<Face> face_;
  std::vector<uint32_t> adj_offsets_;
  std::vector<uint32_t> adj_targets_;
};

}  // namespace topomatch
