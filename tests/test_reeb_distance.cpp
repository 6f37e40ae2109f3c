// Hilaga's topology matching between MRG signatures: identity, symmetry and range of the
// distance, SIM on hand-made graphs, that topology and proportions separate shapes, determinism of
// describe to the byte, invariance on real meshes (moved, scaled, re-tessellated), the saved form
// (round trip, corrupt payloads rejected, the other kinds unaffected), bad input and the C ABI.
#include "core/checksum.h"
#include "core/error.h"
#include "io/mesh_io.h"
#include "match/reeb_distance.h"
#include "kinds/signature_distance.h"
#include "mesh/repair.h"
#include "kinds/describe.h"
#include "signature/mrg_features.h"
#include "kinds/signature_io.h"
#include "support/c_creature.h"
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
#include <cstring>
#include <algorithm>
#include <functional>
#include <string>

namespace topomatch {
namespace {

ErrorCode code_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.code();
  }
  return ErrorCode::kInternal;
}

DescribeOptions mrg_options() {
  DescribeOptions d;
  d.kind = SignatureKind::kReeb;
  return d;
}

SurfaceMesh creature(CreatureClass c, uint64_t seed, uint32_t resolution = 40) {
  CreatureOptions o;
  o.creature = c;
  o.seed = seed;
  o.resolution = resolution;
  return repair_mesh(make_creature(o)).mesh;
}

// A hand-made graph at R = 1: the finest level's nodes with their intervals and area shares,
// mu extents filling their intervals, and the given edges.
ReebGraph hand_made(const std::vector<std::pair<uint32_t, double>>& nodes,
                    const std::vector<std::pair<uint32_t, uint32_t>>& edges) {
  std::vector<ReebFinestNode> f;
  for (const auto& n : nodes) {
    ReebFinestNode x;
    x.interval = n.first;
    x.area = n.second;
    x.mu_min = 0.5 * n.first;
    x.mu_max = 0.5 * (n.first + 1);
    f.push_back(x);
  }
  return reeb_graph_from_finest(1, f, edges);
}

TEST(ReebDistance, sim_follows_hilaga_on_hand_made_graphs) {
  // Two chains of two nodes: level 0 one node each (area 1, length 1: sim 1); level 1 interval
  // 0 areas 0.6 / 0.3, interval 1 areas 0.4 / 0.7, lengths 0.5 each. SIM = (1 + sum) / 2 with
  // sum = 0.5 (0.3 + 0.5) + 0.5 (0.4 + 0.5) = 0.85.
  const ReebGraph a = hand_made({{0, 0.6}, {1, 0.4}}, {{0, 1}});
  const ReebGraph b = hand_made({{0, 0.3}, {1, 0.7}}, {{0, 1}});
  const ReebMatch m = reeb_match(a, b);
  EXPECT_NEAR(m.similarity_ab, (1 + 0.85) / 2, 1e-12);
  EXPECT_NEAR(m.similarity_ba, (1 + 0.85) / 2, 1e-12);
  EXPECT_NEAR(m.distance, 1 - (1 + 0.85) / 2, 1e-12);
  ASSERT_EQ(m.pairs.size(), 3u);
  EXPECT_EQ(m.pairs[0].level, 0u);
  // w = 1: areas only; w = 0: lengths only (equal here, so identical graphs as far as w = 0 sees).
  EXPECT_NEAR(reeb_distance(a, b, {1.0}), 1 - (1 + 0.3 + 0.4) / 2, 1e-12);
  EXPECT_NEAR(reeb_distance(a, b, {0.0}), 0.0, 1e-12);
}

TEST(ReebDistance, unmatched_branches_and_the_mu_range_rule_lower_the_similarity) {
  // a: one node in interval 0 that forks into two in interval 1. b: a chain. At level 1 b's one
  // interval-1 node can take only one of a's two branches (the mu-range rule keeps interval-0
  // nodes apart from interval-1 ones).
  const ReebGraph a = hand_made({{0, 0.5}, {1, 0.3}, {1, 0.2}}, {{0, 1}, {0, 2}});
  const ReebGraph b = hand_made({{0, 0.5}, {1, 0.5}}, {{0, 1}});
  const ReebMatch m = reeb_match(a, b);
  // a-led: 0.5 (0.5 + 0.5) for interval 0, interval 1: the larger branch first, 0.5 (0.3 + length)
  // with lengths 1/3 (a, three equal extents) against 1/2 (b): min 1/3.
  const double level1 = 0.5 * (0.5 + 1.0 / 3) + 0.5 * (0.3 + 1.0 / 3);
  EXPECT_NEAR(m.similarity_ab, (1 + level1) / 2, 1e-12);
  EXPECT_GT(m.distance, 0.1);
  EXPECT_EQ(m.pairs.size(), 3u);  // the root, interval 0 and the larger branch
}

