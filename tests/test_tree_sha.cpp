// TreeSha's tree (seed 004, Sec. 3.1-3.2): the persistence of the maxima against a brute-force
// prominence, the basins, the times and the normalised ADF, a sphere's one maximum per scale, a
// creature's maxima at its limb tips, the tree's layout and pruning, invariance to rigid motion
// and scale, determinism, and bad options; the kind's entry: describe, the saved form's round trip
// and its refusals, invariance of real meshes through the kind's distance, proxy vertex ids, and
// describe's time.
#include "core/checksum.h"
#include "core/error.h"
#include "geometry/laplace_spectrum.h"
#include "kinds/describe.h"
#include "kinds/kind_table.h"
#include "kinds/signature_distance.h"
#include "kinds/signature_io.h"
#include "mesh/repair.h"
#include "signature/tree_sha.h"
#include "support/error_code.h"
#include "support/invariance.h"
#include "support/mesh_variants.h"
#include "support/meshes.h"
#include "support/missing.h"
#include "synth/articulated.h"
#include "synth/primitives.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <queue>
#include <string>
#include <vector>

namespace topomatch {
namespace {

using testing::code_of;
using testing::make_mesh;

SurfaceMesh creature_mesh(CreatureClass c, uint64_t seed) {
  CreatureOptions o;
  o.creature = c;
  o.seed = seed;
  o.resolution = 48;
  return repair_mesh(make_creature(o)).mesh;
}

// A deterministic pseudo-random value per vertex, without ties.
std::vector<double> bumpy(uint32_t n, uint64_t seed) {
  std::vector<double> f(n);
  uint64_t x = seed * 0x9E3779B97F4A7C15ull + 1;
  for (uint32_t v = 0; v < n; ++v) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    f[v] = static_cast<double>(x >> 11) / 9007199254740992.0 + 1e-12 * v;
  }
  return f;
}

// The prominence of a local maximum m by its definition: f(m) minus the highest level c at which
// the component of {f >= c} holding m also holds a vertex higher than m (a breadth-first search per
// level); the highest vertex gets f(m) minus the lowest value.
double prominence(const SurfaceMesh& mesh, const std::vector<double>& f, uint32_t m) {
  std::vector<double> levels(f);
  std::sort(levels.begin(), levels.end());
  const auto reaches_higher = [&](double c) {
    std::vector<bool> seen(f.size(), false);
    std::queue<uint32_t> q;
    q.push(m);
    seen[m] = true;
    while (!q.empty()) {
      const uint32_t v = q.front();
      q.pop();
      if (f[v] > f[m]) return true;
      mesh.for_each_neighbor(Vertex(v), [&](Vertex w) {
        if (!seen[w.idx] && f[w.idx] >= c) {
          seen[w.idx] = true;
          q.push(w.idx);
        }
      });
    }
    return false;
  };
  // levels[i] ascending; reaches_higher is true for low c and false for c near f(m).
  size_t lo = 0, hi = static_cast<size_t>(std::lower_bound(levels.begin(), levels.end(), f[m]) - levels.begin());
  if (!reaches_higher(levels[0])) return f[m] - levels[0];
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    (reaches_higher(levels[mid]) ? lo : hi) = mid;
  }
  return f[m] - levels[lo];
}

std::vector<double> uniform_mass(uint32_t n) {
  return std::vector<double>(n, 1.0 / n);
}

