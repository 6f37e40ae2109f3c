#include "mesh/surface_mesh.h"

#include "core/error.h"
#include "mesh/edge_sides.h"

#include <algorithm>
#include <string>

namespace topomatch {

SurfaceMesh SurfaceMesh::from_triangles(std::vector<Vec3> positions,
                                        const std::vector<std::array<uint32_t, 3>>& triangles) {
  SurfaceMesh m;
  const uint32_t nv = static_cast<uint32_t>(positions.size());
  if (positions.size() >= kInvalidIndex || triangles.size() >= kInvalidIndex / 3)
    fail(ErrorCode::kLimitExceeded, "mesh too large for 32-bit handles");
  const uint32_t nf = static_cast<uint32_t>(triangles.size());
  for (uint32_t f = 0; f < nf; ++f) {
    const auto& t = triangles[f];
    for (int i = 0; i < 3; ++i)
      if (t[i] >= nv) fail(ErrorCode::kInvalidMesh, "face " + std::to_string(f) + " index out of range");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      fail(ErrorCode::kInvalidMesh, "face " + std::to_string(f) + " repeats a vertex");
  }
  m.positions_ = std::move(positions);
  m.triangles_ = triangles;

  // Pair the 3*nf face halfedges by undirected edge: sort (edge key, corner) so that the edge
  // numbering is deterministic, then halfedge 2e is the first face side and 2e+1 its opposite.
  const std::vector<EdgeSide> sides = sorted_edge_sides(triangles, nv);
  std::vector<uint32_t> corner_halfedge(sides.size());
  uint32_t n_edges = 0;
  for (size_t i = 0; i < sides.size();) {
    size_t j = i + 1;
    while (j < sides.size() && sides[j].lo == sides[i].lo && sides[j].hi == sides[i].hi) ++j;
    if (j - i > 2)
      fail(ErrorCode::kInvalidMesh, "non-manifold edge (" + std::to_string(sides[i].lo) + ", " +
                                        std::to_string(sides[i].hi) + ") has " +
                                        std::to_string(j - i) + " faces");
    if (j - i == 2) {
      const uint32_t c0 = sides[i].corner, c1 = sides[i + 1].corner;
      const uint32_t a0 = triangles[c0 / 3][c0 % 3];
      const uint32_t a1 = triangles[c1 / 3][c1 % 3];
      if (a0 == a1) fail(ErrorCode::kInvalidMesh, "inconsistent orientation across an edge");
      corner_halfedge[c1] = 2 * n_edges + 1;
    }
    corner_halfedge[sides[i].corner] = 2 * n_edges;
    ++n_edges;
    i = j;
  }

  const uint32_t nh = 2 * n_edges;
  m.to_vertex_.assign(nh, Vertex());
  m.next_.assign(nh, Halfedge());
  m.prev_.assign(nh, Halfedge());
  m.face_.assign(nh, Face());
  m.face_halfedge_.resize(nf);
  m.vertex_halfedge_.assign(nv, Halfedge());

  for (uint32_t f = 0; f < nf; ++f) {
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t h = corner_halfedge[3 * f + i];
      const uint32_t hn = corner_halfedge[3 * f + (i + 1) % 3];
      m.to_vertex_[h] = Vertex(triangles[f][(i + 1) % 3]);
      m.to_vertex_[h ^ 1u] = Vertex(triangles[f][i]);  // the opposite side, boundary or not
      m.next_[h] = Halfedge(hn);
      m.prev_[hn] = Halfedge(h);
      m.face_[h] = Face(f);
    }
    m.face_halfedge_[f] = Halfedge(corner_halfedge[3 * f]);
  }

  // Outgoing halfedge per vertex, preferring a boundary one so circulation starts at the border.
  std::vector<uint32_t> out_count(nv, 0), boundary_out(nv, 0);
  for (uint32_t h = 0; h < nh; ++h) {
    const uint32_t from = m.to_vertex_[h ^ 1u].idx;
    ++out_count[from];
    if (!m.face_[h].is_valid()) {
      if (++boundary_out[from] > 1)
        fail(ErrorCode::kInvalidMesh, "non-manifold vertex " + std::to_string(from));
      m.vertex_halfedge_[from] = Halfedge(h);
    } else if (!m.vertex_halfedge_[from].is_valid()) {
      m.vertex_halfedge_[from] = Halfedge(h);
    }
  }
  // Link boundary halfedges into loops: the next of a boundary halfedge ending at v is v's
  // (unique) outgoing boundary halfedge.
  for (uint32_t h = 0; h < nh; ++h) {
    if (m.face_[h].is_valid()) continue;
    const uint32_t v = m.to_vertex_[h].idx;
    const Halfedge hn = m.vertex_halfedge_[v];
    m.next_[h] = hn;
    m.prev_[hn.idx] = Halfedge(h);
  }

  // A vertex whose fan does not reach all its outgoing halfedges joins two surface sheets.
  m.adj_offsets_.assign(static_cast<size_t>(nv) + 1, 0);
  m.adj_targets_.reserve(nh);
  for (uint32_t v = 0; v < nv; ++v) {
    uint32_t seen = 0;
    const Halfedge start = m.vertex_halfedge_[v];
    if (start.is_valid()) {
      Halfedge h = start;
      do {
        m.adj_targets_.push_back(m.to_vertex_[h.idx].idx);
        if (++seen > out_count[v]) break;
        h = m.ccw_rotated(h);
      } while (h != start);
    }
    if (seen != out_count[v]) fail(ErrorCode::kInvalidMesh, "non-manifold vertex " + std::to_string(v));
    m.adj_offsets_[v + 1] = static_cast<uint32_t>(m.adj_targets_.size());
  }
  return m;
}

bool SurfaceMesh::is_valid() const {
  const uint32_t nh = n_halfedges();
  for (uint32_t h = 0; h < nh; ++h) {
    const Halfedge he(h);
    if (!to_vertex(he).is_valid() || to_vertex(he).idx >= n_vertices()) return false;
    if (!next(he).is_valid() || prev(next(he)) != he || next(prev(he)) != he) return false;
    if (from_vertex(next(he)) != to_vertex(he)) return false;
    if (to_vertex(he) == from_vertex(he)) return false;
    if (is_boundary(he) && is_boundary(opposite(he))) return false;
    if (!is_boundary(he)) {
      if (next(next(next(he))) != he) return false;
      if (face(next(he)) != face(he)) return false;
    }
  }
  for (uint32_t f = 0; f < n_faces(); ++f) {
    const Halfedge h = halfedge(Face(f));
    if (face(h) != Face(f)) return false;
    if (from_vertex(h).idx != triangles_[f][0]) return false;
  }
  for (uint32_t v = 0; v < n_vertices(); ++v) {
    const Halfedge h = halfedge(Vertex(v));
    if (h.is_valid() && from_vertex(h) != Vertex(v)) return false;
  }
  return true;
}

}  // namespace topomatch