TEST(ReebDistance, consistency_keeps_matched_nodes_joined_alike) {
  // a: chain 0-1 in intervals 0, 1 plus a separate component at interval 1; b the same, but
  // its big interval-1 node is the separate one. The greedy order takes a's interval-0 node
  // first; its partner is b's interval-0 node. a's interval-1 node joined to it cannot take b's
  // separate node (its matched neighbour's partner is not that node's neighbour), only the joined one.
  const ReebGraph a = hand_made({{0, 0.4}, {1, 0.35}, {1, 0.25}}, {{0, 1}});
  const ReebGraph b = hand_made({{0, 0.4}, {1, 0.25}, {1, 0.35}}, {{0, 1}});
  const ReebMatch m = reeb_match(a, b);
  // Level 0 has two nodes per graph (the chain and the separate one): matched by size.
  for (const ReebNodePair& p : m.pairs) {
    if (p.level != 1) continue;
    const bool a_joined =
        !a.levels[1].edges.empty() && (a.levels[1].edges[0].first == p.a || a.levels[1].edges[0].second == p.a);
    const bool b_joined = (b.levels[1].edges[0].first == p.b || b.levels[1].edges[0].second == p.b);
    EXPECT_EQ(a_joined, b_joined) << "pair " << p.a << " - " << p.b;
  }
}

TEST(ReebDistance, is_symmetric_bounded_and_zero_for_identical_signatures) {
  std::vector<Signature> s;
  for (CreatureClass c : {CreatureClass::kBiped, CreatureClass::kQuadruped, CreatureClass::kHand,
                          CreatureClass::kOctopus, CreatureClass::kTable})
    s.push_back(describe_mesh(creature(c, 3), mrg_options()));
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(signature_distance(s[i], s[i]), 0.0);
    for (size_t j = 0; j < s.size(); ++j) {
      const double d = signature_distance(s[i], s[j]);
      EXPECT_EQ(d, signature_distance(s[j], s[i]));
      EXPECT_GE(d, 0.0);
      EXPECT_LE(d, 1.0);
      if (i != j) {
        EXPECT_GT(d, 0.0);
      }
    }
  }
}

TEST(ReebDistance, same_creature_in_other_poses_is_closer_than_other_creatures) {
  // Two poses each of four classes (deformable retrieval: near-isometric poses).
  const CreatureClass classes[] = {CreatureClass::kBiped, CreatureClass::kHand, CreatureClass::kOctopus,
                                   CreatureClass::kTable};
  std::vector<Signature> s;
  for (CreatureClass c : classes)
    for (uint64_t seed : {1, 2}) s.push_back(describe_mesh(creature(c, seed, 48), mrg_options()));
  int right = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    size_t best = i;
    double best_d = HUGE_VAL;
    for (size_t j = 0; j < s.size(); ++j)
      if (j != i && signature_distance(s[i], s[j]) < best_d) best = j, best_d = signature_distance(s[i], s[j]);
    std::printf("  %zu: nearest %zu at %.4f\n", i, best, best_d);
    if (best / 2 == i / 2) ++right;
  }
  EXPECT_GE(right, 6);  // of 8
}

TEST(ReebDistance, description_is_deterministic_to_the_byte) {
  const SurfaceMesh m = creature(CreatureClass::kQuadruped, 5);
  EXPECT_EQ(serialize_signature(describe_mesh(m, mrg_options())), serialize_signature(describe_mesh(m, mrg_options())));
}