TEST(TreeSha, persistence_of_maxima_is_their_prominence_and_the_threshold_keeps_those_above_it) {
  const SurfaceMesh mesh = make_mesh(icosphere(3));
  const uint32_t n = mesh.n_vertices();
  for (const uint64_t seed : {1u, 2u, 3u}) {
    const std::vector<double> f = bumpy(n, seed);
    const AdfMaxima all = adf_maxima(mesh, f, uniform_mass(n), 0.0);
    // Threshold 0: every strict 1-ring maximum, with its prominence.
    size_t strict = 0;
    for (uint32_t v = 0; v < n; ++v) {
      bool top = true;
      mesh.for_each_neighbor(Vertex(v), [&](Vertex w) { top = top && f[w.idx] < f[v]; });
      strict += top;
    }
    ASSERT_EQ(all.vertex.size(), strict);
    for (size_t i = 0; i < all.vertex.size(); ++i)
      EXPECT_NEAR(all.persistence[i], prominence(mesh, f, all.vertex[i]), 1e-15) << i;
    for (const double threshold : {0.05, 0.2, 0.5}) {
      const AdfMaxima kept = adf_maxima(mesh, f, uniform_mass(n), threshold);
      size_t above = 0;
      for (const double p : all.persistence) above += p > threshold;
      EXPECT_EQ(kept.vertex.size(), std::max<size_t>(above, 1)) << threshold;
      double area = 0;
      for (size_t i = 0; i < kept.vertex.size(); ++i) {
        EXPECT_GT(kept.persistence[i], threshold);
        EXPECT_EQ(kept.basin[kept.vertex[i]], i) << "a maximum lies in its own basin";
        area += kept.area[i];
      }
      EXPECT_NEAR(area, 1.0, 1e-12);
      // A basin is the maximum's cluster: every vertex's steepest ascent stays within its basin
      // until the basin's maximum, or reaches a merged (not persistent) maximum of the same basin.
      for (uint32_t v = 0; v < n; ++v) {
        uint32_t up = v;
        mesh.for_each_neighbor(Vertex(v), [&](Vertex w) {
          if (f[w.idx] > f[up]) up = w.idx;
        });
        EXPECT_EQ(kept.basin[up], kept.basin[v]) << "vertex " << v;
      }
    }
  }
}

TEST(TreeSha, two_bumps_give_two_basins_until_the_threshold_passes_the_lower_ones_persistence) {
  const SurfaceMesh plane = make_mesh(grid_plane(2.0, 1.0, 40, 20));
  const uint32_t n = plane.n_vertices();
  std::vector<double> f(n);
  for (uint32_t v = 0; v < n; ++v) {
    const Vec3& p = plane.position(Vertex(v));
    const auto bump = [&](double cx, double h) {
      return h * std::exp(-((p.x() - cx) * (p.x() - cx) + p.y() * p.y()) / 0.08);
    };
    f[v] = bump(-0.5, 1.0) + bump(0.5, 0.6) + 1e-9 * v;
  }
  const AdfMaxima two = adf_maxima(plane, f, uniform_mass(n), 0.1);
  ASSERT_EQ(two.vertex.size(), 2u);
  EXPECT_LT(plane.position(Vertex(two.vertex[0])).x(), 0);
  EXPECT_GT(plane.position(Vertex(two.vertex[1])).x(), 0);
  // The lower bump's persistence: its height above the saddle between the two, at x = 0 on y = 0.
  double pass = HUGE_VAL;
  for (uint32_t v = 0; v < n; ++v) {
    const Vec3& p = plane.position(Vertex(v));
    if (std::abs(p.y()) < 1e-9 && p.x() > -0.5 && p.x() < 0.5) pass = std::min(pass, f[v]);
  }
  std::printf("  lower bump %.4f, persistence %.4f, pass %.4f\n", f[two.vertex[1]], two.persistence[1], pass);
  EXPECT_NEAR(two.persistence[1], f[two.vertex[1]] - pass, 1e-6);
  EXPECT_GT(two.area[0], two.area[1]);
  EXPECT_NEAR(two.area[0] + two.area[1], 1.0, 1e-12);
  const AdfMaxima one = adf_maxima(plane, f, uniform_mass(n), two.persistence[1] + 1e-6);
  ASSERT_EQ(one.vertex.size(), 1u);
  EXPECT_EQ(one.vertex[0], two.vertex[0]);
  EXPECT_NEAR(one.area[0], 1.0, 1e-12);
}

