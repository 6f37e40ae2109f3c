#include "core/error.h"
#include "mesh/repair.h"
#include "mesh/surface_mesh.h"
#include "synth/articulated.h"
#include "synth/primitives.h"
#include "topology/bidirectional_analysis.h"
#include "topomatch.h"
#include "support/option_refusal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace topomatch {
namespace {

SurfaceMesh make_mesh(const TriangleSoup& soup) {
  return repair_mesh(soup).mesh;
}

TriangleSoup creature_soup(CreatureClass c, uint64_t seed) {
  CreatureOptions o;
  o.creature = c;
  o.seed = seed;
  o.resolution = 64;
  return make_creature(o);
}

uint32_t protrusions(const BdlaResult& r) {
  uint32_t n = 0;
  for (const BoundedRegion& g : r.regions) n += g.kind == RegionKind::kProtrusion;
  return n;
}

// The partition and region-tree invariants of the contract with the feature stage.
void expect_partition(const SurfaceMesh& mesh, const BdlaResult& r) {
  const uint32_t n = mesh.n_vertices();
  ASSERT_EQ(r.region_of_vertex.size(), n);
  ASSERT_FALSE(r.regions.empty());
  EXPECT_EQ(r.regions.back().kind, RegionKind::kFinal);
  EXPECT_EQ(r.regions.back().parent, kInvalidIndex);
  EXPECT_TRUE(r.regions.back().ring.empty());
  EXPECT_EQ(r.diagrams.size(), r.seeds.size());
  std::vector<uint32_t> seen(n, 0);
  const auto& off = mesh.adjacency_offsets();
  const auto& tgt = mesh.adjacency_targets();
  for (uint32_t i = 0; i < r.regions.size(); ++i) {
    const BoundedRegion& g = r.regions[i];
    EXPECT_FALSE(g.vertices.empty()) << "region " << i;
    EXPECT_TRUE(std::is_sorted(g.vertices.begin(), g.vertices.end()));
    EXPECT_TRUE(std::is_sorted(g.ring.begin(), g.ring.end()));
    EXPECT_GT(g.area, 0.0);
    if (i + 1 < r.regions.size()) {
      EXPECT_NE(g.kind, RegionKind::kFinal);
    }
    for (uint32_t v : g.vertices) {
      ASSERT_LT(v, n);
      ++seen[v];
      EXPECT_EQ(r.region_of_vertex[v], i);
    }
    // Rings lie on the region's boundary toward regions extracted later.
    for (uint32_t t : g.ring) {
      EXPECT_EQ(r.region_of_vertex[t], i);
      bool outward = false;
      for (uint32_t k = off[t]; k < off[t + 1]; ++k) outward |= r.region_of_vertex[tgt[k]] > i;
      EXPECT_TRUE(outward) << "ring vertex " << t << " of region " << i;
    }
    if (g.kind == RegionKind::kProtrusion) {
      ASSERT_LT(g.tip, n);
      EXPECT_EQ(r.region_of_vertex[g.tip], i);
    }
    if (g.parent != kInvalidIndex) {
      ASSERT_LT(g.parent, r.regions.size());
      EXPECT_GT(g.parent, i);  // grown later, from this region's ring
      const auto& ch = r.regions[g.parent].children;
      EXPECT_TRUE(std::find(ch.begin(), ch.end(), i) != ch.end());
    }
    for (uint32_t c : g.children) EXPECT_EQ(r.regions[c].parent, i);
  }
  for (uint32_t v = 0; v < n; ++v) EXPECT_EQ(seen[v], 1u) << "vertex " << v;
}

// Protrusion regions are balls grown inside the free vertices: connected.
void expect_protrusions_connected(const SurfaceMesh& mesh, const BdlaResult& r) {
  const auto& off = mesh.adjacency_offsets();
  const auto& tgt = mesh.adjacency_targets();
  for (uint32_t i = 0; i < r.regions.size(); ++i) {
    const BoundedRegion& g = r.regions[i];
    if (g.kind != RegionKind::kProtrusion) continue;
    std::vector<uint8_t> seen(mesh.n_vertices(), 0);
    std::vector<uint32_t> stack{g.tip};
    seen[g.tip] = 1;
    size_t reached = 0;
    while (!stack.empty()) {
      const uint32_t v = stack.back();
      stack.pop_back();
      ++reached;
      for (uint32_t k = off[v]; k < off[v + 1]; ++k)
        if (!seen[tgt[k]] && r.region_of_vertex[tgt[k]] == i) {
          seen[tgt[k]] = 1;
          stack.push_back(tgt[k]);
        }
    }
    EXPECT_EQ(reached, g.vertices.size()) << "protrusion " << i;
  }
}

TEST(BidirectionalAnalysis, protrusion_regions_match_the_limbs_of_each_creature) {
  struct Case {
    CreatureClass creature;
    uint32_t lo, hi;  // expected protrusion count and tolerance
  };
  const Case cases[] = {
      {CreatureClass::kBiped, 5, 5},      // hands, feet, head
      {CreatureClass::kQuadruped, 5, 6},  // four legs, head, tail
      {CreatureClass::kHand, 6, 7},       // five fingers, wrist (+1 for the palm's edge)
      {CreatureClass::kOctopus, 8, 9},    // eight tentacles, +/- the mantle's top
      {CreatureClass::kSnake, 2, 2},      // both ends
      {CreatureClass::kTable, 4, 6},      // four legs (+ top corners the sources sit on)
  };
  for (const Case& k : cases)
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const SurfaceMesh mesh = make_mesh(creature_soup(k.creature, seed));
      const BdlaResult r = bidirectional_lsd_analysis(mesh);
      const uint32_t p = protrusions(r);
      EXPECT_GE(p, k.lo) << creature_class_name(k.creature) << " seed " << seed;
      EXPECT_LE(p, k.hi) << creature_class_name(k.creature) << " seed " << seed;
      expect_partition(mesh, r);
      expect_protrusions_connected(mesh, r);
      // Segment regions stop short of eating the body (BdlaOptions::min_final_fraction).
      double total = 0.0;
      for (const BoundedRegion& g : r.regions) total += g.area;
      EXPECT_GE(r.regions.back().area, 0.1 * total) << creature_class_name(k.creature) << " seed " << seed;
    }
}

