// Subdivision for tests and benchmarks that need a dense mesh of a known surface.
#pragma once

#include "mesh/surface_mesh.h"

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace topomatch::testing {

// One step of Loop's subdivision (Loop 1987, with Warren's beta = 3 / 8n) or, with loop = false,
// of midpoint subdivision (the same surface, four times the faces). Closed meshes only.
inline SurfaceMesh subdivided(const SurfaceMesh& m, bool loop) {
  const uint32_t nv = m.n_vertices();
  std::vector<Vec3> p(nv + m.n_edges());
  for (uint32_t v = 0; v < nv; ++v) {
    if (!loop) {
      p[v] = m.position(Vertex(v));
      continue;
    }
    const double n = m.valence(Vertex(v)), beta = n == 3 ? 3.0 / 16 : 3.0 / (8 * n);
    Vec3 sum = Vec3::Zero();
    m.for_each_neighbor(Vertex(v), [&](Vertex w) { sum += m.position(w); });
    p[v] = (1 - n * beta) * m.position(Vertex(v)) + beta * sum;
  }
  for (uint32_t e = 0; e < m.n_edges(); ++e) {
    const Halfedge h = m.halfedge(Edge(e), 0), o = m.halfedge(Edge(e), 1);
    const Vec3 a = m.position(m.from_vertex(h)), b = m.position(m.to_vertex(h));
    if (!loop) {
      p[nv + e] = 0.5 * (a + b);
      continue;
    }
    const Vec3 c = m.position(m.to_vertex(m.next(h))), d = m.position(m.to_vertex(m.next(o)));
    p[nv + e] = 0.375 * (a + b) + 0.125 * (c + d);
  }
  std::vector<std::array<uint32_t, 3>> tris;
  for (uint32_t f = 0; f < m.n_faces(); ++f) {
    const Halfedge h0 = m.halfedge(Face(f)), h1 = m.next(h0), h2 = m.next(h1);
    const uint32_t a = m.from_vertex(h0).idx, b = m.to_vertex(h0).idx, c = m.to_vertex(h1).idx;
    const uint32_t ab = nv + SurfaceMesh::edge(h0).idx, bc = nv + SurfaceMesh::edge(h1).idx,
                   ca = nv + SurfaceMesh::edge(h2).idx;
    tris.push_back({a, ab, ca});
    tris.push_back({ab, b, bc});
    tris.push_back({ca, bc, c});
    tris.push_back({ab, bc, ca});
  }
  return SurfaceMesh::from_triangles(std::move(p), tris);
}

}  // namespace topomatch::testing