TEST(TreeSha, times_follow_the_spectrum_and_the_normalised_adf_has_mean_one) {
  const SurfaceMesh mesh = creature_mesh(CreatureClass::kQuadruped, 1);
  const TreeShaScales s = tree_sha_scales(mesh);
  const LaplaceSpectrum spectrum = laplace_spectrum(mesh);
  ASSERT_EQ(s.times.size(), 10u);
  // lambda_1 the smallest non-zero; lambda_max the largest below the last cluster (within 1%).
  size_t end = spectrum.values.size();
  while (spectrum.values[end - 1] <= 1.01 * spectrum.values[end - 2]) --end;
  --end;
  std::printf("  lambda_1 %.3f, lambda_max %.3f (pair %zu of %zu), t in [%.3g, %.3g]\n", spectrum.values[1],
              spectrum.values[end - 1], end - 1, spectrum.values.size(), s.times.front(), s.times.back());
  EXPECT_NEAR(s.times.front(), 0.4 * std::log(10.0) / spectrum.values[end - 1], 1e-15);
  EXPECT_NEAR(s.times.back(), 4 * std::log(10.0) / spectrum.values[1], 1e-12);
  for (size_t j = 1; j < 10; ++j)
    EXPECT_NEAR(s.times[j] / s.times[j - 1], std::pow(s.times[9] / s.times[0], 1.0 / 9), 1e-12);
  for (size_t j = 0; j < 10; ++j) {
    double mean = 0;
    for (uint32_t v = 0; v < mesh.n_vertices(); ++v) mean += spectrum.mass[v] * s.adf[j][v];
    EXPECT_NEAR(mean, 1.0, 1e-9) << j;
    // The ADF itself, K(x, x, t) without the constant mode, is an increasing affine map of it.
    const uint32_t a = 0, b = mesh.n_vertices() / 2;
    double ka = 0, kb = 0;
    for (size_t i = 1; i < end; ++i) {
      ka += std::exp(-spectrum.values[i] * s.times[j]) * spectrum.vectors(a, i) * spectrum.vectors(a, i);
      kb += std::exp(-spectrum.values[i] * s.times[j]) * spectrum.vectors(b, i) * spectrum.vectors(b, i);
    }
    EXPECT_NEAR(s.adf[j][a] / s.adf[j][b], ka / kb, 1e-9 * ka / kb) << j;
  }
}

TEST(TreeSha, a_sphere_has_one_maximum_per_scale) {
  for (const uint32_t subdivisions : {3u, 4u}) {
    const SurfaceMesh sphere = make_mesh(icosphere(subdivisions, 1.3));
    const TreeShaScales s = tree_sha_scales(sphere);
    for (size_t j = 0; j < s.times.size(); ++j) {
      double lo = HUGE_VAL, hi = -HUGE_VAL;
      for (const double x : s.adf[j]) lo = std::min(lo, x), hi = std::max(hi, x);
      EXPECT_EQ(s.maxima[j].vertex.size(), 1u) << "t = " << s.times[j] << ", ADF in [" << lo << ", " << hi << "]";
      EXPECT_NEAR(s.maxima[j].area[0], 1.0, 1e-12);
      EXPECT_LT(hi - lo, 0.05) << "the sphere's normalised ADF is about 1 everywhere";
    }
    // The tree: the ten maxima are one maximum seen ten times, pruned to a chain root - top - leaf.
    const TreeShaSignature t = tree_sha_from_scales(sphere, s);
    ASSERT_EQ(t.nodes.size(), 3u);
    EXPECT_EQ(t.nodes[1].level, 9u);
    EXPECT_EQ(t.nodes[2].level, 0u);
    EXPECT_EQ(t.nodes[2].parent, 1u);
  }
}