TEST(BidirectionalAnalysis, result_is_deterministic) {
  const SurfaceMesh mesh = make_mesh(creature_soup(CreatureClass::kQuadruped, 5));
  const BdlaResult a = bidirectional_lsd_analysis(mesh);
  const BdlaResult b = bidirectional_lsd_analysis(mesh);
  EXPECT_EQ(a.seeds, b.seeds);
  EXPECT_EQ(a.clusters, b.clusters);
  EXPECT_EQ(a.region_of_vertex, b.region_of_vertex);
  ASSERT_EQ(a.regions.size(), b.regions.size());
  for (size_t i = 0; i < a.regions.size(); ++i) {
    EXPECT_EQ(a.regions[i].ring, b.regions[i].ring);
    EXPECT_EQ(a.regions[i].tip, b.regions[i].tip);
    EXPECT_EQ(a.regions[i].parent, b.regions[i].parent);
    EXPECT_EQ(a.regions[i].area, b.regions[i].area);
  }
}

TEST(BidirectionalAnalysis, region_count_is_invariant_under_rotation_and_scaling) {
  for (CreatureClass c : {CreatureClass::kBiped, CreatureClass::kOctopus}) {
    const TriangleSoup soup = creature_soup(c, 2);
    const BdlaResult base = bidirectional_lsd_analysis(make_mesh(soup));
    TriangleSoup moved = soup;
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Vec3(0.3, 1.0, -0.2).normalized()).toRotationMatrix();
    for (auto& p : moved.positions) {
      const Vec3 q = 3.5 * (rot * Vec3(p[0], p[1], p[2]));
      p = {q.x(), q.y(), q.z()};
    }
    const SurfaceMesh mesh = make_mesh(moved);
    const BdlaResult r = bidirectional_lsd_analysis(mesh);
    EXPECT_EQ(protrusions(r), protrusions(base)) << creature_class_name(c);
    expect_partition(mesh, r);
  }
}

TEST(BidirectionalAnalysis, shapes_without_limbs_give_a_well_defined_partition) {
  const TriangleSoup shapes[] = {icosphere(3),
                                 tetrahedron(),
                                 torus(2.0, 0.6, 48, 16),
                                 open_cylinder(1.0, 4.0, 24, 20),
                                 grid_plane(2.0, 1.0, 12, 6),
                                 cube(1.0, 6)};
  for (const TriangleSoup& soup : shapes) {
    const SurfaceMesh mesh = make_mesh(soup);
    const BdlaResult r = bidirectional_lsd_analysis(mesh);
    expect_partition(mesh, r);
  }
  // A sphere has no protrusion: every cap fails the normal-angle filter (Eq. 5.6).
  EXPECT_EQ(protrusions(bidirectional_lsd_analysis(make_mesh(icosphere(3)))), 0u);
}

