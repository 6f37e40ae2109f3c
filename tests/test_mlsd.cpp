// MLSD with bipartite matching (thesis chapter 4): the features' defining properties (point
// types, G_norm range, curvature distributions), invariance on real meshes, determinism, Eq.
// 4.7-4.11 on hand-made signatures, symmetry and identity of the distance, the saved form (and
// that BDLA's v1 bytes still load unchanged), bad input, and the kinds through the C ABI.
#include "core/error.h"
#include "io/mesh_io.h"
#include "match/mlsd_distance.h"
#include "kinds/signature_distance.h"
#include "mesh/repair.h"
#include "kinds/describe.h"
#include "signature/mlsd_features.h"
#include "kinds/signature_io.h"
#include "support/c_creature.h"
#include "support/error_code.h"
#include "support/invariance.h"
#include "support/mesh_variants.h"
#include "support/meshes.h"
#include "support/shared_data.h"
#include "synth/articulated.h"
#include "synth/primitives.h"
#include "topomatch.h"

#include "support/missing.h"
#include "support/option_refusal.h"
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <string>

namespace topomatch {
namespace {

using testing::code_of;

DescribeOptions mlsd_options() {
  DescribeOptions d;
  d.kind = SignatureKind::kMlsd;
  return d;
}

SurfaceMesh creature(CreatureClass c, uint64_t seed, uint32_t resolution = 40) {
  CreatureOptions o;
  o.creature = c;
  o.seed = seed;
  o.resolution = resolution;
  return repair_mesh(make_creature(o)).mesh;
}

MlsdPoint point(MlsdPointType type, double g, int band) {
  MlsdPoint p;
  p.type = type;
  p.geodesic_sum = g;
  p.curvature[band] = 1;
  return p;
}

MlsdSignature from_points(std::vector<MlsdPoint> points) {
  MlsdSignature s;
  s.points = std::move(points);
  return s;
}

TEST(Mlsd, features_hold_typed_points_with_normalised_values) {
  const SurfaceMesh m = creature(CreatureClass::kQuadruped, 1);
  DescribeOptions full = mlsd_options();
  full.proxy_vertices = 0;  // the points' positions are the mesh's (through a proxy, the proxy's)
  const Signature s = describe_mesh(m, full);
  ASSERT_EQ(s.kind(), SignatureKind::kMlsd);
  EXPECT_EQ(s.find<BdlaSignature>(), nullptr);  // no BDLA features
  const std::vector<MlsdPoint>& points = s.as<MlsdSignature>().points;
  size_t maxima = 0, saddles = 0;
  double g_max = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const MlsdPoint& p = points[i];
    (p.type == MlsdPointType::kMaximum ? maxima : saddles) += 1;
    if (i) {
      EXPECT_LE(points[i - 1].type, p.type) << "maxima come first";
    }
    EXPECT_GE(p.geodesic_sum, 0.0);
    EXPECT_LE(p.geodesic_sum, 1.0);
    g_max = std::max(g_max, p.geodesic_sum);
    EXPECT_NEAR(std::accumulate(p.curvature.begin(), p.curvature.end(), 0.0), 1.0, 20.0 / 65535);
    ASSERT_LT(p.vertex, m.n_vertices());
    const Vec3& x = m.position(Vertex(p.vertex));
    EXPECT_NEAR(p.position[0], x.x(), 1e-6 * (1 + std::abs(x.x())));
  }
  std::printf("  quadruped: %zu local maximum points, %zu saddles\n", maxima, saddles);
  // Four legs, head and tail end in maxima (plus the LSD's source); the limbs branch at saddles.
  EXPECT_GE(maxima, 5u);
  EXPECT_GE(saddles, 3u);
  EXPECT_DOUBLE_EQ(g_max, 1.0);  // G_max is taken over the points, so the farthest one is at 1
  // Without the branch-length rule only the thesis's one-vertex noise rule applies: more points.
  DescribeOptions thesis = full;
  thesis.mlsd.min_branch_fraction = 0;
  EXPECT_GE(describe_mesh(m, thesis).as<MlsdSignature>().points.size(), points.size());
  thesis.mlsd.min_branch_fraction = 1.5;
  EXPECT_EQ(code_of([&] { describe_mesh(m, thesis); }), ErrorCode::kInvalidArgument);
}

TEST(Mlsd, description_is_deterministic_to_the_byte) {
  const SurfaceMesh m = creature(CreatureClass::kOctopus, 2);
  EXPECT_EQ(serialize_signature(describe_mesh(m, mlsd_options())),
            serialize_signature(describe_mesh(m, mlsd_options())));
}

TEST(Mlsd, distance_follows_eq_4_7_to_4_11_on_hand_made_signatures) {
  // A: one maximum. B: the same maximum and a second one that matches nothing (G 1, band 19).
  const MlsdSignature a = from_points({point(MlsdPointType::kMaximum, 0.0, 0)});
  const MlsdSignature b =
      from_points({point(MlsdPointType::kMaximum, 0.0, 0), point(MlsdPointType::kMaximum, 1.0, 19)});
  // Maxima: c(M) = 1 (A's point to B's first), Sim_set = 1 / 2; no saddles on either side: 1.
  // Sim_model = 0.5 * 1 + 0.5 * 0.5 = 0.75.
  EXPECT_DOUBLE_EQ(mlsd_distance(a, b), 0.25);
  EXPECT_DOUBLE_EQ(mlsd_distance(b, a), 0.25);
  // Eq. 4.7: |dG| = 1, L2 of two unit bands sqrt(2) / sqrt(2) = 1: Dist_tp = 1 for any W_t.
  EXPECT_DOUBLE_EQ(mlsd_point_distance(b.points[0], b.points[1], 0.3), 1.0);
  MlsdPoint half = point(MlsdPointType::kMaximum, 0.5, 0);
  EXPECT_DOUBLE_EQ(mlsd_point_distance(a.points[0], half, 0.3), 0.15);
  // A saddle only in C: the saddle term has one empty side, Sim 0.
  MlsdSignature c = a;
  c.points.push_back(point(MlsdPointType::kSaddle, 0.2, 3));
  MlsdDistanceOptions o;
  o.w_s = 0.25;
  EXPECT_DOUBLE_EQ(mlsd_distance(a, c, o), 0.25);  // 1 - (0.25 * 0 + 0.75 * 1)
  // Two maxima each side, crossed: the matching must pair them crosswise (distance 0).
  const MlsdSignature p =
      from_points({point(MlsdPointType::kMaximum, 0.1, 2), point(MlsdPointType::kMaximum, 0.9, 15)});
  const MlsdSignature q =
      from_points({point(MlsdPointType::kMaximum, 0.9, 15), point(MlsdPointType::kMaximum, 0.1, 2)});
  EXPECT_DOUBLE_EQ(mlsd_distance(p, q), 0.0);
  const MlsdMatch match = mlsd_match(p, q);
  ASSERT_EQ(match.pairs.size(), 2u);
  EXPECT_EQ(match.pairs[0].b, 1u);
  EXPECT_EQ(match.pairs[1].b, 0u);
}

TEST(Mlsd, distance_is_symmetric_bounded_with_identity) {
  std::vector<Signature> s;
  for (int c = 0; c < kCreatureClassCount; ++c)
    for (uint64_t seed = 1; seed <= 2; ++seed)
      s.push_back(describe_mesh(creature(static_cast<CreatureClass>(c), seed), mlsd_options()));
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(signature_distance(s[i], s[i]), 0.0);
    for (size_t j = 0; j < s.size(); ++j) {
      const double d = signature_distance(s[i], s[j]);
      EXPECT_EQ(d, signature_distance(s[j], s[i])) << i << " " << j;
      EXPECT_GE(d, 0.0);
      EXPECT_LE(d, 1.0);
      if (i != j) {
        EXPECT_GT(d, 0.0);
      }
    }
  }
  // The flow read-back: one entry per matched pair, costs are Eq. 4.7, shares sum with the
  // similarities to the distance: 1 - sum(share * (1 - cost)) over the matched pairs.
  const SignatureMatch m = signature_match(s[0], s[5]);
  const std::vector<MlsdPoint>& from = s[0].as<MlsdSignature>().points;
  const std::vector<MlsdPoint>& to = s[5].as<MlsdSignature>().points;
  double sim = 0;
  for (size_t k = 0; k < m.flow.size(); ++k) {
    EXPECT_NEAR(m.cost[k], mlsd_point_distance(from[m.flow[k].from], to[m.flow[k].to], 0.5), 1e-15);
    sim += m.flow[k].mass * (1 - m.cost[k]);
  }
  EXPECT_NEAR(1 - sim, m.distance, 1e-12);
  EXPECT_EQ(m.distance, signature_distance(s[0], s[5]));
}