TEST(TreeSha, a_creature_has_about_one_maximum_per_limb_tip_at_the_small_scales) {
  // Tips: biped 2 hands, 2 feet, head; quadruped 4 feet, head, tail; hand 5 fingertips and the
  // wrist stub; octopus 8 tentacle tips (its mantle's top persists by about 0.25, below the
  // threshold). At t_min the sum of 60 eigenpairs still ripples, so a few more maxima persist there.
  struct Case {
    CreatureClass creature;
    size_t tips;
  };
  for (const Case c : {Case{CreatureClass::kBiped, 5}, Case{CreatureClass::kQuadruped, 6},
                       Case{CreatureClass::kHand, 6}, Case{CreatureClass::kOctopus, 8}}) {
    for (const uint64_t seed : {1u, 2u}) {
      const SurfaceMesh mesh = creature_mesh(c.creature, seed);
      const TreeShaScales s = tree_sha_scales(mesh);
      std::printf("  %-9s seed %d: maxima per scale", creature_class_name(c.creature), static_cast<int>(seed));
      for (const AdfMaxima& m : s.maxima) std::printf(" %zu", m.vertex.size());
      std::printf("\n");
      for (size_t j = 0; j < 4; ++j) {
        const size_t count = s.maxima[j].vertex.size();
        EXPECT_GE(count, c.tips - 1) << creature_class_name(c.creature) << " t_" << j;
        EXPECT_LE(count, c.tips + (j < 2 ? 4 : 2)) << creature_class_name(c.creature) << " t_" << j;
      }
      // From the middle scales on, one maximum per tip (the hand's stub and thumb base may merge).
      for (size_t j = 4; j < s.times.size(); ++j) {
        const size_t count = s.maxima[j].vertex.size();
        EXPECT_GE(count, c.tips - 1) << creature_class_name(c.creature) << " t_" << j;
        EXPECT_LE(count, c.tips + 1) << creature_class_name(c.creature) << " t_" << j;
      }
    }
  }
}

TEST(TreeSha, the_tree_links_each_maximum_to_the_basin_that_holds_it_and_prunes_one_child_chains) {
  const SurfaceMesh mesh = creature_mesh(CreatureClass::kHand, 3);
  const TreeShaScales s = tree_sha_scales(mesh);
  const TreeShaSignature t = tree_sha_from_scales(mesh, s);
  check_tree_sha_tree(t);
  const std::vector<uint32_t> degree = tree_sha_degrees(t);
  EXPECT_EQ(t.nodes[0].level, 10u);
  EXPECT_EQ(t.nodes[0].area, 1.0);
  EXPECT_EQ(degree[0], s.maxima[9].vertex.size()) << "the root holds the maxima of t_max";
  size_t leaves = 0, at_t_min = 0;
  for (size_t i = 1; i < t.nodes.size(); ++i) {
    const TreeShaNode& n = t.nodes[i];
    const TreeShaNode& p = t.nodes[n.parent];
    leaves += degree[i] == 0;
    at_t_min += n.level == 0;
    EXPECT_EQ(n.position[0], mesh.position(Vertex(n.vertex)).x());
    // The node is a surviving maximum of its time, with its basin's area.
    const AdfMaxima& m = s.maxima[n.level];
    const auto at = std::find(m.vertex.begin(), m.vertex.end(), n.vertex);
    ASSERT_NE(at, m.vertex.end()) << i;
    EXPECT_EQ(n.area, m.area[static_cast<size_t>(at - m.vertex.begin())]);
    if (n.parent == 0) {
      EXPECT_EQ(n.level, 9u);
      continue;
    }
    // Its parent is the maximum whose basin holds it one time up, or (pruned) the first maximum up
    // the chain of basins that holds something else too.
    uint32_t v = n.vertex, up = n.level + 1;
    uint32_t holder = s.maxima[up].vertex[s.maxima[up].basin[v]];
    while (up < p.level) {
      v = holder;
      ++up;
      holder = s.maxima[up].vertex[s.maxima[up].basin[v]];
    }
    EXPECT_EQ(up, p.level) << i;
    EXPECT_EQ(holder, p.vertex) << i;
    // No one-child configuration is left below the top level.
    EXPECT_FALSE(degree[i] == 1 && degree[n.parent] == 1) << i;
  }
  EXPECT_EQ(at_t_min, s.maxima[0].vertex.size()) << "every maximum of t_min is a leaf";
  std::printf("  hand: %zu nodes, %zu leaves, %zu maxima at t_min\n", t.nodes.size(), leaves, at_t_min);
  EXPECT_GE(leaves, at_t_min);
}

