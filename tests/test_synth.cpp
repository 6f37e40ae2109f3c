// Marching-tetrahedra iso surface and the synthetic articulated creatures built on it.
#include "core/error.h"
#include "mesh/repair.h"
#include "mesh/surface_mesh.h"
#include "mesh/topology.h"
#include "synth/articulated.h"
#include "synth/iso_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace topomatch {
namespace {

// Topology read directly off the soup, independent of SurfaceMesh.
struct SoupCheck {
  bool closed_and_oriented = true;  // every directed edge once, and its reverse once
  int64_t euler = 0;
  uint32_t components = 0;
  double signed_volume = 0.0;
  double min_area = 0.0;
  double mean_area = 0.0;
  size_t unreferenced = 0;
};

SoupCheck check_soup(const TriangleSoup& soup) {
  SoupCheck c;
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (const auto& t : soup.triangles)
    for (int i = 0; i < 3; ++i) ++directed[{t[i], t[(i + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (count != 1 || reverse == directed.end() || reverse->second != 1) c.closed_and_oriented = false;
  }
  std::vector<uint32_t> parent(soup.positions.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::set<uint32_t> used;
  for (const auto& t : soup.triangles) {
    parent[find(t[0])] = find(t[1]);
    parent[find(t[1])] = find(t[2]);
    used.insert(t.begin(), t.end());
  }
  for (uint32_t v : used) c.components += find(v) == v ? 1u : 0u;
  c.unreferenced = soup.positions.size() - used.size();
  c.euler = static_cast<int64_t>(used.size()) - static_cast<int64_t>(directed.size() / 2) +
            static_cast<int64_t>(soup.triangles.size());
  c.min_area = INFINITY;
  for (const auto& t : soup.triangles) {
    const auto& a = soup.positions[t[0]];
    const auto& b = soup.positions[t[1]];
    const auto& d = soup.positions[t[2]];
    c.signed_volume +=
        (a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) + a[2] * (b[0] * d[1] - b[1] * d[0])) /
        6.0;
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double area = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    c.min_area = std::min(c.min_area, area);
    c.mean_area += area;
  }
  c.mean_area /= static_cast<double>(soup.triangles.size());
  return c;
}

SurfaceMesh to_mesh(const TriangleSoup& soup) {
  std::vector<Vec3> p;
  p.reserve(soup.positions.size());
  for (const auto& q : soup.positions) p.emplace_back(q[0], q[1], q[2]);
  return SurfaceMesh::from_triangles(std::move(p), soup.triangles);
}

// Closed genus-0 sphere-like surface, checked on the soup and through SurfaceMesh.
void expect_closed_sphere(const TriangleSoup& soup, const std::string& what) {
  ASSERT_FALSE(soup.triangles.empty()) << what;
  const SoupCheck c = check_soup(soup);
  EXPECT_TRUE(c.closed_and_oriented) << what;
  EXPECT_EQ(c.components, 1u) << what;
  EXPECT_EQ(c.euler, 2) << what;
  EXPECT_GT(c.signed_volume, 0.0) << what;
  EXPECT_GT(c.min_area, 1e-9 * c.mean_area) << what;
  EXPECT_EQ(c.unreferenced, 0u) << what;
  SurfaceMesh mesh;
  ASSERT_NO_THROW(mesh = to_mesh(soup)) << what;
  EXPECT_TRUE(mesh.is_valid()) << what;
  const MeshTopology topo = mesh_topology(mesh);
  EXPECT_TRUE(topo.closed) << what;
  EXPECT_EQ(topo.components, 1u) << what;
  EXPECT_EQ(topo.genus, 0) << what;
}

ScalarGrid sampled(uint32_t n, double spacing, double (*field)(double, double, double)) {
  ScalarGrid g;
  g.size = {n, n, n};
  g.spacing = spacing;
  const double o = -0.5 * spacing * (n - 1);
  g.origin = {o, o, o};
  g.values.resize(size_t{n} * n * n);
  for (uint32_t z = 0; z < n; ++z)
    for (uint32_t y = 0; y < n; ++y)
      for (uint32_t x = 0; x < n; ++x)
        g.values[x + n * (y + size_t{n} * z)] = field(o + spacing * x, o + spacing * y, o + spacing * z);
  return g;
}

double sphere_field(double x, double y, double z) {
  return std::sqrt(x * x + y * y + z * z) - 1.0;
}
double torus_field(double x, double y, double z) {
  const double q = std::sqrt(x * x + y * y) - 1.0;
  return std::sqrt(q * q + z * z) - 0.4;
}
double two_balls_field(double x, double y, double z) {
  return std::min(std::sqrt((x - 0.8) * (x - 0.8) + y * y + z * z), std::sqrt((x + 0.8) * (x + 0.8) + y * y + z * z)) -
         0.5;
}
// Chebyshev distance on an integer lattice: lots of samples exactly on the level set.
double cube_field(double x, double y, double z) {
  return std::max({std::fabs(x), std::fabs(y), std::fabs(z)}) - 2.0;
}

TEST(IsoSurface, sphere_field_gives_closed_outward_sphere_with_right_volume) {
  const TriangleSoup soup = extract_iso_surface(sampled(41, 0.06, sphere_field));
  expect_closed_sphere(soup, "sphere");
  const double exact = 4.0 / 3.0 * M_PI;
  EXPECT_NEAR(check_soup(soup).signed_volume, exact, 0.02 * exact);
  for (const auto& p : soup.positions) EXPECT_NEAR(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]), 1.0, 0.01);
}

TEST(IsoSurface, vertices_are_shared_one_per_crossed_edge) {
  const TriangleSoup soup = extract_iso_surface(sampled(21, 0.12, sphere_field));
  std::set<std::array<double, 3>> distinct(soup.positions.begin(), soup.positions.end());
  EXPECT_EQ(distinct.size(), soup.positions.size());
  // A closed triangle mesh has F = 2V - 4 for genus 0: no vertex is duplicated along seams.
  EXPECT_EQ(soup.triangles.size(), 2 * soup.positions.size() - 4);
}

TEST(IsoSurface, torus_field_gives_genus_one) {
  const TriangleSoup soup = extract_iso_surface(sampled(48, 0.06, torus_field));
  const SoupCheck c = check_soup(soup);
  EXPECT_TRUE(c.closed_and_oriented);
  EXPECT_EQ(c.components, 1u);
  EXPECT_EQ(c.euler, 0);
  EXPECT_GT(c.signed_volume, 0.0);
  const MeshTopology topo = mesh_topology(to_mesh(soup));
  EXPECT_EQ(topo.genus, 1);
}

TEST(IsoSurface, separate_blobs_give_separate_closed_components) {
  const SoupCheck c = check_soup(extract_iso_surface(sampled(40, 0.08, two_balls_field)));
  EXPECT_TRUE(c.closed_and_oriented);
  EXPECT_EQ(c.components, 2u);
  EXPECT_EQ(c.euler, 4);
}

TEST(IsoSurface, exact_zero_samples_make_no_degenerate_triangles) {
  // Spacing 1 on integer coordinates: every sample on the cube's faces is exactly 0.
  const ScalarGrid g = sampled(9, 1.0, cube_field);
  ASSERT_EQ(std::count(g.values.begin(), g.values.end(), 0.0), 98);
  const TriangleSoup soup = extract_iso_surface(g);
  const SoupCheck c = check_soup(soup);
  EXPECT_TRUE(c.closed_and_oriented);
  EXPECT_EQ(c.euler, 2);
  EXPECT_GT(c.min_area, 0.0);
  EXPECT_GT(c.signed_volume, 0.0);
}

// An axis-aligned box at 121^3 samples: over 60000 vertices on six planes, many sharing a
// coordinate. Edge vertices are found by hashed edge keys (no sweep), and repair (its weld of the
// soup) keeps it one closed genus-0 component, with no step that compares equal coordinates
// pairwise.
double big_cube_field(double x, double y, double z) {
  return std::max({std::fabs(x), std::fabs(y), std::fabs(z)}) - 50.5;
}

TEST(IsoSurface, large_axis_aligned_box_extracts_and_repairs_without_a_quadratic_step) {
  const TriangleSoup soup = extract_iso_surface(sampled(121, 1.0, big_cube_field));
  EXPECT_GT(soup.positions.size(), 60000u);
  const RepairedMesh r = repair_mesh(soup);
  const MeshTopology topo = mesh_topology(r.mesh);
  EXPECT_TRUE(topo.closed);
  EXPECT_EQ(topo.components, 1u);
  EXPECT_EQ(topo.genus, 0);
  EXPECT_GT(r.mesh.n_vertices(), 60000u);
}

TEST(IsoSurface, inside_on_the_border_leaves_an_open_but_manifold_surface) {
  ScalarGrid g = sampled(12, 0.3, sphere_field);
  for (double& v : g.values) v -= 1.0;  // radius 2 sphere, wider than the grid
  const TriangleSoup soup = extract_iso_surface(g);
  ASSERT_FALSE(soup.triangles.empty());
  EXPECT_FALSE(check_soup(soup).closed_and_oriented);
  const MeshTopology topo = mesh_topology(to_mesh(soup));  // still accepted: manifold with boundary
  EXPECT_FALSE(topo.closed);
  EXPECT_GT(topo.boundary_loops, 0u);
}

TEST(IsoSurface, rejects_malformed_grids) {
  ScalarGrid g = sampled(4, 1.0, sphere_field);
  auto code_of = [](const ScalarGrid& grid) {
    try {
      extract_iso_surface(grid);
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::kInternal;
  };
  ScalarGrid bad = g;
  bad.values.pop_back();
  EXPECT_EQ(code_of(bad), ErrorCode::kInvalidArgument);
  bad = g;
  bad.size[2] = 1;
  EXPECT_EQ(code_of(bad), ErrorCode::kInvalidArgument);
  bad = g;
  bad.spacing = 0.0;
  EXPECT_EQ(code_of(bad), ErrorCode::kInvalidArgument);
  bad = g;
  bad.values[5] = NAN;
  EXPECT_EQ(code_of(bad), ErrorCode::kNonFinite);
  bad = g;
  bad.size = {4096, 4096, 4096};  // the count is checked before the values are touched
  EXPECT_EQ(code_of(bad), ErrorCode::kLimitExceeded);
}

struct ClassCase {
  CreatureClass creature;
  double scale;
};
const ClassCase kCases[] = {{CreatureClass::kBiped, 1.0},     {CreatureClass::kQuadruped, 0.6},
                            {CreatureClass::kQuadruped, 1.5}, {CreatureClass::kHand, 1.0},
                            {CreatureClass::kOctopus, 1.0},   {CreatureClass::kSnake, 1.0},
                            {CreatureClass::kTable, 1.0}};

TEST(Creature, every_class_is_a_closed_outward_genus_zero_surface) {
  for (const ClassCase& k : kCases)
    for (uint64_t seed : {1u, 2u, 3u}) {
      CreatureOptions o;
      o.creature = k.creature;
      o.limb_length_scale = k.scale;
      o.seed = seed;
      o.resolution = 48;
      expect_closed_sphere(make_creature(o), std::string(creature_class_name(k.creature)) + " scale " +
                                                 std::to_string(k.scale) + " seed " + std::to_string(seed));
    }
}

TEST(Creature, extreme_options_keep_the_topology) {
  // Minimum resolution, no blend, maximum blend, extreme proportions: still one sphere.
  for (int32_t c = 0; c < kCreatureClassCount; ++c)
    for (int variant = 0; variant < 3; ++variant) {
      CreatureOptions o;
      o.creature = static_cast<CreatureClass>(c);
      o.seed = 11 + static_cast<uint64_t>(variant);
      o.resolution = kMinCreatureResolution;
      o.blend = variant == 0 ? 0.0 : 0.08;
      o.limb_length_scale = variant == 2 ? 1.6 : 0.5;
      expect_closed_sphere(make_creature(o),
                           std::string(creature_class_name(o.creature)) + " variant " + std::to_string(variant));
    }
}

TEST(Creature, same_seed_gives_identical_bytes) {
  for (int32_t c = 0; c < kCreatureClassCount; ++c) {
    CreatureOptions o;
    o.creature = static_cast<CreatureClass>(c);
    o.seed = 77;
    o.resolution = 40;
    o.noise = 0.2;
    const TriangleSoup a = make_creature(o), b = make_creature(o);
    ASSERT_EQ(a.positions.size(), b.positions.size());
    ASSERT_EQ(a.triangles, b.triangles);
    EXPECT_EQ(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(a.positions[0])), 0);
  }
}

// FNV-1a over the triangles and the positions rounded to 1e-6: pins the generator's output, so a
// platform whose arithmetic differs (or an unintended change of the generator) is noticed.
uint64_t fingerprint(const TriangleSoup& soup) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      h ^= (v >> (8 * i)) & 0xFF;
      h *= 1099511628211ull;
    }
  };
  for (const auto& t : soup.triangles)
    for (uint32_t v : t) mix(v);
  for (const auto& p : soup.positions)
    for (double x : p) mix(static_cast<uint64_t>(static_cast<int64_t>(std::llround(x * 1e6))));
  return h;
}

