// Half-edge structure and topological statistics.
#include "core/error.h"
#include "mesh/surface_mesh.h"
#include "mesh/topology.h"

#include <gtest/gtest.h>

#include <set>

namespace topomatch {
namespace {

SurfaceMesh tetrahedron() {
  std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  return SurfaceMesh::from_triangles(p, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
}

// Unit square split into two triangles: an open disk.
SurfaceMesh square() {
  std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  return SurfaceMesh::from_triangles(p, {{0, 1, 2}, {0, 2, 3}});
}

// A torus as an n x m grid with wrap-around.
SurfaceMesh grid_torus(uint32_t n, uint32_t m) {
  std::vector<Vec3> p;
  std::vector<std::array<uint32_t, 3>> t;
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      p.emplace_back((2 + std::cos(v)) * std::cos(u), (2 + std::cos(v)) * std::sin(u), std::sin(v));
    }
  auto id = [&](uint32_t i, uint32_t j) { return (i % n) * m + (j % m); };
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = 0; j < m; ++j) {
      t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return SurfaceMesh::from_triangles(p, t);
}

TEST(SurfaceMesh, tetrahedron_has_consistent_connectivity) {
  const SurfaceMesh m = tetrahedron();
  EXPECT_TRUE(m.is_valid());
  EXPECT_EQ(m.n_vertices(), 4u);
  EXPECT_EQ(m.n_faces(), 4u);
  EXPECT_EQ(m.n_edges(), 6u);
  for (uint32_t v = 0; v < 4; ++v) {
    EXPECT_FALSE(m.is_boundary(Vertex(v)));
    EXPECT_EQ(m.valence(Vertex(v)), 3u);
    std::set<uint32_t> nb;
    m.for_each_neighbor(Vertex(v), [&](Vertex w) { nb.insert(w.idx); });
    EXPECT_EQ(nb.size(), 3u);
    EXPECT_EQ(nb.count(v), 0u);
  }
  for (uint32_t h = 0; h < m.n_halfedges(); ++h) {
    const Halfedge he(h);
    EXPECT_EQ(m.to_vertex(SurfaceMesh::opposite(he)), m.from_vertex(he));
    EXPECT_FALSE(m.is_boundary(he));
  }
}

TEST(SurfaceMesh, csr_adjacency_matches_circulation) {
  const SurfaceMesh m = grid_torus(8, 6);
  for (uint32_t v = 0; v < m.n_vertices(); ++v) {
    std::vector<uint32_t> circ;
    m.for_each_neighbor(Vertex(v), [&](Vertex w) { circ.push_back(w.idx); });
    const auto& off = m.adjacency_offsets();
    std::vector<uint32_t> csr(m.adjacency_targets().begin() + off[v], m.adjacency_targets().begin() + off[v + 1]);
    EXPECT_EQ(circ, csr);
  }
}

TEST(SurfaceMesh, open_square_has_one_boundary_loop) {
  const SurfaceMesh m = square();
  EXPECT_TRUE(m.is_valid());
  EXPECT_EQ(m.n_edges(), 5u);
  for (uint32_t v = 0; v < 4; ++v) EXPECT_TRUE(m.is_boundary(Vertex(v)));
  const MeshTopology t = mesh_topology(m);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.boundary_loops, 1u);
  EXPECT_EQ(t.euler_characteristic, 1);
  EXPECT_EQ(t.genus, 0);
  EXPECT_FALSE(t.closed);
}

TEST(SurfaceMesh, boundary_halfedges_form_a_cycle) {
  const SurfaceMesh m = square();
  Halfedge start;
  for (uint32_t h = 0; h < m.n_halfedges(); ++h)
    if (m.is_boundary(Halfedge(h))) start = Halfedge(h);
  ASSERT_TRUE(start.is_valid());
  Halfedge h = start;
  int steps = 0;
  do {
    EXPECT_TRUE(m.is_boundary(h));
    h = m.next(h);
  } while (h != start && ++steps < 100);
  EXPECT_EQ(steps, 3);
}

TEST(MeshTopology, torus_has_genus_one) {
  const SurfaceMesh m = grid_torus(12, 8);
  EXPECT_TRUE(m.is_valid());
  const MeshTopology t = mesh_topology(m);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.euler_characteristic, 0);
  EXPECT_EQ(t.genus, 1);
  EXPECT_TRUE(t.closed);
}

TEST(MeshTopology, counts_components_and_ignores_isolated_vertices) {
  std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {5, 5, 5},
                         {10, 0, 0}, {11, 0, 0}, {10, 1, 0}, {10, 0, 1}};
  const SurfaceMesh m = SurfaceMesh::from_triangles(
      p, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {5, 7, 6}, {5, 6, 8}, {5, 8, 7}, {6, 7, 8}});
  EXPECT_TRUE(m.is_isolated(Vertex(4)));
  const VertexComponents comp = vertex_components(m);
  EXPECT_EQ(comp.count, 3u);  // the isolated vertex is a component of its own
  EXPECT_EQ(comp.label[0], 0u);
  EXPECT_EQ(comp.label[4], 1u);
  EXPECT_EQ(comp.label[8], 2u);
  const MeshTopology t = mesh_topology(m);
  EXPECT_EQ(t.components, 2u);  // components with faces
  EXPECT_EQ(t.euler_characteristic, 4);
  EXPECT_EQ(t.genus, 0);
}

TEST(SurfaceMesh, rejects_non_manifold_edge) {
  std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  try {
    SurfaceMesh::from_triangles(p, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
    FAIL() << "accepted an edge with three faces";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidMesh);
  }
}

TEST(SurfaceMesh, rejects_inconsistent_orientation) {
  std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  EXPECT_THROW(SurfaceMesh::from_triangles(p, {{0, 1, 2}, {0, 3, 2}}), Error);
}

TEST(SurfaceMesh, rejects_bowtie_vertex) {
  // Two triangles touching at vertex 0 only: the vertex has two boundary fans.
  std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  EXPECT_THROW(SurfaceMesh::from_triangles(p, {{0, 1, 2}, {0, 3, 4}}), Error);
}

TEST(SurfaceMesh, rejects_out_of_range_and_repeated_indices) {
  std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  EXPECT_THROW(SurfaceMesh::from_triangles(p, {{0, 1, 3}}), Error);
  EXPECT_THROW(SurfaceMesh::from_triangles(p, {{0, 1, 1}}), Error);
}

}  // namespace
}  // namespace topomatch