TEST(TreeSha, is_the_same_tree_after_rigid_motion_and_scaling_and_deterministic) {
  CreatureOptions o;
  o.creature = CreatureClass::kQuadruped;
  o.seed = 5;
  o.resolution = 48;
  const TriangleSoup soup = make_creature(o);
  const TreeShaSignature a = tree_sha_signature(repair_mesh(soup).mesh);
  const TreeShaSignature again = tree_sha_signature(repair_mesh(soup).mesh);
  const TreeShaSignature moved = tree_sha_signature(repair_mesh(testing::moved_and_scaled(soup)).mesh);
  ASSERT_EQ(again.nodes.size(), a.nodes.size());
  for (size_t i = 0; i < a.nodes.size(); ++i) {
    EXPECT_EQ(again.nodes[i].vertex, a.nodes[i].vertex);
    EXPECT_EQ(again.nodes[i].area, a.nodes[i].area);
    EXPECT_EQ(again.nodes[i].persistence, a.nodes[i].persistence);
  }
  ASSERT_EQ(moved.nodes.size(), a.nodes.size());
  for (size_t j = 0; j < a.times.size(); ++j) EXPECT_NEAR(moved.times[j], a.times[j], 1e-6 * a.times[j]);
  for (size_t i = 0; i < a.nodes.size(); ++i) {
    EXPECT_EQ(moved.nodes[i].vertex, a.nodes[i].vertex) << i;
    EXPECT_EQ(moved.nodes[i].parent, a.nodes[i].parent) << i;
    EXPECT_EQ(moved.nodes[i].level, a.nodes[i].level) << i;
    EXPECT_NEAR(moved.nodes[i].area, a.nodes[i].area, 1e-9) << i;
    EXPECT_NEAR(moved.nodes[i].persistence, a.nodes[i].persistence, 1e-6) << i;
  }
}

TEST(TreeSha, bad_options_are_refused) {
  const SurfaceMesh sphere = make_mesh(icosphere(2));
  const auto run = [&](const std::function<void(TreeShaOptions&)>& change) {
    TreeShaOptions o;
    change(o);
    return code_of([&] { tree_sha_signature(sphere, o); });
  };
  EXPECT_EQ(run([](TreeShaOptions&) {}), static_cast<ErrorCode>(0));
  EXPECT_EQ(run([](TreeShaOptions& o) { o.eigenpairs = 1; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](TreeShaOptions& o) { o.eigenpairs = kMaxTreeShaEigenpairs + 1; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](TreeShaOptions& o) { o.times = 1; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](TreeShaOptions& o) { o.times = kMaxTreeShaTimes + 1; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](TreeShaOptions& o) { o.min_time_factor = 0; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](TreeShaOptions& o) { o.min_time_factor = NAN; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](TreeShaOptions& o) { o.max_time_factor = o.min_time_factor; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](TreeShaOptions& o) { o.max_time_factor = 1e300 * 1e300; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](TreeShaOptions& o) { o.persistence = -0.01; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](TreeShaOptions& o) { o.persistence = 1.5; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](TreeShaOptions& o) { o.persistence = NAN; }), ErrorCode::kInvalidArgument);
  // A tetrahedron has 4 eigenpairs (its three non-zero ones one cluster): still a tree.
  const TreeShaSignature tet = tree_sha_signature(make_mesh(tetrahedron()));
  EXPECT_GE(tet.nodes.size(), 2u);
  check_tree_sha_tree(tet);
  // A malformed tree is named by its node.
  TreeShaSignature bad = tree_sha_signature(sphere);
  bad.nodes[2].parent = 2;
  EXPECT_EQ(code_of([&] { check_tree_sha_tree(bad); }), ErrorCode::kInvalidArgument);
  bad = tree_sha_signature(sphere);
  bad.nodes[1].area = 1.5;
  EXPECT_EQ(code_of([&] { tree_sha_degrees(bad); }), ErrorCode::kInvalidArgument);
}