TEST(Creature, output_matches_the_recorded_fingerprint) {
  CreatureOptions o;
  o.creature = CreatureClass::kQuadruped;
  o.seed = 2024;
  o.resolution = 40;
  const TriangleSoup soup = make_creature(o);
  // Recorded with g++ 12 on x86-64; update only when the generator is changed on purpose.
  EXPECT_EQ(soup.positions.size(), 5068u);
  EXPECT_EQ(fingerprint(soup), 14231132599432010371ull);
}

TEST(Creature, different_seeds_give_different_poses_and_amplitude_zero_is_the_rest_pose) {
  for (int32_t c = 0; c < kCreatureClassCount; ++c) {
    CreatureOptions o;
    o.creature = static_cast<CreatureClass>(c);
    o.resolution = 40;
    o.seed = 1;
    const TriangleSoup a = make_creature(o);
    o.seed = 2;
    const TriangleSoup b = make_creature(o);
    EXPECT_TRUE(a.positions != b.positions || a.triangles != b.triangles) << creature_class_name(o.creature);
    o.pose_amplitude = 0.0;
    const TriangleSoup rest2 = make_creature(o);
    o.seed = 1;
    const TriangleSoup rest1 = make_creature(o);
    EXPECT_EQ(rest1.positions, rest2.positions) << creature_class_name(o.creature);
    EXPECT_EQ(rest1.triangles, rest2.triangles) << creature_class_name(o.creature);
  }
}