TEST(Mlsd, real_meshes_moved_scaled_and_retessellated_stay_closer_than_other_classes) {
  const auto cases = testing::invariance_cases(mlsd_options());
  if (cases.empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  ASSERT_EQ(cases.size(), testing::invariance_models().size());
  for (const auto& c : cases) {
    std::printf("  %-8s %zu points; moved+scaled %.4f, subdivided %.4f, nearest other class %.4f\n", c.label.c_str(),
                c.original.as<MlsdSignature>().points.size(), c.moved_distance, c.subdivided_distance, c.nearest_other);
    // Measured: moved 0.0000 for all five, subdivided 0.005-0.018 against nearest others >= 0.047.
    EXPECT_LT(c.moved_distance, 1e-3);
    EXPECT_LT(c.subdivided_distance, 0.03);
    EXPECT_LT(c.subdivided_distance, 0.5 * c.nearest_other);
  }
}

TEST(Mlsd, saved_form_round_trips_and_rejects_corruption) {
  const Signature s = describe_mesh(creature(CreatureClass::kHand, 1), mlsd_options());
  const std::vector<MlsdPoint>& points = s.as<MlsdSignature>().points;
  const std::string bytes = serialize_signature(s);
  EXPECT_EQ(bytes.size(), 24 + 68 * points.size() + 4);
  const Signature back = deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  const std::vector<MlsdPoint>& back_points = back.as<MlsdSignature>().points;
  ASSERT_EQ(back_points.size(), points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(back_points[i].type, points[i].type);
    EXPECT_EQ(back_points[i].vertex, points[i].vertex);
    EXPECT_EQ(back_points[i].position, points[i].position);
    EXPECT_EQ(back_points[i].geodesic_sum, points[i].geodesic_sum);
    EXPECT_EQ(back_points[i].curvature, points[i].curvature);
  }
  EXPECT_EQ(serialize_signature(back), bytes);
  EXPECT_EQ(signature_distance(back, s), 0.0);
  auto load = [](const std::string& b) {
    return code_of([&] { deserialize_signature(reinterpret_cast<const uint8_t*>(b.data()), b.size()); });
  };
  std::string flipped = bytes;
  flipped[30] ^= 0x01;
  EXPECT_EQ(load(flipped), ErrorCode::kCorruptData);
  EXPECT_EQ(load(bytes.substr(0, bytes.size() - 1)), ErrorCode::kTruncated);
  EXPECT_EQ(load(bytes.substr(0, 10)), ErrorCode::kTruncated);
  // Values out of range, each re-checksummed so the range checks are what rejects them.
  Signature bad = s;
  bad.as<MlsdSignature>().points[0].geodesic_sum = 1.5;
  EXPECT_EQ(load(serialize_signature(bad)), ErrorCode::kMalformed);
  bad = s;
  bad.as<MlsdSignature>().points[0].type = static_cast<MlsdPointType>(7);
  EXPECT_EQ(load(serialize_signature(bad)), ErrorCode::kMalformed);
  std::string other_kind = bytes;
  other_kind[8] = 9;
  EXPECT_EQ(load(other_kind), ErrorCode::kVersionMismatch);
  std::string no_points = bytes.substr(0, 24);
  no_points[16] = no_points[17] = no_points[18] = no_points[19] = 0;
  EXPECT_EQ(load(no_points + std::string(4, '\0')), ErrorCode::kMalformed);
}

TEST(Mlsd, bdla_format_one_bytes_still_load_and_reserialise_identically) {
  const Signature bdla = describe_mesh(creature(CreatureClass::kBiped, 1));
  const std::string v1 = serialize_signature(bdla);
  ASSERT_EQ(v1.substr(0, 4), "TMSG");
  EXPECT_EQ(static_cast<uint8_t>(v1[4]), 1u);  // format version 1
  EXPECT_EQ(static_cast<uint8_t>(v1[8]), 1u);  // kind BDLA
  const Signature back = deserialize_signature(reinterpret_cast<const uint8_t*>(v1.data()), v1.size());
  EXPECT_EQ(back.kind(), SignatureKind::kBdla);
  EXPECT_EQ(back.find<MlsdSignature>(), nullptr);  // no MLSD points
  EXPECT_EQ(back.find<D2Signature>(), nullptr);    // no D2 histogram
  EXPECT_EQ(serialize_signature(back), v1);
}

TEST(Mlsd, rejects_bad_input_and_mixed_kinds) {
  SurfaceMesh empty;
  EXPECT_EQ(code_of([&] { mlsd_signature(empty); }), ErrorCode::kEmptyMesh);
  const SurfaceMesh flat = SurfaceMesh::from_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, {{0, 1, 2}});
  EXPECT_EQ(code_of([&] { mlsd_signature(flat); }), ErrorCode::kEmptyMesh);
  const SurfaceMesh sphere = testing::make_mesh(icosphere(2));
  MlsdFeatureOptions fo;
  fo.centre_samples = 0;
  EXPECT_EQ(code_of([&] { mlsd_signature(sphere, fo); }), ErrorCode::kInvalidArgument);
  fo = {};
  fo.max_points = 1;
  const MlsdSignature s = mlsd_signature(sphere);
  if (s.points.size() > 1) {
    EXPECT_EQ(code_of([&] { mlsd_signature(sphere, fo); }), ErrorCode::kLimitExceeded);
  }

  const Signature bdla = describe_mesh(sphere);
  EXPECT_EQ(code_of([&] { signature_distance(Signature(s), bdla); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { signature_match(bdla, Signature(s)); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { mlsd_distance(s, from_points({})); }), ErrorCode::kInvalidArgument);
  MlsdDistanceOptions o;
  o.w_t = 1.5;
  EXPECT_EQ(code_of([&] { mlsd_distance(s, s, o); }), ErrorCode::kInvalidArgument);
  o = {};
  o.w_s = std::nan("");
  EXPECT_EQ(code_of([&] { mlsd_distance(s, s, o); }), ErrorCode::kInvalidArgument);
  MlsdSignature nan_point = s;
  nan_point.points[0].curvature[3] = std::nan("");
  EXPECT_EQ(code_of([&] { mlsd_distance(s, nan_point); }), ErrorCode::kInvalidArgument);
}

using testing::CDescribe;
using testing::refusal;

// check_mlsd_feature_options holds the bounds for C++ callers and for the C ABI's
// tm_mlsd_describe_options: at each bound both take the value just inside and refuse the one just
// outside, with the same message but for the field's name.
TEST(Mlsd, cpp_and_c_abi_refuse_the_same_options_at_each_bound) {
  struct Case {
    double branch;
    uint32_t samples;
    const char* refused;  // the message after the field's prefix, "" when taken
  };
  const char* branch = "min_branch_fraction must be in [0, 1)";
  const char* samples = "centre_samples must be in [1, 65536]";
  const std::vector<Case> cases = {
      {0.0, 24, ""},
      {std::nextafter(1.0, 0.0), 24, ""},
      {std::nextafter(0.0, -1.0), 24, branch},
      {1.0, 24, branch},
      {std::nan(""), 24, branch},
      {0.05, 1, ""},
      {0.05, kMaxMlsdCentreSamples, ""},
      {0.05, 0, samples},
      {0.05, kMaxMlsdCentreSamples + 1, samples},
  };
  const SurfaceMesh sphere = testing::make_mesh(icosphere(1));
  const CDescribe c;
  for (const Case& k : cases) {
    SCOPED_TRACE("min_branch_fraction " + std::to_string(k.branch) + ", " + std::to_string(k.samples) + " samples");
    const std::string refused = k.refused;
    const auto named = [&](const std::string& prefix) { return refused.empty() ? "" : prefix + refused; };
    MlsdFeatureOptions o;
    o.min_branch_fraction = k.branch;
    o.centre_samples = k.samples;
    EXPECT_EQ(refusal([&] { check_mlsd_feature_options(o); }), named("MLSD: "));
    if (!refused.empty()) {
      EXPECT_EQ(refusal([&] { mlsd_signature(sphere, o); }), named("MLSD: "));
    }

    tm_mlsd_describe_options l;
    tm_mlsd_describe_options_init(&l, sizeof l);
    l.min_branch_fraction = k.branch;
    l.centre_samples = k.samples;
    tm_describe_options d;
    tm_describe_options_init(&d, sizeof d);
    d.kind = TM_SIGNATURE_MLSD;
    d.next = &l;
    EXPECT_EQ(c.refusal(d), named("tm_mlsd_describe_options."));
  }
  // Only C++ callers can set these.
  MlsdFeatureOptions o;
  o.max_points = 0;
  EXPECT_EQ(refusal([&] { check_mlsd_feature_options(o, "x."); }), "x.max_points must be at least 1");
  o = {};
  const std::vector<double> field(4, 0.0);
  o.lsd.distance_field = &field;
  EXPECT_EQ(refusal([&] { check_mlsd_feature_options(o); }), "MLSD: lsd.distance_field must not be set");
}

TEST(Mlsd, kinds_through_the_c_abi) {
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
  tm_creature_options co = testing::c_creature_options(TM_CREATURE_QUADRUPED);
  tm_mesh* mesh = nullptr;
  ASSERT_EQ(tm_mesh_create_creature(ctx, &co, nullptr, &mesh), TM_OK) << tm_context_last_error(ctx);
  tm_signature* sig[3] = {nullptr, nullptr, nullptr};
  const tm_signature_kind kinds[3] = {TM_SIGNATURE_BDLA, TM_SIGNATURE_D2, TM_SIGNATURE_MLSD};
  for (int i = 0; i < 3; ++i) {
    tm_describe_options o;
    tm_describe_options_init(&o, sizeof o);
    EXPECT_EQ(o.d2_sample_pairs, 200000u);
    EXPECT_EQ(o.d2_bins, 64u);
    o.kind = kinds[i];
    ASSERT_EQ(tm_signature_compute(ctx, mesh, &o, &sig[i]), TM_OK) << tm_context_last_error(ctx);
    tm_signature_kind k = 0;
    ASSERT_EQ(tm_signature_get_kind(ctx, sig[i], &k), TM_OK);
    EXPECT_EQ(k, kinds[i]);
    double d = -1;
    EXPECT_EQ(tm_signature_distance(ctx, sig[i], sig[i], nullptr, &d), TM_OK);
    EXPECT_EQ(d, 0.0);
    // Serialise and load back: same distance to a fresh copy.
    size_t size = 0;
    ASSERT_EQ(tm_signature_serialize(ctx, sig[i], nullptr, 0, &size), TM_OK);
    std::vector<uint8_t> buf(size);
    ASSERT_EQ(tm_signature_serialize(ctx, sig[i], buf.data(), buf.size(), &size), TM_OK);
    tm_signature* back = nullptr;
    ASSERT_EQ(tm_signature_deserialize(ctx, buf.data(), buf.size(), &back), TM_OK) << tm_context_last_error(ctx);
    EXPECT_EQ(tm_signature_distance(ctx, sig[i], back, nullptr, &d), TM_OK);
    EXPECT_EQ(d, 0.0);
    tm_signature_destroy(back);
  }
  double d = 0;
  EXPECT_EQ(tm_signature_distance(ctx, sig[0], sig[1], nullptr, &d), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(ctx)).find("cannot compare a BDLA signature with a D2"),
            std::string::npos);
  EXPECT_EQ(tm_signature_distance(ctx, sig[2], sig[1], nullptr, &d), TM_ERROR_INVALID_ARGUMENT);
  // D2 has no features; MLSD's read back as points.
  size_t n = 99;
  EXPECT_EQ(tm_signature_feature_count(ctx, sig[1], &n), TM_OK);
  EXPECT_EQ(n, 0u);
  EXPECT_EQ(tm_signature_get_features(ctx, sig[1], nullptr, 0), TM_OK);
  EXPECT_EQ(tm_signature_feature_count(ctx, sig[2], &n), TM_OK);
  ASSERT_GT(n, 0u);
  std::vector<tm_feature> f(n);
  EXPECT_EQ(tm_signature_get_features(ctx, sig[2], f.data(), n - 1), TM_ERROR_BUFFER_TOO_SMALL);
  ASSERT_EQ(tm_signature_get_features(ctx, sig[2], f.data(), n), TM_OK);
  EXPECT_EQ(f[0].region, 0u);  // a local maximum point first
  EXPECT_NEAR(f[0].weight, 1.0 / n, 1e-15);
  uint32_t region = 0;
  EXPECT_EQ(tm_signature_get_vertex_regions(ctx, sig[1], &region, 1), TM_ERROR_INVALID_ARGUMENT);
  // MLSD weights through tm_distance_options; out of range is rejected.
  tm_distance_options dopt;
  tm_distance_options_init(&dopt, sizeof dopt);
  EXPECT_EQ(dopt.mlsd_w_t, 0.5);
  dopt.mlsd_w_s = 2;
  EXPECT_EQ(tm_signature_distance(ctx, sig[2], sig[2], &dopt, &d), TM_ERROR_INVALID_ARGUMENT);
  // Unknown kind and bad D2 options.
  tm_describe_options o;
  tm_describe_options_init(&o, sizeof o);
  o.kind = 99;
  tm_signature* none = nullptr;
  EXPECT_EQ(tm_signature_compute(ctx, mesh, &o, &none), TM_ERROR_INVALID_ARGUMENT);
  tm_describe_options_init(&o, sizeof o);
  o.kind = TM_SIGNATURE_D2;
  o.d2_bins = 0;
  EXPECT_EQ(tm_signature_compute(ctx, mesh, &o, &none), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(none, nullptr);
  for (tm_signature* s : sig) tm_signature_destroy(s);
  tm_mesh_destroy(mesh);
  tm_context_destroy(ctx);
}

}  // namespace
}  // namespace topomatch