Signature describe_treesha(const SurfaceMesh& mesh, uint32_t proxy = kDefaultProxyVertices) {
  DescribeOptions d;
  d.kind = SignatureKind::kTreeSha;
  d.proxy_vertices = proxy;
  return describe_mesh(mesh, d);
}

// The saved form with a valid checksum after `edit` changed its bytes (what a forger writes).
std::string resealed(std::string bytes, const std::function<void(std::string&)>& edit) {
  bytes.resize(bytes.size() - 4);
  edit(bytes);
  const uint32_t crc = crc32c(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>((crc >> (8 * i)) & 0xff));
  return bytes;
}

ErrorCode load_code(const std::string& b) {
  return code_of([&] { deserialize_signature(reinterpret_cast<const uint8_t*>(b.data()), b.size()); });
}

TEST(TreeShaKind, entry_is_registered_as_a_metric_with_features_kept_whole_by_the_index) {
  const KindEntry* k = find_kind("treesha");
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(k, find_kind(SignatureKind::kTreeSha));
  EXPECT_STREQ(k->label, "TreeSha");
  EXPECT_TRUE(k->metric);
  EXPECT_TRUE(k->features);
  EXPECT_FALSE(k->correspondence);
  EXPECT_EQ(k->format_version, 1u);
  EXPECT_EQ(k->versions_read, 1u << 1);
  EXPECT_EQ(k->index, IndexStorage::kSignatures);
  EXPECT_STREQ(signature_kind_name(SignatureKind::kTreeSha), "TreeSha");
}

TEST(TreeShaKind, describe_reports_its_stages_and_equals_the_algorithm_rounded) {
  const SurfaceMesh mesh = creature_mesh(CreatureClass::kBiped, 4);
  DescribeOptions d;
  d.kind = SignatureKind::kTreeSha;
  d.proxy_vertices = 0;  // the mesh itself (the proxy's own stage is describe's, tested elsewhere)
  std::vector<std::string> stages;
  d.progress = [&](double, const char* stage) {
    stages.push_back(stage);
    return true;
  };
  const Signature s = describe_mesh(mesh, d);
  EXPECT_EQ(stages, (std::vector<std::string>{"spectrum", "tree", "quantize", "done"}));
  const TreeShaSignature direct = tree_sha_signature(mesh);
  const TreeShaSignature& t = s.as<TreeShaSignature>();
  ASSERT_EQ(t.nodes.size(), direct.nodes.size());
  for (size_t i = 0; i < t.nodes.size(); ++i) {
    EXPECT_EQ(t.nodes[i].vertex, direct.nodes[i].vertex);
    EXPECT_EQ(t.nodes[i].area, static_cast<double>(static_cast<float>(direct.nodes[i].area)));
  }
  // The features: one per maximum, the root left out.
  const std::vector<FeatureRecord> f = kind_entry(SignatureKind::kTreeSha).read_features(s);
  ASSERT_EQ(f.size(), t.nodes.size() - 1);
  EXPECT_EQ(f[0].vertex, t.nodes[1].vertex);
  EXPECT_EQ(f[0].region, t.nodes[1].level);
  EXPECT_EQ(f[0].weight, t.nodes[1].area);
  // Cancelled by the callback.
  d.progress = [](double, const char* stage) { return std::strcmp(stage, "tree") != 0; };
  EXPECT_EQ(code_of([&] { describe_mesh(mesh, d); }), ErrorCode::kCancelled);
  EXPECT_GT(describe_memory_estimate(mesh, d), 8ull * mesh.n_vertices() * 60);
}