TEST(Creature, vertex_count_grows_with_resolution) {
  for (int32_t c = 0; c < kCreatureClassCount; ++c) {
    CreatureOptions o;
    o.creature = static_cast<CreatureClass>(c);
    size_t previous = 0;
    std::string counts;
    for (double r : {40.0, 64.0, 96.0}) {
      o.resolution = r;
      const size_t n = make_creature(o).positions.size();
      // A surface sampled at h has ~area / h^2 vertices: 1.5x the resolution, >= 1.8x the vertices.
      if (previous > 0) {
        EXPECT_GT(static_cast<double>(n), 1.8 * static_cast<double>(previous));
      }
      previous = n;
      counts += " " + std::to_string(n);
    }
    RecordProperty(creature_class_name(o.creature), counts);
  }
}

TEST(Creature, noise_moves_vertices_but_keeps_connectivity) {
  CreatureOptions o;
  o.creature = CreatureClass::kHand;
  o.resolution = 48;
  const TriangleSoup clean = make_creature(o);
  o.noise = 0.3;
  const TriangleSoup noisy = make_creature(o);
  ASSERT_EQ(clean.positions.size(), noisy.positions.size());
  EXPECT_EQ(clean.triangles, noisy.triangles);
  double mean_edge = 0.0;
  for (const auto& t : clean.triangles)
    for (int i = 0; i < 3; ++i) {
      const auto& p = clean.positions[t[i]];
      const auto& q = clean.positions[t[(i + 1) % 3]];
      mean_edge +=
          std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
    }
  mean_edge /= 3.0 * static_cast<double>(clean.triangles.size());
  double max_move = 0.0, sum_move = 0.0;
  for (size_t v = 0; v < clean.positions.size(); ++v) {
    const auto& p = clean.positions[v];
    const auto& q = noisy.positions[v];
    const double d =
        std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
    max_move = std::max(max_move, d);
    sum_move += d;
  }
  EXPECT_LE(max_move, 0.3 * mean_edge * (1.0 + 1e-9));
  // Uniform in [-0.3, 0.3] edge lengths: the mean displacement is ~0.15 edge lengths.
  EXPECT_NEAR(sum_move / static_cast<double>(clean.positions.size()), 0.15 * mean_edge, 0.02 * mean_edge);
  EXPECT_TRUE(check_soup(noisy).closed_and_oriented);
}