TEST(BidirectionalAnalysis, analyses_the_largest_component_and_covers_the_others) {
  TriangleSoup a = creature_soup(CreatureClass::kSnake, 1);
  const TriangleSoup b = icosphere(2, 0.2);
  const uint32_t offset = static_cast<uint32_t>(a.positions.size());
  for (auto p : b.positions) a.positions.push_back({p[0] + 10.0, p[1], p[2]});
  for (auto t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const SurfaceMesh mesh = make_mesh(a);
  const BdlaResult r = bidirectional_lsd_analysis(mesh);
  expect_partition(mesh, r);
  EXPECT_EQ(protrusions(r), 2u);
  for (uint32_t s : r.seeds) EXPECT_LT(s, offset);
  for (uint32_t v = offset; v < mesh.n_vertices(); ++v)
    EXPECT_EQ(r.region_of_vertex[v], r.regions.size() - 1);  // the sphere joins the final region
}

TEST(BidirectionalAnalysis, isolated_vertices_and_a_lone_triangle_are_covered) {
  std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(5, 5, 5), Vec3(6, 6, 6)};
  const SurfaceMesh mesh = SurfaceMesh::from_triangles(p, {{0, 1, 2}});
  const BdlaResult r = bidirectional_lsd_analysis(mesh);
  ASSERT_EQ(r.region_of_vertex.size(), 5u);
  for (uint32_t v : r.region_of_vertex) EXPECT_LT(v, r.regions.size());
  EXPECT_EQ(r.regions.back().kind, RegionKind::kFinal);
  for (uint32_t s : r.seeds) EXPECT_LT(s, 3u);
}

TEST(BidirectionalAnalysis, more_seeds_by_farthest_point_sampling_keep_the_partition) {
  const SurfaceMesh mesh = make_mesh(creature_soup(CreatureClass::kHand, 1));
  BdlaOptions o;
  o.seed_count = 4;
  const BdlaResult r = bidirectional_lsd_analysis(mesh, o);
  EXPECT_EQ(r.seeds.size(), 4u);
  EXPECT_EQ(r.diagrams.size(), 4u);
  expect_partition(mesh, r);
  EXPECT_GE(protrusions(r), 6u);
  EXPECT_LE(protrusions(r), 8u);  // more slicing directions also find the palm's rounded corners
}

TEST(BidirectionalAnalysis, heat_method_sweeps_find_the_same_limbs) {
  for (CreatureClass c : {CreatureClass::kOctopus, CreatureClass::kBiped}) {
    const SurfaceMesh mesh = make_mesh(creature_soup(c, 1));
    BdlaOptions o;
    o.heat_method_lsd = true;
    const BdlaResult heat = bidirectional_lsd_analysis(mesh, o);
    expect_partition(mesh, heat);
    const uint32_t p = protrusions(heat);
    if (c == CreatureClass::kOctopus) {
      EXPECT_GE(p, 8u);
      EXPECT_LE(p, 9u);
    } else {
      EXPECT_EQ(p, 5u);
    }
  }
}

TEST(BidirectionalAnalysis, normal_angle_threshold_filters_protrusions) {
  const SurfaceMesh mesh = make_mesh(creature_soup(CreatureClass::kOctopus, 1));
  BdlaOptions strict;
  strict.normal_angle_threshold_deg = 179.0;  // no region's normals turn that far on average
  const BdlaResult r = bidirectional_lsd_analysis(mesh, strict);
  EXPECT_EQ(protrusions(r), 0u);
  expect_partition(mesh, r);
}

TEST(BidirectionalAnalysis, rejects_invalid_options) {
  const SurfaceMesh mesh = make_mesh(tetrahedron());
  BdlaOptions o;
  o.seed_count = 0;
  EXPECT_THROW(bidirectional_lsd_analysis(mesh, o), Error);
  o = {};
  o.normal_angle_threshold_deg = std::nan("");
  EXPECT_THROW(bidirectional_lsd_analysis(mesh, o), Error);
  o = {};
  o.source_parent_fraction = 2.0;
  EXPECT_THROW(bidirectional_lsd_analysis(mesh, o), Error);
  o = {};
  o.min_final_fraction = -0.5;
  EXPECT_THROW(bidirectional_lsd_analysis(mesh, o), Error);
  o = {};
  o.seed_count = kMaxBdlaSeeds + 1;
  EXPECT_THROW(bidirectional_lsd_analysis(mesh, o), Error);
  o = {};
  o.seed_count = 1;  // one sweep: not bidirectional
  EXPECT_THROW(bidirectional_lsd_analysis(mesh, o), Error);
  EXPECT_THROW(bidirectional_lsd_analysis(SurfaceMesh()), Error);
}