TEST(TreeShaKind, saved_form_round_trips_to_the_byte) {
  const Signature a = describe_treesha(creature_mesh(CreatureClass::kOctopus, 2));
  const Signature b = describe_treesha(creature_mesh(CreatureClass::kOctopus, 2));
  const std::string bytes = serialize_signature(a);
  EXPECT_EQ(bytes, serialize_signature(b)) << "deterministic";
  const TreeShaSignature& t = a.as<TreeShaSignature>();
  EXPECT_EQ(bytes.size(), 24u + 10 * 8 + 32 * t.nodes.size() + 4);
  EXPECT_EQ(bytes.size(), serialized_signature_size(a));
  EXPECT_EQ(bytes[4], 1);
  const Signature back = deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  ASSERT_EQ(back.kind(), SignatureKind::kTreeSha);
  const TreeShaSignature& u = back.as<TreeShaSignature>();
  EXPECT_EQ(u.times, t.times);
  ASSERT_EQ(u.nodes.size(), t.nodes.size());
  for (size_t i = 0; i < t.nodes.size(); ++i) {
    EXPECT_EQ(u.nodes[i].parent, t.nodes[i].parent);
    EXPECT_EQ(u.nodes[i].level, t.nodes[i].level);
    EXPECT_EQ(u.nodes[i].vertex, t.nodes[i].vertex);
    EXPECT_EQ(u.nodes[i].area, t.nodes[i].area);
    EXPECT_EQ(u.nodes[i].persistence, t.nodes[i].persistence);
    EXPECT_EQ(u.nodes[i].position, t.nodes[i].position);
  }
  EXPECT_EQ(serialize_signature(back), bytes);
  EXPECT_EQ(signature_distance(a, back), 0.0);
  Signature again = back;
  quantize_signature(again);
  EXPECT_EQ(serialize_signature(again), bytes) << "quantize is idempotent";
}

TEST(TreeShaKind, saved_form_refuses_truncation_and_corruption_with_clear_errors) {
  const Signature s = describe_treesha(creature_mesh(CreatureClass::kHand, 1));
  const std::string bytes = serialize_signature(s);
  const size_t nodes_at = 24 + 10 * 8;
  std::string flipped = bytes;
  flipped[nodes_at + 40] ^= 0x10;
  EXPECT_EQ(load_code(flipped), ErrorCode::kCorruptData);
  for (const size_t keep : {size_t{10}, size_t{30}, bytes.size() - 1, bytes.size() - 33})
    EXPECT_EQ(load_code(bytes.substr(0, keep)), ErrorCode::kTruncated) << keep;
  try {
    deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size() - 9);
    ADD_FAILURE() << "a truncated signature loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("more bytes"), std::string::npos) << e.what();
  }
  EXPECT_EQ(load_code(bytes + "x"), ErrorCode::kMalformed);
  const auto put_u32 = [](std::string& b, size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
  };
  const auto put_f32 = [](std::string& b, size_t at, float v) { std::memcpy(&b[at], &v, 4); };
  const auto put_f64 = [](std::string& b, size_t at, double v) { std::memcpy(&b[at], &v, 8); };
  // Behind a valid checksum: the counts, the times, each field of a node.
  for (const uint32_t times : {0u, 1u, 65u})
    EXPECT_EQ(load_code(resealed(bytes, [&](std::string& b) { put_u32(b, 12, times); })), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(resealed(bytes, [&](std::string& b) { put_u32(b, 16, 1); })), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(resealed(bytes, [&](std::string& b) { put_u32(b, 16, kMaxTreeShaNodes + 1); })),
            ErrorCode::kMalformed);
  const uint32_t count = static_cast<uint32_t>(s.as<TreeShaSignature>().nodes.size());
  EXPECT_EQ(load_code(resealed(bytes, [&](std::string& b) { put_u32(b, 16, count + 1); })), ErrorCode::kTruncated);
  EXPECT_EQ(load_code(resealed(bytes, [&](std::string& b) { put_u32(b, 16, count - 1); })), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(resealed(bytes, [&](std::string& b) { put_f64(b, 24, -1.0); })), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(resealed(bytes, [&](std::string& b) { put_f64(b, 32, 1e-30); })), ErrorCode::kMalformed);
  const size_t second = nodes_at + 32;  // node 1: a maximum under the root
  EXPECT_EQ(load_code(resealed(bytes, [&](std::string& b) { put_u32(b, second, 1); })), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(resealed(bytes, [&](std::string& b) { put_u32(b, nodes_at, 0); })), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(resealed(bytes, [&](std::string& b) { put_u32(b, second + 4, kTreeShaNone); })),
            ErrorCode::kMalformed);
  EXPECT_EQ(load_code(resealed(bytes, [&](std::string& b) { b[second + 8] = 10; })), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(resealed(bytes, [&](std::string& b) { b[second + 10] = 1; })), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(resealed(bytes, [&](std::string& b) { put_f32(b, second + 12, 1.5f); })), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(resealed(bytes, [&](std::string& b) { put_f32(b, second + 16, NAN); })), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(resealed(bytes, [&](std::string& b) { put_f32(b, second + 24, INFINITY); })),
            ErrorCode::kMalformed);
  EXPECT_EQ(load_code(resealed(bytes, [](std::string& b) { b[4] = 2; })), ErrorCode::kMalformed)
      << "TreeSha was never written in format version 2";
  try {
    const std::string b = resealed(bytes, [&](std::string& x) { put_f32(x, second + 12, 1.5f); });
    deserialize_signature(reinterpret_cast<const uint8_t*>(b.data()), b.size());
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("node 1 has an area outside [0, 1]"), std::string::npos) << e.what();
  }
  // Nor is a malformed tree written.
  Signature bad = s;
  bad.as<TreeShaSignature>().nodes[1].parent = 1;
  EXPECT_EQ(code_of([&] { serialize_signature(bad); }), ErrorCode::kInvalidArgument);
}

