// TreeSha's tree (seed 004, Sec. 3.1-3.2): the persistence of the maxima against a brute-force
// prominence, the basins, the times and the normalised ADF, a sphere's one maximum per scale, a
// creature's maxima at its limb tips, the tree's layout and pruning, invariance to rigid motion
// and scale, determinism, and bad options.
#include "core/error.h"
#include "geometry/laplace_spectrum.h"
#include "mesh/repair.h"
#include "signature/tree_sha.h"
#include "support/error_code.h"
#include "support/mesh_variants.h"
#include "support/meshes.h"
#include "synth/articulated.h"
#include "synth/primitives.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <queue>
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

}  // namespace
}  // namespace topomatch