using testing::CDescribe;
using testing::refusal;

// check_bdla_options holds the bounds for C++ callers and for the C ABI's fields (the shared ones
// and tm_bdla_describe_options): at each bound both take the value just inside and refuse the one
// just outside, with the same message but for the field's name.
TEST(BidirectionalAnalysis, cpp_and_c_abi_refuse_the_same_options_at_each_bound) {
  struct Case {
    uint32_t seeds;
    double angle;
    double final_fraction;
    const char* refused;  // the message after the field's prefix, "" when taken
    bool shared;          // tm_describe_options has the field (seed_count, normal_angle_threshold_deg)
  };
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const char* seeds = "seed_count must be in [2, 64]";
  const char* angle = "normal_angle_threshold_deg must be in [0, 180]";
  const char* final_fraction = "min_final_fraction must be in [0, 1]";
  const std::vector<Case> cases = {
      {kMinBdlaSeeds, 50, 0.3, "", true},
      {kMaxBdlaSeeds, 50, 0.3, "", true},
      {kMinBdlaSeeds - 1, 50, 0.3, seeds, true},
      {kMaxBdlaSeeds + 1, 50, 0.3, seeds, true},
      {0, 50, 0.3, seeds, true},
      {4, 0.0, 0.3, "", true},
      {4, 180.0, 0.3, "", true},
      {4, std::nextafter(0.0, -1.0), 0.3, angle, true},
      {4, std::nextafter(180.0, 181.0), 0.3, angle, true},
      {4, nan, 0.3, angle, true},
      {4, inf, 0.3, angle, true},
      {4, 50, 0.0, "", false},
      {4, 50, 1.0, "", false},
      {4, 50, std::nextafter(0.0, -1.0), final_fraction, false},
      {4, 50, std::nextafter(1.0, 2.0), final_fraction, false},
      {4, 50, nan, final_fraction, false},
  };
  const SurfaceMesh mesh = make_mesh(tetrahedron());
  const CDescribe c;
  for (const Case& k : cases) {
    SCOPED_TRACE(std::to_string(k.seeds) + " seeds, angle " + std::to_string(k.angle) + ", final " +
                 std::to_string(k.final_fraction));
    const std::string refused = k.refused;
    const auto named = [&](const std::string& prefix) { return refused.empty() ? "" : prefix + refused; };
    BdlaOptions o;
    o.seed_count = k.seeds;
    o.normal_angle_threshold_deg = k.angle;
    o.min_final_fraction = k.final_fraction;
    EXPECT_EQ(refusal([&] { check_bdla_options(o); }), named("bidirectional analysis: "));
    EXPECT_EQ(refusal([&] { bidirectional_lsd_analysis(mesh, o); }), named("bidirectional analysis: "));

    tm_bdla_describe_options l;
    tm_bdla_describe_options_init(&l, sizeof l);
    l.seed_count = k.seeds;
    l.normal_angle_threshold_deg = k.angle;
    l.min_final_fraction = k.final_fraction;
    tm_describe_options d;
    tm_describe_options_init(&d, sizeof d);
    d.kind = TM_SIGNATURE_BDLA;
    d.next = &l;
    EXPECT_EQ(c.refusal(d), named("tm_bdla_describe_options."));
    d.next = nullptr;
    d.seed_count = k.seeds;
    d.normal_angle_threshold_deg = k.angle;
    EXPECT_EQ(c.refusal(d), k.shared ? named("") : "");
  }
  // Only C++ callers can set these.
  BdlaOptions o;
  o.source_parent_fraction = std::nextafter(1.0, 2.0);
  EXPECT_EQ(refusal([&] { check_bdla_options(o, "x."); }), "x.source_parent_fraction must be in [0, 1]");
  o = {};
  const std::vector<double> field(4, 0.0);
  o.lsd.distance_field = &field;
  EXPECT_EQ(refusal([&] { check_bdla_options(o); }),
            "bidirectional analysis: lsd.distance_field must not be set (each seed has its own field)");
}

}  // namespace
}  // namespace topomatch
