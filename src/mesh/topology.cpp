#include "mesh/topology.h"

namespace topomatch {

VertexComponents vertex_components(const SurfaceMesh& mesh) {
  const uint32_t n = mesh.n_vertices();
  VertexComponents out;
  out.label.assign(n, kInvalidIndex);
  std::vector<uint32_t> stack;
  const auto& off = mesh.adjacency_offsets();
  const auto& adj = mesh.adjacency_targets();
  for (uint32_t s = 0; s < n; ++s) {
    if (out.label[s] != kInvalidIndex) continue;
    const uint32_t c = out.count++;
    out.label[s] = c;
    stack.push_back(s);
    while (!stack.empty()) {
      const uint32_t v = stack.back();
      stack.pop_back();
      for (uint32_t k = off[v]; k < off[v + 1]; ++k)
        if (out.label[adj[k]] == kInvalidIndex) {
          out.label[adj[k]] = c;
          stack.push_back(adj[k]);
        }
    }
  }
  return out;
}

MeshTopology mesh_topology(const SurfaceMesh& mesh) {
  MeshTopology t;
  const VertexComponents vc = vertex_components(mesh);
  const std::vector<uint32_t>& comp = vc.label;
  std::vector<int64_t> chi(vc.count, 0), loops(vc.count, 0);
  std::vector<char> has_face(vc.count, 0);
  for (uint32_t f = 0; f < mesh.n_faces(); ++f) has_face[comp[mesh.triangles()[f][0]]] = 1;
  for (uint32_t v = 0; v < mesh.n_vertices(); ++v) ++chi[comp[v]];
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
  for (uint32_t c = 0; c < vc.count; ++c) {
    if (!has_face[c]) continue;  // an isolated vertex
    ++t.components;
    t.euler_characteristic += chi[c];
    t.boundary_loops += static_cast<uint32_t>(loops[c]);
    t.genus += (2 - loops[c] - chi[c]) / 2;
  }
  t.closed = t.boundary_loops == 0;
  return t;
}

}  // namespace topomatch
