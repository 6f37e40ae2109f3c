// Topological strings with the Shape Diameter Function (Hong & Kim, seed 001): the structure
// (tips are maxima of the integral geodesic within R_g, paths end at the centre, nodes every T_n,
// Eq. 2), determinism to the byte, invariance to rotation, translation, scale and re-tessellation
// on real meshes, Eq. 3-5 on hand-made strings, a symmetric distance with identity, the saved
// form (and corruption rejected), degenerate and bad input, and the kind through the C ABI.
#include "core/checksum.h"
#include "core/error.h"
#include "geodesic/fast_marching.h"
#include "geometry/measures.h"
#include "io/mesh_io.h"
#include "kinds/signature_distance.h"
#include "match/string_distance.h"
#include "mesh/repair.h"
#include "kinds/describe.h"
#include "kinds/signature_io.h"
#include "signature/topological_strings.h"
#include "support/c_creature.h"
#include "support/c_describe.h"
#include "support/error_code.h"
#include "support/invariance.h"
#include "support/mesh_variants.h"
#include "support/meshes.h"
#include "support/shared_data.h"
#include "synth/articulated.h"
#include "synth/primitives.h"
#include "topomatch.h"

#include "support/missing.h"
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

namespace topomatch {
namespace {

using testing::code_of;

DescribeOptions strings_options() {
  DescribeOptions d;
  d.kind = SignatureKind::kStrings;
  return d;
}

SurfaceMesh creature(CreatureClass c, uint64_t seed, uint32_t resolution = 40) {
  CreatureOptions o;
  o.creature = c;
  o.seed = seed;
  o.resolution = resolution;
  return repair_mesh(make_creature(o)).mesh;
}

StringsSignature from_strings(const std::vector<std::vector<double>>& values) {
  StringsSignature s;
  for (const auto& v : values) {
    TopologicalString t;
    t.sdf = v;
    s.strings.push_back(t);
  }
  return s;
}

TEST(TopologicalStrings, structure_follows_the_paper_on_a_quadruped) {
  const SurfaceMesh m = creature(CreatureClass::kQuadruped, 1, 56);
  const TopologicalStructure t = topological_structure(m);
  const double area = total_area(m);
  EXPECT_NEAR(t.area, area, 1e-9 * area);  // one component
  EXPECT_NEAR(t.tip_radius, 3 * std::sqrt(0.005 * area), 1e-12);
  EXPECT_NEAR(t.node_spacing, 0.75 * std::sqrt(0.005 * area), 1e-12);
  const std::vector<double>& g = t.integral_geodesic;
  EXPECT_EQ(*std::min_element(g.begin(), g.end()), g[t.centre]);
  std::printf("  quadruped: %u vertices, %zu tips:", m.n_vertices(), t.tips.size());
  for (size_t i = 0; i < t.tips.size(); ++i) std::printf(" %zu nodes", t.node_sdf[i].size());
  std::printf("\n");
  // Four legs, a head and a tail.
  EXPECT_GE(t.tips.size(), 5u);
  EXPECT_LE(t.tips.size(), 8u);
  // Tips: the largest G within R_g (fast marching ball), in decreasing G.
  FastMarchingSolver fm(m);
  for (size_t i = 0; i < t.tips.size(); ++i) {
    const uint32_t tip = t.tips[i];
    if (i) {
      EXPECT_GT(g[t.tips[i - 1]], g[tip]);
    }
    FastMarchingOptions ball;
    ball.max_distance = t.tip_radius;
    fm.run(Vertex(tip), ball);
    for (uint32_t w : fm.settled()) EXPECT_LE(g[w], g[tip]);
  }
  // Paths: connected along edges from the tip to the centre. Nodes: floor(d / T_n) + 1 with d
  // the fast-marching distance from the centre to the tip; positive SDF values.
  fm.run(Vertex(t.centre));
  for (size_t i = 0; i < t.tips.size(); ++i) {
    const auto& path = t.paths[i];
    ASSERT_GE(path.size(), 2u);
    EXPECT_EQ(path.front(), t.tips[i]);
    EXPECT_EQ(path.back(), t.centre);
    for (size_t k = 1; k < path.size(); ++k) {
      bool adjacent = false;
      m.for_each_neighbor(Vertex(path[k - 1]), [&](Vertex w) { adjacent |= w.idx == path[k]; });
      EXPECT_TRUE(adjacent);
    }
    const double d = fm.distance(Vertex(t.tips[i]));
    EXPECT_EQ(t.node_sdf[i].size(), static_cast<size_t>(std::floor(d / t.node_spacing)) + 1);
    ASSERT_EQ(t.node_edges[i].size(), t.node_sdf[i].size());
    EXPECT_EQ(t.node_edges[i][0][0], t.tips[i]);
    for (double x : t.node_sdf[i]) EXPECT_GT(x, 0.0);
  }
  // Eq. 2 in the signature; strings share the trunk near the centre, so their last nodes agree.
  const StringsSignature s = strings_signature(m);
  ASSERT_EQ(s.strings.size(), t.tips.size());
  for (size_t i = 0; i < s.strings.size(); ++i) {
    EXPECT_EQ(s.strings[i].tip, t.tips[i]);
    EXPECT_GE(s.strings[i].geodesic_sum, 0.0);
    EXPECT_LE(s.strings[i].geodesic_sum, 1.0);
    for (size_t k = 0; k < s.strings[i].sdf.size(); ++k)
      EXPECT_EQ(s.strings[i].sdf[k], t.node_sdf[i][k] / std::sqrt(t.area));
  }
  EXPECT_DOUBLE_EQ(s.strings[0].geodesic_sum, 1.0);  // the first tip is the global maximum
}

TEST(TopologicalStrings, exact_integral_geodesic_finds_the_same_tips_on_a_small_mesh) {
  const SurfaceMesh m = creature(CreatureClass::kBiped, 3, 40);
  TopologicalStringOptions exact;
  exact.exact_integral_geodesic = true;
  const auto t0 = std::chrono::steady_clock::now();
  const TopologicalStructure a = topological_structure(m);
  const auto t1 = std::chrono::steady_clock::now();
  const TopologicalStructure b = topological_structure(m, exact);
  const auto t2 = std::chrono::steady_clock::now();
  std::printf("  biped, %u vertices: sampled %zu tips in %.0f ms, exact %zu tips in %.0f ms\n", m.n_vertices(),
              a.tips.size(), std::chrono::duration<double, std::milli>(t1 - t0).count(), b.tips.size(),
              std::chrono::duration<double, std::milli>(t2 - t1).count());
  // Tips are vertices, and the approximation shifts a maximum by a vertex or two; each exact tip
  // has a sampled one within a node spacing.
  EXPECT_EQ(a.tips.size(), b.tips.size());
  FastMarchingSolver fm(m);
  for (uint32_t tip : b.tips) {
    fm.run(Vertex(tip));
    double nearest = HUGE_VAL;
    for (uint32_t u : a.tips) nearest = std::min(nearest, fm.distance(Vertex(u)));
    EXPECT_LT(nearest, a.node_spacing);
  }
}

TEST(TopologicalStrings, description_is_deterministic_to_the_byte) {
  const SurfaceMesh m = creature(CreatureClass::kOctopus, 2);
  const std::string a = serialize_signature(describe_mesh(m, strings_options()));
  EXPECT_EQ(a, serialize_signature(describe_mesh(m, strings_options())));
  EXPECT_GT(a.size(), 24u + 28u);
}

TEST(TopologicalStrings, dissimilarity_follows_eq_3_and_4_on_hand_made_strings) {
  // Equal lengths: the mean absolute difference.
  EXPECT_DOUBLE_EQ(string_dissimilarity({1, 2, 3}, {1, 1, 1}), (0 + 1 + 2) / 3.0);
  // p longer by two: q extended with its last node, weights 1 + 0.2 and 1 + 0.4, over len(q).
  const double expected =
      (std::abs(4 - 1.0) + std::abs(2 - 2.0) + std::abs(5 - 2.0) / 1.2 + std::abs(1 - 2.0) / 1.4) / 2;
  EXPECT_DOUBLE_EQ(string_dissimilarity({4, 2, 5, 1}, {1, 2}), expected);
  EXPECT_DOUBLE_EQ(string_dissimilarity({1, 2}, {4, 2, 5, 1}), expected);  // the order does not matter
  EXPECT_DOUBLE_EQ(string_dissimilarity({4, 2, 5, 1}, {1, 2}, 0.0), (3 + 0 + 3 + 1) / 2.0);
  EXPECT_EQ(string_dissimilarity({0.3, 0.2}, {0.3, 0.2}), 0.0);
  // A longer string is farther even when its extra nodes equal the shorter one's last.
  EXPECT_EQ(string_dissimilarity({0.3, 0.2, 0.2}, {0.3, 0.2}), 0.0);
  EXPECT_GT(string_dissimilarity({0.3, 0.2, 0.4}, {0.3, 0.2}), 0.0);
}

TEST(TopologicalStrings, model_distance_pads_with_means_as_eq_5) {
  // Fig. 7's shape: 2 strings against 3. Dis matrix (rows a, columns b):
  //   a0 = {1}: b0 = {1} -> 0, b1 = {3} -> 2, b2 = {6} -> 5
  //   a1 = {4}: 3, 1, 2
  // The missing row is padded with the column means 1.5, 1.5, 3.5; the best assignment is
  // a0-b0 (0), a1-b2 (2), pad-b1 (1.5): mean 3.5 / 3 (a0-b0, a1-b1, pad-b2 would cost 4.5).
  const StringsSignature a = from_strings({{1}, {4}});
  const StringsSignature b = from_strings({{1}, {3}, {6}});
  const StringMatch m = string_match(a, b);
  EXPECT_DOUBLE_EQ(m.distance, 3.5 / 3);
  EXPECT_EQ(m.size, 3u);
  ASSERT_EQ(m.pairs.size(), 2u);
  EXPECT_EQ(m.pairs[0].a, 0u);
  EXPECT_EQ(m.pairs[0].b, 0u);
  EXPECT_EQ(m.pairs[1].a, 1u);
  EXPECT_EQ(m.pairs[1].b, 2u);
  EXPECT_DOUBLE_EQ(m.pairs[1].distance, 2.0);
  // The other order: padded columns with the row means, the same value and the same pairs.
  const StringMatch r = string_match(b, a);
  EXPECT_EQ(r.distance, m.distance);
  ASSERT_EQ(r.pairs.size(), 2u);
  EXPECT_EQ(r.pairs[0].a, 0u);
  EXPECT_EQ(r.pairs[0].b, 0u);
  // Crossed strings are matched crosswise.
  EXPECT_EQ(string_distance(from_strings({{1, 2}, {5, 5, 5}}), from_strings({{5, 5, 5}, {1, 2}})), 0.0);
  // Through signature_match: mass 1 / 3 per real pair.
  const SignatureMatch sm = signature_match(Signature(a), Signature(b));
  ASSERT_EQ(sm.flow.size(), 2u);
  EXPECT_DOUBLE_EQ(sm.flow[0].mass, 1.0 / 3);
  EXPECT_DOUBLE_EQ(sm.cost[1], 2.0);
  EXPECT_EQ(sm.distance, m.distance);
}

TEST(TopologicalStrings, distance_is_symmetric_with_identity_on_creatures) {
  std::vector<Signature> s;
  for (int c = 0; c < kCreatureClassCount; ++c)
    for (uint64_t seed = 1; seed <= 2; ++seed)
      s.push_back(describe_mesh(creature(static_cast<CreatureClass>(c), seed), strings_options()));
  double same = 0, other = 0;
  int n_same = 0, n_other = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(signature_distance(s[i], s[i]), 0.0);
    for (size_t j = 0; j < s.size(); ++j) {
      const double d = signature_distance(s[i], s[j]);
      EXPECT_EQ(d, signature_distance(s[j], s[i])) << i << " " << j;
      EXPECT_GE(d, 0.0);
      if (i != j) {
        EXPECT_GT(d, 0.0);
        (i / 2 == j / 2 ? same : other) += d;
        (i / 2 == j / 2 ? n_same : n_other) += 1;
      }
    }
  }
  std::printf("  creatures: mean distance %.4f within a class, %.4f across\n", same / n_same, other / n_other);
  EXPECT_LT(same / n_same, other / n_other);
}

TEST(TopologicalStrings, real_meshes_moved_scaled_and_retessellated_stay_closer_than_other_classes) {
  const auto cases = testing::invariance_cases(strings_options());
  if (cases.empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  ASSERT_EQ(cases.size(), testing::invariance_models().size());
  for (const auto& c : cases) {
    std::printf(
        "  %-8s %zu strings (moved %zu, subdivided %zu); moved+scaled %.5f, subdivided %.5f, nearest other "
        "class %.5f\n",
        c.label.c_str(), c.original.as<StringsSignature>().strings.size(),
        c.moved.as<StringsSignature>().strings.size(), c.subdivided.as<StringsSignature>().strings.size(),
        c.moved_distance, c.subdivided_distance, c.nearest_other);
    EXPECT_LT(c.moved_distance, 1e-3);
    EXPECT_LT(c.subdivided_distance, 0.5 * c.nearest_other);
  }
}

TEST(TopologicalStrings, saved_form_round_trips_and_rejects_corruption) {
  const Signature s = describe_mesh(creature(CreatureClass::kHand, 1), strings_options());
  const std::vector<TopologicalString>& strings = s.as<StringsSignature>().strings;
  const std::string bytes = serialize_signature(s);
  size_t nodes = 0;
  for (const auto& t : strings) nodes += t.sdf.size();
  EXPECT_EQ(bytes.size(), 24 + 28 * strings.size() + 4 * nodes + 4);
  const Signature back = deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  ASSERT_EQ(back.kind(), SignatureKind::kStrings);
  const std::vector<TopologicalString>& back_strings = back.as<StringsSignature>().strings;
  ASSERT_EQ(back_strings.size(), strings.size());
  for (size_t i = 0; i < strings.size(); ++i) {
    EXPECT_EQ(back_strings[i].tip, strings[i].tip);
    EXPECT_EQ(back_strings[i].position, strings[i].position);
    EXPECT_EQ(back_strings[i].geodesic_sum, strings[i].geodesic_sum);
    EXPECT_EQ(back_strings[i].sdf, strings[i].sdf);
  }
  EXPECT_EQ(serialize_signature(back), bytes);
  EXPECT_EQ(signature_distance(back, s), 0.0);
  auto load = [](const std::string& b) {
    return code_of([&] { deserialize_signature(reinterpret_cast<const uint8_t*>(b.data()), b.size()); });
  };
  std::string flipped = bytes;
  flipped[40] ^= 0x01;
  EXPECT_EQ(load(flipped), ErrorCode::kCorruptData);
  EXPECT_EQ(load(bytes.substr(0, bytes.size() - 1)), ErrorCode::kTruncated);
  EXPECT_EQ(load(bytes + std::string(1, '\0')), ErrorCode::kMalformed);
  // Values out of range and inconsistent counts, each re-checksummed so the checks reject them.
  Signature bad = s;
  bad.as<StringsSignature>().strings[0].geodesic_sum = 1.5;
  EXPECT_EQ(load(serialize_signature(bad)), ErrorCode::kMalformed);
  bad = s;
  bad.as<StringsSignature>().strings[0].sdf[0] = -0.1;
  EXPECT_EQ(load(serialize_signature(bad)), ErrorCode::kMalformed);
  bad.as<StringsSignature>().strings[0].sdf[0] = std::nan("");
  EXPECT_EQ(load(serialize_signature(bad)), ErrorCode::kMalformed);
  // The first string's node count set to 0, the checksum redone: rejected by the count check.
  std::string zero = bytes;
  zero[28] = zero[29] = zero[30] = zero[31] = 0;
  const uint32_t crc = crc32c(reinterpret_cast<const uint8_t*>(zero.data()), zero.size() - 4);
  for (int i = 0; i < 4; ++i) zero[zero.size() - 4 + i] = static_cast<char>((crc >> (8 * i)) & 0xffu);
  EXPECT_EQ(load(zero), ErrorCode::kMalformed);
  std::string huge = bytes;
  huge[12] = huge[13] = huge[14] = static_cast<char>(0xff);  // N near 2^32: over the node limit
  huge[15] = 0x7f;
  EXPECT_EQ(load(huge), ErrorCode::kLimitExceeded);
  std::string few = bytes;
  few[12] = 1;  // N = 1 < m: fewer nodes than strings
  few[13] = few[14] = few[15] = 0;
  if (strings.size() > 1) {
    EXPECT_EQ(load(few), ErrorCode::kMalformed);
  }
  std::string no_strings = bytes.substr(0, 24);
  no_strings[16] = no_strings[17] = no_strings[18] = no_strings[19] = 0;
  EXPECT_EQ(load(no_strings + std::string(4, '\0')), ErrorCode::kMalformed);
  Signature empty_string = s;
  empty_string.as<StringsSignature>().strings[0].sdf.clear();
  EXPECT_EQ(code_of([&] { serialize_signature(empty_string); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { serialize_signature(Signature(from_strings({}))); }), ErrorCode::kInvalidArgument);
}

TEST(TopologicalStrings, degenerate_meshes_and_bad_input) {
  SurfaceMesh empty;
  EXPECT_EQ(code_of([&] { strings_signature(empty); }), ErrorCode::kEmptyMesh);
  const SurfaceMesh flat = SurfaceMesh::from_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, {{0, 1, 2}});
  EXPECT_EQ(code_of([&] { strings_signature(flat); }), ErrorCode::kEmptyMesh);
  // A tetrahedron (4 vertices): R_g covers it all, the one maximum of G gives one string.
  const SurfaceMesh tet = testing::make_mesh(tetrahedron());
  const StringsSignature t = strings_signature(tet);
  ASSERT_EQ(t.strings.size(), 1u);
  EXPECT_GE(t.strings[0].sdf.size(), 1u);
  // A sphere has no protrusion: G is nearly flat, and still at least one string and no error.
  const StringsSignature sphere = strings_signature(testing::make_mesh(icosphere(3)));
  EXPECT_GE(sphere.strings.size(), 1u);
  // Several components: only the one of largest area is described, the same as alone.
  TriangleSoup two = make_creature(CreatureOptions{});
  const SurfaceMesh alone = repair_mesh(two).mesh;
  const TriangleSoup ball = icosphere(2, 0.1);
  const auto base = static_cast<uint32_t>(two.positions.size());
  for (const auto& p : ball.positions) two.positions.push_back({p[0] + 5, p[1], p[2]});
  for (const auto& f : ball.triangles) two.triangles.push_back({f[0] + base, f[1] + base, f[2] + base});
  RepairOptions keep_all;
  const SurfaceMesh both = repair_mesh(two, keep_all).mesh;
  const StringsSignature a = strings_signature(alone), b = strings_signature(both);
  ASSERT_EQ(a.strings.size(), b.strings.size());
  for (size_t i = 0; i < a.strings.size(); ++i) EXPECT_EQ(a.strings[i].sdf.size(), b.strings[i].sdf.size());
  // An open surface: every SDF ray escapes, the nodes get 0 rather than NaN.
  const StringsSignature plane = strings_signature(testing::make_mesh(grid_plane(1, 0.3, 20, 6)));
  for (const auto& s : plane.strings)
    for (double x : s.sdf) EXPECT_EQ(x, 0.0);
  // Options.
  TopologicalStringOptions o;
  o.tip_radius_factor = 0;
  EXPECT_EQ(code_of([&] { strings_signature(tet, o); }), ErrorCode::kInvalidArgument);
  o = {};
  o.node_spacing_factor = std::nan("");
  EXPECT_EQ(code_of([&] { strings_signature(tet, o); }), ErrorCode::kInvalidArgument);
  o = {};
  o.base_vertices = 0;
  EXPECT_EQ(code_of([&] { strings_signature(tet, o); }), ErrorCode::kInvalidArgument);
  // The C ABI's bounds are these (tm_strings_describe_options): at each, inside taken, outside refused.
  o.base_vertices = kMaxStringsBaseVertices;
  EXPECT_NO_THROW(check_topological_string_options(o));
  o.base_vertices = kMaxStringsBaseVertices + 1;
  EXPECT_EQ(code_of([&] { check_topological_string_options(o); }), ErrorCode::kInvalidArgument);
  o = {};
  o.sdf.rays = kMaxSdfRays;
  EXPECT_NO_THROW(check_topological_string_options(o));
  o.sdf.rays = kMaxSdfRays + 1;
  EXPECT_EQ(code_of([&] { check_topological_string_options(o); }), ErrorCode::kInvalidArgument);
  o = {};
  o.sdf.rays = 0;
  EXPECT_EQ(code_of([&] { strings_signature(tet, o); }), ErrorCode::kInvalidArgument);
  o = {};
  o.max_strings = 2;
  EXPECT_LE(strings_signature(creature(CreatureClass::kOctopus, 1), o).strings.size(), 2u);
  // Distances: mixed kinds, empty signatures, bad alpha, non-finite values.
  const Signature bdla = describe_mesh(tet);
  EXPECT_EQ(code_of([&] { signature_distance(Signature(t), bdla); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { signature_match(bdla, Signature(t)); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { string_distance(t, from_strings({})); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { string_distance(t, from_strings({{}})); }), ErrorCode::kInvalidArgument);
  StringDistanceOptions so;
  so.alpha = -1;
  EXPECT_EQ(code_of([&] { string_distance(t, t, so); }), ErrorCode::kInvalidArgument);
  so.alpha = HUGE_VAL;
  EXPECT_EQ(code_of([&] { string_distance(t, t, so); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { string_distance(t, from_strings({{std::nan("")}})); }), ErrorCode::kInvalidArgument);
}

TEST(TopologicalStrings, cancellation_stops_the_description) {
  const SurfaceMesh m = creature(CreatureClass::kBiped, 1);
  DescribeOptions d = strings_options();
  int calls = 0;
  d.progress = [&](double, const char*) { return ++calls < 5; };
  EXPECT_EQ(code_of([&] { describe_mesh(m, d); }), ErrorCode::kCancelled);
  EXPECT_EQ(calls, 5);
}

TEST(TopologicalStrings, kind_through_the_c_abi) {
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
  tm_creature_options co = testing::c_creature_options(TM_CREATURE_QUADRUPED);
  tm_mesh* mesh = nullptr;
  ASSERT_EQ(tm_mesh_create_creature(ctx, &co, nullptr, &mesh), TM_OK) << tm_context_last_error(ctx);
  tm_describe_options o;
  tm_describe_options_init(&o, sizeof o);
  EXPECT_EQ(o.strings_sdf_rays, 30u);
  EXPECT_EQ(o.strings_cone_angle_deg, 120.0);
  EXPECT_EQ(o.strings_exact_integral, 0);
  EXPECT_EQ(o.strings_base_vertices, 128u);
  o.kind = TM_SIGNATURE_STRINGS;
  tm_signature* sig = nullptr;
  ASSERT_EQ(tm_signature_compute(ctx, mesh, &o, &sig), TM_OK) << tm_context_last_error(ctx);
  tm_signature_kind k = 0;
  ASSERT_EQ(tm_signature_get_kind(ctx, sig, &k), TM_OK);
  EXPECT_EQ(k, TM_SIGNATURE_STRINGS);
  // Features: one per string, at its tip, region = its node count.
  size_t n = 0;
  ASSERT_EQ(tm_signature_feature_count(ctx, sig, &n), TM_OK);
  ASSERT_GE(n, 4u);
  std::vector<tm_feature> f(n);
  EXPECT_EQ(tm_signature_get_features(ctx, sig, f.data(), n - 1), TM_ERROR_BUFFER_TOO_SMALL);
  ASSERT_EQ(tm_signature_get_features(ctx, sig, f.data(), n), TM_OK);
  for (const tm_feature& x : f) {
    EXPECT_EQ(x.kind, TM_FEATURE_POINT);
    EXPECT_GE(x.region, 1u);
    EXPECT_NEAR(x.weight, 1.0 / n, 1e-15);
  }
  EXPECT_EQ(f[0].geodesic_sum, 1.0);
  // Round trip through bytes; distance 0 to itself, match lists n pairs.
  size_t size = 0;
  ASSERT_EQ(tm_signature_serialize(ctx, sig, nullptr, 0, &size), TM_OK);
  std::vector<uint8_t> buf(size);
  ASSERT_EQ(tm_signature_serialize(ctx, sig, buf.data(), buf.size(), &size), TM_OK);
  tm_signature* back = nullptr;
  ASSERT_EQ(tm_signature_deserialize(ctx, buf.data(), buf.size(), &back), TM_OK) << tm_context_last_error(ctx);
  double d = -1;
  EXPECT_EQ(tm_signature_distance(ctx, sig, back, nullptr, &d), TM_OK);
  EXPECT_EQ(d, 0.0);
  size_t count = 0;
  EXPECT_EQ(tm_signature_match(ctx, sig, back, nullptr, nullptr, 0, &count, &d), TM_OK);
  EXPECT_EQ(count, n);
  // Alpha through tm_distance_options, rejected when negative.
  tm_distance_options dopt;
  tm_distance_options_init(&dopt, sizeof dopt);
  EXPECT_EQ(dopt.strings_alpha, 0.2);
  dopt.strings_alpha = -0.5;
  EXPECT_EQ(tm_signature_distance(ctx, sig, back, &dopt, &d), TM_ERROR_INVALID_ARGUMENT);
  // Bad describe options; a mixed-kind comparison.
  tm_signature* none = nullptr;
  for (int which = 0; which < 4; ++which) {
    tm_describe_options b;
    tm_describe_options_init(&b, sizeof b);
    b.kind = TM_SIGNATURE_STRINGS;
    if (which == 0) b.strings_sdf_rays = 0;
    if (which == 1) b.strings_cone_angle_deg = 180;
    if (which == 2) b.strings_exact_integral = 2;
    if (which == 3) b.strings_base_vertices = 0;
    EXPECT_EQ(tm_signature_compute(ctx, mesh, &b, &none), TM_ERROR_INVALID_ARGUMENT) << which;
    EXPECT_EQ(none, nullptr);
  }
  tm_signature* bdla = nullptr;
  ASSERT_EQ(tm_signature_compute(ctx, mesh, topomatch::testing::bdla_describe(), &bdla), TM_OK);
  EXPECT_EQ(tm_signature_distance(ctx, sig, bdla, nullptr, &d), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(ctx)).find("strings"), std::string::npos);
  uint32_t region = 0;
  EXPECT_EQ(tm_signature_get_vertex_regions(ctx, sig, &region, 1), TM_ERROR_INVALID_ARGUMENT);
  tm_signature_destroy(bdla);
  tm_signature_destroy(back);
  tm_signature_destroy(sig);
  tm_mesh_destroy(mesh);
  tm_context_destroy(ctx);
}

}  // namespace
}  // namespace topomatch