TEST(TreeShaKind, proxy_describe_names_the_original_meshes_vertices) {
  CreatureOptions o;
  o.creature = CreatureClass::kQuadruped;
  o.resolution = 96;
  const SurfaceMesh mesh = repair_mesh(make_creature(o)).mesh;
  ASSERT_GT(mesh.n_vertices(), 2000u);
  const Signature s = describe_treesha(mesh, 2000);
  for (const TreeShaNode& n : s.as<TreeShaSignature>().nodes) {
    if (n.vertex == kTreeShaNone) continue;
    ASSERT_LT(n.vertex, mesh.n_vertices());
    const Vec3 p(n.position[0], n.position[1], n.position[2]);
    EXPECT_LT((mesh.position(Vertex(n.vertex)) - p).norm(), 0.1) << "the proxy vertex's original is near it";
  }
}

TEST(TreeShaKind, real_meshes_moved_scaled_and_retessellated_stay_closer_than_other_classes) {
  DescribeOptions d;
  d.kind = SignatureKind::kTreeSha;
  const auto cases = testing::invariance_cases(d);
  if (cases.empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  ASSERT_EQ(cases.size(), testing::invariance_models().size());
  size_t closer = 0;
  for (const auto& c : cases) {
    std::printf("  %-8s moved+scaled %.3g, subdivided %.4f, nearest other class %.4f\n", c.label.c_str(),
                c.moved_distance, c.subdivided_distance, c.nearest_other);
    EXPECT_LT(c.moved_distance, 1e-3);
    closer += c.subdivided_distance < c.nearest_other;
  }
  EXPECT_GE(closer, cases.size() - 1);
}

TEST(TreeShaKind, describe_time_of_a_10k_vertex_mesh) {
  // Not an assertion: the time, printed for docs/KINDS.md, of a creature of about 10k vertices
  // described as it is and through describe's default 5000-vertex proxy.
  CreatureOptions o;
  o.creature = CreatureClass::kBiped;
  o.resolution = 58;
  const SurfaceMesh mesh = repair_mesh(make_creature(o)).mesh;
  for (const uint32_t proxy : {0u, kDefaultProxyVertices}) {
    const auto start = std::chrono::steady_clock::now();
    const Signature s = describe_treesha(mesh, proxy);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::printf("  %u vertices, proxy %u: %.0f ms, %zu nodes\n", mesh.n_vertices(), proxy, ms,
                s.as<TreeShaSignature>().nodes.size());
  }
}

}  // namespace
}  // namespace topomatch