TEST(Creature, longer_limbs_make_a_taller_quadruped) {
  auto height = [](double scale) {
    CreatureOptions o;
    o.creature = CreatureClass::kQuadruped;
    o.limb_length_scale = scale;
    o.resolution = 40;
    o.pose_amplitude = 0.0;
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& p : make_creature(o).positions) {
      lo = std::min(lo, p[2]);
      hi = std::max(hi, p[2]);
    }
    return hi - lo;
  };
  // Legs grow by 0.62 * (1.5 - 0.6) = 0.56 in the rest pose.
  EXPECT_NEAR(height(1.5) - height(0.6), 0.56, 0.06);
}

TEST(Creature, rejects_out_of_range_options) {
  auto code_of = [](const CreatureOptions& o) {
    try {
      make_creature(o);
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::kInternal;
  };
  CreatureOptions o;
  o.creature = static_cast<CreatureClass>(kCreatureClassCount);
  EXPECT_EQ(code_of(o), ErrorCode::kInvalidArgument);
  o = {};
  o.resolution = 8;
  EXPECT_EQ(code_of(o), ErrorCode::kInvalidArgument);
  o = {};
  o.resolution = NAN;
  EXPECT_EQ(code_of(o), ErrorCode::kInvalidArgument);
  o = {};
  o.pose_amplitude = 1.5;
  EXPECT_EQ(code_of(o), ErrorCode::kInvalidArgument);
  o = {};
  o.noise = -0.1;
  EXPECT_EQ(code_of(o), ErrorCode::kInvalidArgument);
  o = {};
  o.limb_length_scale = INFINITY;
  EXPECT_EQ(code_of(o), ErrorCode::kInvalidArgument);
  o = {};
  o.blend = 0.5;
  EXPECT_EQ(code_of(o), ErrorCode::kInvalidArgument);
  o = {};
  o.creature = CreatureClass::kOctopus;
  o.resolution = kMaxCreatureResolution;  // 512 x 512 x ~250 samples: refused before allocating
  EXPECT_EQ(code_of(o), ErrorCode::kLimitExceeded);
  EXPECT_THROW(make_creature_dataset(-1, 1, 48), Error);
}

TEST(CreatureDataset, has_every_class_per_class_times_with_unique_names) {
  const std::vector<SyntheticItem> items = make_creature_dataset(2, 5, 40);
  const std::vector<std::string> expected = {
      "biped", "quadruped_short_legs", "quadruped_long_legs", "hand", "octopus", "snake", "table"};
  ASSERT_EQ(items.size(), 2 * expected.size());
  std::map<std::string, int> per_label;
  std::set<std::string> names;
  for (const SyntheticItem& item : items) {
    ++per_label[item.label];
    names.insert(item.name);
    EXPECT_EQ(item.name.rfind(item.label + "_", 0), 0u) << item.name;
    EXPECT_EQ(check_soup(item.mesh).euler, 2) << item.name;
  }
  for (const std::string& label : expected) EXPECT_EQ(per_label[label], 2) << label;
  EXPECT_EQ(names.size(), items.size());
  // Two items of one class are two poses, not copies.
  EXPECT_NE(items[0].mesh.positions, items[1].mesh.positions);
  EXPECT_TRUE(make_creature_dataset(0, 5, 40).empty());
}

}  // namespace
}  // namespace topomatch
