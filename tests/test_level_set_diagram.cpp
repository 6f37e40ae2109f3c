#include "core/error.h"
#include "geodesic/dijkstra.h"
#include "geodesic/farthest_pair.h"
#include "mesh/repair.h"
#include "mesh/surface_mesh.h"
#include "synth/articulated.h"
#include "synth/primitives.h"
#include "topology/level_set_diagram.h"

#include <gtest/gtest.h>

#include <cmath>

namespace topomatch {
namespace {

SurfaceMesh make_mesh(const TriangleSoup& soup) {
  return repair_mesh(soup).mesh;
}

SurfaceMesh creature(CreatureClass c, uint64_t seed, double resolution = 64) {
  CreatureOptions o;
  o.creature = c;
  o.seed = seed;
  o.resolution = resolution;
  return make_mesh(make_creature(o));
}

uint32_t count(const LevelSetDiagram& d, CriticalKind kind) {
  uint32_t n = 0;
  for (const CriticalNode& node : d.nodes) n += node.kind == kind;
  return n;
}

// The tree invariants every diagram must satisfy.
void expect_tree(const SurfaceMesh& mesh, const LevelSetDiagram& d, Vertex source) {
  ASSERT_FALSE(d.nodes.empty());
  EXPECT_EQ(d.source, source.idx);
  EXPECT_EQ(d.nodes[0].kind, CriticalKind::kSource);
  EXPECT_EQ(d.nodes[0].vertex, source.idx);
  EXPECT_EQ(d.nodes[0].parent, kInvalidIndex);
  EXPECT_EQ(d.distance.size(), mesh.n_vertices());
  EXPECT_EQ(d.distance[source.idx], 0.0);
  for (uint32_t i = 1; i < d.nodes.size(); ++i) {
    const CriticalNode& n = d.nodes[i];
    ASSERT_LT(n.parent, i) << "node " << i;
    EXPECT_NE(n.kind, CriticalKind::kSource);
    ASSERT_LT(n.vertex, mesh.n_vertices());
    EXPECT_GE(n.distance, d.nodes[n.parent].distance) << "node " << i;
    EXPECT_DOUBLE_EQ(n.distance, d.distance[n.vertex]);
  }
}

TEST(LevelSetDiagram, diagram_is_a_tree_with_distances_growing_away_from_the_source) {
  for (int c = 0; c < kCreatureClassCount; ++c) {
    const SurfaceMesh mesh = creature(static_cast<CreatureClass>(c), 3);
    const Vertex s = farthest_pair(mesh, Vertex(0)).a;
    expect_tree(mesh, modified_level_set_diagram(mesh, s), s);
  }
}

// From one tip, every other end of the skeleton is a maximum and every branching a saddle.
TEST(LevelSetDiagram, maxima_are_the_limb_ends_seen_from_a_tip) {
  struct Case {
    CreatureClass creature;
    uint32_t ends;  // skeleton leaves: limbs, head, tail
  };
  const Case cases[] = {{CreatureClass::kBiped, 5},
                        {CreatureClass::kQuadruped, 6},
                        {CreatureClass::kOctopus, 9},
                        {CreatureClass::kSnake, 2}};
  for (const Case& k : cases)
    for (uint64_t seed = 1; seed <= 2; ++seed) {
      const SurfaceMesh mesh = creature(k.creature, seed);
      const LevelSetDiagram d = modified_level_set_diagram(mesh, farthest_pair(mesh, Vertex(0)).a);
      const uint32_t maxima = count(d, CriticalKind::kMaximum);
      EXPECT_GE(maxima + 1, k.ends - 1) << creature_class_name(k.creature) << " seed " << seed;
      EXPECT_LE(maxima + 1, k.ends + 1) << creature_class_name(k.creature) << " seed " << seed;
      EXPECT_EQ(count(d, CriticalKind::kMergeSaddle), 0u);  // genus 0
    }
}

TEST(LevelSetDiagram, sphere_and_tetrahedron_have_a_single_maximum) {
  for (const TriangleSoup& soup : {icosphere(3), tetrahedron()}) {
    const SurfaceMesh mesh = make_mesh(soup);
    const LevelSetDiagram d = modified_level_set_diagram(mesh, Vertex(0));
    expect_tree(mesh, d, Vertex(0));
    EXPECT_EQ(count(d, CriticalKind::kMaximum), 1u);
    EXPECT_EQ(count(d, CriticalKind::kSaddle), 0u);
  }
}

TEST(LevelSetDiagram, torus_fronts_split_and_merge) {
  const SurfaceMesh mesh = make_mesh(torus(2.0, 0.6, 48, 16));
  const LevelSetDiagram d = modified_level_set_diagram(mesh, Vertex(0));
  expect_tree(mesh, d, Vertex(0));
  EXPECT_GE(count(d, CriticalKind::kSaddle) + count(d, CriticalKind::kMergeSaddle), 1u);
  EXPECT_GE(count(d, CriticalKind::kMaximum), 1u);
}

TEST(LevelSetDiagram, open_cylinder_and_plane_give_valid_trees) {
  for (const TriangleSoup& soup : {open_cylinder(1.0, 4.0, 24, 20), grid_plane(2.0, 1.0, 20, 10)}) {
    const SurfaceMesh mesh = make_mesh(soup);
    const LevelSetDiagram d = modified_level_set_diagram(mesh, Vertex(0));
    expect_tree(mesh, d, Vertex(0));
    for (uint32_t v = 0; v < mesh.n_vertices(); ++v) EXPECT_TRUE(std::isfinite(d.distance[v]));
  }
}

TEST(LevelSetDiagram, sweeps_only_the_component_of_the_source) {
  TriangleSoup a = icosphere(2), b = icosphere(2);
  const uint32_t offset = static_cast<uint32_t>(a.positions.size());
  for (auto p : b.positions) a.positions.push_back({p[0] + 5.0, p[1], p[2]});
  for (auto t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const SurfaceMesh mesh = make_mesh(a);
  ASSERT_EQ(mesh.n_vertices(), 2 * offset);
  const LevelSetDiagram d = modified_level_set_diagram(mesh, Vertex(0));
  expect_tree(mesh, d, Vertex(0));
  uint32_t reached = 0;
  for (double x : d.distance) reached += std::isfinite(x);
  EXPECT_EQ(reached, offset);
  for (const CriticalNode& n : d.nodes) EXPECT_TRUE(std::isfinite(d.distance[n.vertex]));
}

TEST(LevelSetDiagram, sweep_of_the_edge_dijkstra_field_equals_the_default_sweep) {
  const SurfaceMesh mesh = creature(CreatureClass::kHand, 2);
  const std::vector<double> field = dijkstra_distances(mesh, {Vertex(7)});
  MlsdOptions o;
  o.distance_field = &field;
  const LevelSetDiagram a = modified_level_set_diagram(mesh, Vertex(7));
  const LevelSetDiagram b = modified_level_set_diagram(mesh, Vertex(7), o);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (size_t i = 0; i < a.nodes.size(); ++i) {
    EXPECT_EQ(a.nodes[i].vertex, b.nodes[i].vertex);
    EXPECT_EQ(a.nodes[i].kind, b.nodes[i].kind);
    EXPECT_EQ(a.nodes[i].parent, b.nodes[i].parent);
  }
}

TEST(LevelSetDiagram, front_search_removes_noise_maxima_of_a_noisy_surface) {
  CreatureOptions o;
  o.creature = CreatureClass::kOctopus;
  o.seed = 2;
  o.noise = 0.3;
  const SurfaceMesh mesh = make_mesh(make_creature(o));
  const Vertex s = farthest_pair(mesh, Vertex(0)).a;
  const LevelSetDiagram d = modified_level_set_diagram(mesh, s);
  expect_tree(mesh, d, s);
  const uint32_t maxima = count(d, CriticalKind::kMaximum);
  EXPECT_GE(maxima, 7u);
  EXPECT_LE(maxima, 10u);
}

TEST(LevelSetDiagram, isolated_source_gives_a_lone_minimum) {
  std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(5, 5, 5)};
  const SurfaceMesh mesh = SurfaceMesh::from_triangles(p, {{0, 1, 2}});
  const LevelSetDiagram d = modified_level_set_diagram(mesh, Vertex(3));
  ASSERT_EQ(d.nodes.size(), 1u);
  EXPECT_EQ(d.nodes[0].kind, CriticalKind::kSource);
  EXPECT_TRUE(std::isinf(d.distance[0]));
  const LevelSetDiagram t = modified_level_set_diagram(mesh, Vertex(0));
  expect_tree(mesh, t, Vertex(0));
  EXPECT_EQ(count(t, CriticalKind::kMaximum), 1u);  // the triangle's last vertex closes the front
}

TEST(LevelSetDiagram, rejects_a_source_out_of_range_and_a_wrong_field) {
  const SurfaceMesh mesh = make_mesh(tetrahedron());
  EXPECT_THROW(modified_level_set_diagram(mesh, Vertex(4)), Error);
  const std::vector<double> short_field(2, 0.0);
  MlsdOptions o;
  o.distance_field = &short_field;
  EXPECT_THROW(modified_level_set_diagram(mesh, Vertex(0), o), Error);
}

}  // namespace
}  // namespace topomatch