TEST(ReebDistance, real_meshes_moved_scaled_and_retessellated_stay_closer_than_other_classes) {
  const auto cases = testing::invariance_cases(mrg_options());
  if (cases.empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  ASSERT_EQ(cases.size(), testing::invariance_models().size());
  for (const auto& c : cases) {
    std::printf("  %-8s %zu finest nodes; moved+scaled %.4f, subdivided %.4f, nearest other class %.4f\n",
                c.label.c_str(), c.original.as<MrgSignature>().reeb.levels.back().nodes.size(), c.moved_distance,
                c.subdivided_distance, c.nearest_other);
    EXPECT_LT(c.moved_distance, 1e-3);
    EXPECT_LT(c.subdivided_distance, 0.5 * c.nearest_other);
  }
}

TEST(ReebDistance, saved_form_round_trips_and_rejects_corruption) {
  const Signature s = describe_mesh(creature(CreatureClass::kHand, 1), mrg_options());
  const ReebGraph& reeb = s.as<MrgSignature>().reeb;
  const ReebLevel& finest = reeb.levels.back();
  const std::string bytes = serialize_signature(s);
  EXPECT_EQ(bytes.size(), 24 + 4 + 32 * finest.nodes.size() + 8 * finest.edges.size() + 4);
  EXPECT_EQ(static_cast<uint8_t>(bytes[8]), 5u);
  const Signature back = deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  ASSERT_EQ(back.kind(), SignatureKind::kReeb);
  const ReebGraph& back_reeb = back.as<MrgSignature>().reeb;
  ASSERT_EQ(back_reeb.levels.size(), reeb.levels.size());
  for (size_t r = 0; r < reeb.levels.size(); ++r) {
    ASSERT_EQ(back_reeb.levels[r].nodes.size(), reeb.levels[r].nodes.size());
    EXPECT_EQ(back_reeb.levels[r].edges, reeb.levels[r].edges);
    for (size_t i = 0; i < reeb.levels[r].nodes.size(); ++i) {
      const ReebNode &x = back_reeb.levels[r].nodes[i], &y = reeb.levels[r].nodes[i];
      EXPECT_EQ(x.interval, y.interval);
      EXPECT_EQ(x.parent, y.parent);
      EXPECT_EQ(x.area, y.area);
      EXPECT_EQ(x.length, y.length);
      EXPECT_EQ(x.position, y.position);
    }
  }
  EXPECT_EQ(serialize_signature(back), bytes);
  EXPECT_EQ(signature_distance(back, s), 0.0);
  Signature again = s;
  quantize_signature(again);
  EXPECT_EQ(serialize_signature(again), bytes);  // idempotent

  auto load = [](const std::string& b) {
    return code_of([&] { deserialize_signature(reinterpret_cast<const uint8_t*>(b.data()), b.size()); });
  };
  // Rewrites the checksum so that the value checks are what rejects a change.
  auto resealed = [](std::string b) {
    const uint32_t crc = crc32c(reinterpret_cast<const uint8_t*>(b.data()), b.size() - 4);
    for (int i = 0; i < 4; ++i) b[b.size() - 4 + i] = static_cast<char>((crc >> (8 * i)) & 0xff);
    return b;
  };
  std::string flipped = bytes;
  flipped[40] ^= 0x01;
  EXPECT_EQ(load(flipped), ErrorCode::kCorruptData);
  EXPECT_EQ(load(bytes.substr(0, bytes.size() - 1)), ErrorCode::kTruncated);
  EXPECT_EQ(load(bytes.substr(0, 26)), ErrorCode::kTruncated);
  std::string bad = bytes;
  bad[28] = 64;  // the first node's interval, at R = 6
  EXPECT_EQ(load(resealed(bad)), ErrorCode::kMalformed);
  bad = bytes;
  bad[12] = 0;  // resolution 0
  EXPECT_EQ(load(resealed(bad)), ErrorCode::kMalformed);
  bad = bytes;
  bad[12] = 11;
  EXPECT_EQ(load(resealed(bad)), ErrorCode::kMalformed);
  bad = bytes;
  const double big = 0.75;  // the first node's area: the shares no longer sum to 1
  std::memcpy(&bad[32], &big, 8);
  EXPECT_EQ(load(resealed(bad)), ErrorCode::kMalformed);
  bad = bytes;
  const size_t first_edge = 28 + 32 * finest.nodes.size();
  bad[first_edge] = bad[first_edge + 1] = bad[first_edge + 2] = bad[first_edge + 3] = '\xff';
  EXPECT_EQ(load(resealed(bad)), ErrorCode::kMalformed);
  bad = bytes;
  bad[24] = bad[25] = '\xff';  // edge count beyond the bytes present
  EXPECT_EQ(load(resealed(bad)), ErrorCode::kTruncated);
  bad[26] = bad[27] = '\xff';  // beyond any graph's
  EXPECT_EQ(load(resealed(bad)), ErrorCode::kLimitExceeded);
  bad = bytes;
  bad[16] = bad[17] = bad[18] = bad[19] = 0;  // no nodes
  EXPECT_EQ(load(resealed(bad)), ErrorCode::kMalformed);
  // Out of canonical order (what would not re-serialise to the same bytes): two nodes swapped,
  // an edge reversed.
  bad = bytes;
  std::swap_ranges(bad.begin() + 28, bad.begin() + 60, bad.begin() + 60);
  EXPECT_EQ(load(resealed(bad)), ErrorCode::kMalformed);
  bad = bytes;
  std::swap_ranges(bad.begin() + first_edge, bad.begin() + first_edge + 4, bad.begin() + first_edge + 4);
  EXPECT_EQ(load(resealed(bad)), ErrorCode::kMalformed);
  bad = bytes;
  bad[20] = 1;  // flags
  EXPECT_EQ(load(resealed(bad)), ErrorCode::kMalformed);
}

TEST(ReebDistance, rejects_bad_input_and_mixed_kinds) {
  SurfaceMesh empty;
  EXPECT_EQ(code_of([&] { mrg_signature(empty); }), ErrorCode::kEmptyMesh);
  const SurfaceMesh flat = SurfaceMesh::from_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, {{0, 1, 2}});
  EXPECT_EQ(code_of([&] { mrg_signature(flat); }), ErrorCode::kEmptyMesh);
  const SurfaceMesh sphere = testing::make_mesh(icosphere(2));
  MrgFeatureOptions fo;
  fo.integral.base_vertices = 0;
  EXPECT_EQ(code_of([&] { mrg_signature(sphere, fo); }), ErrorCode::kInvalidArgument);
  fo = {};
  fo.graph.resolution = 0;
  EXPECT_EQ(code_of([&] { mrg_signature(sphere, fo); }), ErrorCode::kInvalidArgument);
  // A tiny mesh (one tetrahedron) still gives a graph, and matches itself.
  const Signature tiny = describe_mesh(testing::make_mesh(tetrahedron()), mrg_options());
  EXPECT_EQ(signature_distance(tiny, tiny), 0.0);

  const Signature s = describe_mesh(sphere, mrg_options());
  DescribeOptions coarse = mrg_options();
  coarse.mrg.graph.resolution = 4;
  const Signature c = describe_mesh(sphere, coarse);
  EXPECT_EQ(c.as<MrgSignature>().reeb.levels.size(), 5u);
  EXPECT_EQ(code_of([&] { signature_distance(s, c); }), ErrorCode::kInvalidArgument);
  const Signature bdla = describe_mesh(sphere);
  EXPECT_EQ(code_of([&] { signature_distance(s, bdla); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { signature_match(bdla, s); }), ErrorCode::kInvalidArgument);
  const ReebGraph& reeb = s.as<MrgSignature>().reeb;
  EXPECT_EQ(code_of([&] { reeb_distance(reeb, ReebGraph{}); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { reeb_distance(reeb, reeb, {1.5}); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { reeb_distance(reeb, reeb, {std::nan("")}); }), ErrorCode::kInvalidArgument);
}

TEST(ReebDistance, describe_can_be_cancelled_within_the_geodesic_stage) {
  const SurfaceMesh m = creature(CreatureClass::kOctopus, 1);
  DescribeOptions o = mrg_options();
  int reports = 0;
  o.progress = [&](double, const char* stage) {
    if (std::string(stage) == "mrg") ++reports;
    return reports < 5;  // the stage start, then three of the per-base reports
  };
  EXPECT_EQ(code_of([&] { describe_mesh(m, o); }), ErrorCode::kCancelled);
  EXPECT_EQ(reports, 5);
  // Watched to the end, the signature is the unwatched one.
  o.progress = [](double, const char*) { return true; };
  EXPECT_EQ(serialize_signature(describe_mesh(m, o)), serialize_signature(describe_mesh(m, mrg_options())));
  // The limits apply to the kind's estimate.
  DescribeOptions limited = mrg_options();
  limited.max_memory_bytes = describe_memory_estimate(m, limited) - 1;
  EXPECT_EQ(code_of([&] { describe_mesh(m, limited); }), ErrorCode::kLimitExceeded);
}

TEST(ReebDistance, match_lists_finest_pairs_whose_masses_make_the_similarity) {
  const Signature a = describe_mesh(creature(CreatureClass::kBiped, 1), mrg_options());
  const Signature b = describe_mesh(creature(CreatureClass::kBiped, 2), mrg_options());
  const ReebGraph &ra = a.as<MrgSignature>().reeb, &rb = b.as<MrgSignature>().reeb;
  const SignatureMatch m = signature_match(a, b);
  const ReebMatch r = reeb_match(ra, rb);
  EXPECT_EQ(m.distance, signature_distance(a, b));
  ASSERT_FALSE(m.flow.empty());
  double finest = 0;
  for (const ReebNodePair& p : r.pairs)
    if (p.level == ra.resolution) finest += p.similarity / (ra.resolution + 1);
  double mass = 0;
  for (size_t k = 0; k < m.flow.size(); ++k) {
    EXPECT_LT(m.flow[k].from, ra.levels.back().nodes.size());
    EXPECT_LT(m.flow[k].to, rb.levels.back().nodes.size());
    EXPECT_EQ(ra.levels.back().nodes[m.flow[k].from].interval, rb.levels.back().nodes[m.flow[k].to].interval);
    if (k > 0) {
      EXPECT_GE(m.flow[k - 1].mass, m.flow[k].mass);
    }
    mass += m.flow[k].mass;
  }
  EXPECT_NEAR(mass, finest, 1e-12);
}

using testing::CDescribe;
using testing::refusal;

// check_mrg_feature_options holds the bounds for C++ callers and for the C ABI's fields (mrg_* and
// tm_mrg_describe_options): at each bound both take the value just inside and refuse the one just
// outside, with the same message but for the field's name.
TEST(ReebDistance, cpp_and_c_abi_refuse_the_same_options_at_each_bound) {
  struct Case {
    uint32_t resolution;
    uint32_t bases;
    const char* refused;  // the message after the field's prefix, "" when taken
  };
  const char* resolution = "resolution must be in [1, 10]";
  const char* bases = "base_vertices must be in [1, 65536]";
  const std::vector<Case> cases = {
      {1, 128, ""}, {kMaxReebResolution, 128, ""}, {0, 128, resolution}, {kMaxReebResolution + 1, 128, resolution},
      {6, 1, ""},   {6, kMaxMrgBaseVertices, ""},  {6, 0, bases},        {6, kMaxMrgBaseVertices + 1, bases},
  };
  const SurfaceMesh sphere = testing::make_mesh(icosphere(1));
  const CDescribe c;
  for (const Case& k : cases) {
    SCOPED_TRACE("resolution " + std::to_string(k.resolution) + ", " + std::to_string(k.bases) + " bases");
    const std::string refused = k.refused;
    const auto named = [&](const std::string& prefix) { return refused.empty() ? "" : prefix + refused; };
    MrgFeatureOptions o;
    o.graph.resolution = k.resolution;
    o.integral.base_vertices = k.bases;
    EXPECT_EQ(refusal([&] { check_mrg_feature_options(o); }), named("mrg: "));
    if (!refused.empty()) {
      EXPECT_EQ(refusal([&] { mrg_signature(sphere, o); }), named("mrg: "));
    }

    tm_mrg_describe_options l;
    tm_mrg_describe_options_init(&l, sizeof l);
    l.resolution = k.resolution;
    l.base_vertices = k.bases;
    tm_describe_options d;
    tm_describe_options_init(&d, sizeof d);
    d.kind = TM_SIGNATURE_MRG;
    d.next = &l;
    EXPECT_EQ(c.refusal(d), named("tm_mrg_describe_options."));
    d.next = nullptr;
    d.mrg_resolution = k.resolution;
    d.mrg_base_vertices = k.bases;
    EXPECT_EQ(c.refusal(d), named("mrg_"));
  }
}

TEST(ReebDistance, kind_through_the_c_abi) {
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
  tm_creature_options co = testing::c_creature_options(TM_CREATURE_HAND);
  tm_mesh* mesh = nullptr;
  ASSERT_EQ(tm_mesh_create_creature(ctx, &co, nullptr, &mesh), TM_OK) << tm_context_last_error(ctx);
  tm_describe_options o;
  tm_describe_options_init(&o, sizeof o);
  EXPECT_EQ(o.mrg_resolution, 6u);
  EXPECT_EQ(o.mrg_base_vertices, 128u);
  o.kind = TM_SIGNATURE_MRG;
  tm_signature* sig = nullptr;
  ASSERT_EQ(tm_signature_compute(ctx, mesh, &o, &sig), TM_OK) << tm_context_last_error(ctx);
  tm_signature_kind k = 0;
  ASSERT_EQ(tm_signature_get_kind(ctx, sig, &k), TM_OK);
  EXPECT_EQ(k, TM_SIGNATURE_MRG);
  double d = -1;
  EXPECT_EQ(tm_signature_distance(ctx, sig, sig, nullptr, &d), TM_OK);
  EXPECT_EQ(d, 0.0);
  size_t size = 0;
  ASSERT_EQ(tm_signature_serialize(ctx, sig, nullptr, 0, &size), TM_OK);
  std::vector<uint8_t> buf(size);
  ASSERT_EQ(tm_signature_serialize(ctx, sig, buf.data(), buf.size(), &size), TM_OK);
  tm_signature* back = nullptr;
  ASSERT_EQ(tm_signature_deserialize(ctx, buf.data(), buf.size(), &back), TM_OK) << tm_context_last_error(ctx);
  EXPECT_EQ(tm_signature_distance(ctx, sig, back, nullptr, &d), TM_OK);
  EXPECT_EQ(d, 0.0);
  // Features: the finest nodes, weights summing to 1, regions = intervals in order.
  size_t n = 0;
  ASSERT_EQ(tm_signature_feature_count(ctx, sig, &n), TM_OK);
  ASSERT_GE(n, 64u);
  std::vector<tm_feature> f(n);
  EXPECT_EQ(tm_signature_get_features(ctx, sig, f.data(), n - 1), TM_ERROR_BUFFER_TOO_SMALL);
  ASSERT_EQ(tm_signature_get_features(ctx, sig, f.data(), n), TM_OK);
  double total = 0;
  for (size_t i = 0; i < n; ++i) {
    total += f[i].weight;
    EXPECT_EQ(f[i].vertex, UINT32_MAX);
    if (i > 0) {
      EXPECT_GE(f[i].region, f[i - 1].region);
    }
    EXPECT_LT(f[i].region, 64u);
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  size_t count = 0;
  EXPECT_EQ(tm_signature_match(ctx, sig, back, nullptr, nullptr, 0, &count, &d), TM_OK);
  EXPECT_EQ(count, n);  // every finest node matches itself
  // Options: weight and resolution ranges.
  tm_distance_options dopt;
  tm_distance_options_init(&dopt, sizeof dopt);
  EXPECT_EQ(dopt.mrg_weight, 0.5);
  dopt.mrg_weight = 1.5;
  EXPECT_EQ(tm_signature_distance(ctx, sig, sig, &dopt, &d), TM_ERROR_INVALID_ARGUMENT);
  o.mrg_resolution = 11;
  tm_signature* none = nullptr;
  EXPECT_EQ(tm_signature_compute(ctx, mesh, &o, &none), TM_ERROR_INVALID_ARGUMENT);
  o.mrg_resolution = 6;
  o.mrg_base_vertices = 0;
  EXPECT_EQ(tm_signature_compute(ctx, mesh, &o, &none), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(none, nullptr);
  tm_signature_destroy(back);
  tm_signature_destroy(sig);
  tm_mesh_destroy(mesh);
  tm_context_destroy(ctx);
}

}  // namespace
}  // namespace topomatch
