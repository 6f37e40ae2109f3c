#include "mesh/topology.h"

namespace topomatch {

std::vector<uint32_t> vertex_components(const SurfaceMesh& mesh, uint32_t* count) {
  const uint32_t n = mesh.n_vertices();
  std::vector<uint32_t> comp(n, kInvalidIndex);
  std::vector<uint32_t> stack;
  const auto& off = mesh.adjacency_offsets();
  const auto& adj = mesh.adjacency_targets();
  uint32_t c = 0;
  for (uint32_t s = 0; s < n; ++s) {
    if (comp[s] != kInvalidIndex || mesh.is_isolated(Vertex(s))) continue;
    comp[s] = c;
    stack.push_back(s);
    while (!stack.empty()) {
      const uint32_t v = stack.back();
      stack.pop_back();
      for (uint32_t k = off[v]; k < off[v + 1]; ++k)
        if (comp[adj[k]] == kInvalidIndex) {
          comp[adj[k]] = c;
          stack.push_back(adj[k]);
        }
    }
    ++c;
  }
  if (count) *count = c;
  return comp;
}

MeshTopology mesh_topology(const SurfaceMesh& mesh) {
  MeshTopology t;
  const std::vector<uint32_t> comp = vertex_components(mesh, &t.components);
  std::vector<int64_t> chi(t.components, 0), loops(t.components, 0);
  for (uint32_t v = 0; v < mesh.n_vertices(); ++v)
    if (comp[v] != kInvalidIndex) ++chi[comp[v]];
  for (uint32_t e = 0; e < mesh.n_edges(); ++e) --chi[comp[mesh.to_vertex(mesh.halfedge(Edge(e), 0)).idx]];
  for (uint32_t f = 0; f < mesh.n_faces(); ++f) ++chi[comp[mesh.triangles()[f][0]]];
  std::vector<char> seen(mesh.n_halfedges(), 0);
  for (uint32_t h = 0; h < mesh.n_halfedges(); ++h) {
    if (seen[h] || !mesh.is_boundary(Halfedge(h))) continue;
    ++loops[comp[mesh.to_vertex(Halfedge(h)).idx]];
    Halfedge x(h);
    do {
      seen[x.idx] = 1;
      x = mesh.next(x);
    } while (x.idx != h && !seen[x.idx]);
  }
  for (uint32_t c = 0; c < t.components; ++c) {
    t.euler_characteristic += chi[c];
    t.boundary_loops += static_cast<uint32_t>(loops[c]);
    t.genus += (2 - loops[c] - chi[c]) / 2;
  }
  t.closed = t.boundary_loops == 0;
  return t;
}

}  // namespace topomatch
