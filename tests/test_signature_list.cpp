// The index over the kinds kept as whole signatures (index/signature_list.h, IndexStorage::
// kSignatures): TreeSha trees of real meshes (tosca5k every 3rd, SHREC 2007 watertight every 25th,
// the 43 trees whose triangle inequality test_graph_kernel.cpp checks) and of generated creatures,
// with copies whose basin areas are perturbed. The store keeps rounded copies and measures with the
// kind's distance; knn and range answers equal a brute-force scan's and signature_distance; adds,
// batches, removals and rebuilds keep them so; a failing batch changes nothing; verify catches a
// forged tree; the saved form (format version 4) round-trips and refuses every corruption and
// truncation; and the tree prunes.
#include "core/checksum.h"
#include "core/error.h"
#include "index/index_io.h"
#include "index/signature_index.h"
#include "index/signature_list.h"
#include "kinds/describe.h"
#include "kinds/kind_table.h"
#include "kinds/signature_distance.h"
#include "kinds/signature_io.h"
#include "mesh/repair.h"
#include "signature/tree_sha.h"
#include "support/error_code.h"
#include "support/index_hits.h"
#include "support/missing.h"
#include "support/real_signatures.h"
#include "synth/articulated.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace topomatch {
namespace {

using testing::code_of;
using testing::expect_same;

const std::vector<Signature>& real_trees() {
  static const std::vector<Signature> trees = [] {
    std::vector<Signature> out;
    for (auto& s : testing::real_signatures("tosca5k", 3, SignatureKind::kTreeSha))
      out.push_back(std::move(s.signature));
    if (out.empty()) return out;
    for (auto& s : testing::real_signatures("shrec07-watertight", 25, SignatureKind::kTreeSha))
      out.push_back(std::move(s.signature));
    return out;
  }();
  return trees;
}

Signature creature_tree(CreatureClass c, uint64_t seed) {
  CreatureOptions o;
  o.creature = c;
  o.seed = seed;
  o.resolution = 48;
  DescribeOptions d;
  d.kind = SignatureKind::kTreeSha;
  return describe_mesh(repair_mesh(make_creature(o)).mesh, d);
}

// Every basin's area share scaled by 1 + noise of `sigma` (within [0, 1]), then rounded as a
// described tree is; the tree's shape (degrees, levels) is kept.
Signature jitter_tree(const Signature& s, double sigma, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  Signature out = s;
  std::vector<TreeShaNode>& nodes = out.as<TreeShaSignature>().nodes;
  for (size_t i = 1; i < nodes.size(); ++i) nodes[i].area = std::clamp(nodes[i].area * (1 + noise(rng)), 0.0, 1.0);
  quantize_signature(out);
  return out;
}

// The real trees, then perturbed copies of them.
std::vector<Signature> library(const std::vector<Signature>& trees, size_t n, double sigma, uint64_t seed = 0) {
  std::vector<Signature> lib;
  for (size_t i = 0; i < n; ++i)
    lib.push_back(i < trees.size() ? trees[i] : jitter_tree(trees[i % trees.size()], sigma, seed * 100000 + i));
  return lib;
}

IndexOptions treesha_options(uint32_t threads = 0) {
  IndexOptions o;
  o.kind = SignatureKind::kTreeSha;
  o.num_threads = threads;
  return o;
}

// Ids 5, 8, 11, ... for the entries of lib.
SignatureIndex build(const std::vector<Signature>& lib, uint32_t threads = 0) {
  SignatureIndex index(treesha_options(threads));
  std::vector<uint64_t> ids;
  std::vector<const Signature*> ptrs;
  for (size_t i = 0; i < lib.size(); ++i) ids.push_back(5 + 3 * i), ptrs.push_back(&lib[i]);
  EXPECT_TRUE(index.add_batch(ids, ptrs));
  return index;
}

// knn for every k and range at a few radii equal the brute-force scan, ids and distances.
void expect_exact(const SignatureIndex& index, const Signature& query) {
  for (size_t k : {1, 3, 10, 25}) expect_same(index.knn(query, k), index.brute_force_knn(query, k));
  const auto ten = index.knn(query, 10);
  for (double radius : {0.0, 0.05, 0.2, 0.5})
    expect_same(index.range(query, radius), index.brute_force_range(query, radius));
  if (!ten.empty())
    expect_same(index.range(query, ten.back().distance), index.brute_force_range(query, ten.back().distance));
}

// A well-formed tree with `times` times that no mesh gave: a root and `n` maxima, each below an
// earlier node's level.
Signature made_up_tree(uint32_t times, size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  TreeShaSignature t;
  for (uint32_t j = 0; j < times; ++j) t.times.push_back(0.01 * (j + 1));
  TreeShaNode root;
  root.level = times;
  root.area = 1;
  t.nodes.push_back(root);
  for (size_t i = 1; i <= n; ++i) {
    uint32_t parent = 0;
    do parent = static_cast<uint32_t>(rng() % t.nodes.size());
    while (t.nodes[parent].level == 0);
    TreeShaNode node;
    node.parent = parent;
    node.level = static_cast<uint32_t>(rng() % t.nodes[parent].level);
    node.vertex = static_cast<uint32_t>(i);
    node.area = static_cast<float>(static_cast<double>(rng() % 1000) / 1000.0);
    node.persistence = 0.5;
    t.nodes.push_back(node);
  }
  return Signature(std::move(t));
}

TEST(SignatureList, keeps_rounded_copies_and_measures_with_the_kinds_distance) {
  const std::vector<Signature> trees = {creature_tree(CreatureClass::kBiped, 1), creature_tree(CreatureClass::kHand, 2),
                                        creature_tree(CreatureClass::kOctopus, 3)};
  EXPECT_TRUE(signature_list_kind(SignatureKind::kTreeSha));
  for (SignatureKind k :
       {SignatureKind::kBdla, SignatureKind::kHeat, SignatureKind::kD2, SignatureKind::kFused, SignatureKind::kMlsd})
    EXPECT_FALSE(signature_list_kind(k));
  EXPECT_EQ(code_of([] { SignatureList list(SignatureKind::kHeat, {}); }), ErrorCode::kInvalidArgument);
  SignatureList list(SignatureKind::kTreeSha, {});
  size_t total = 0;
  for (const Signature& t : trees) {
    const uint32_t slot = list.add(t);
    EXPECT_EQ(slot, list.size() - 1);
    EXPECT_EQ(list.saved_bytes(static_cast<uint32_t>(list.size() - 1)), serialized_signature_size(t));
    total += serialized_signature_size(t);
  }
  EXPECT_EQ(list.total_saved_bytes(), total);
  EmdSolver solver;
  for (uint32_t a = 0; a < trees.size(); ++a) {
    EXPECT_EQ(serialize_signature(list.signature(a)), serialize_signature(trees[a]));
    for (uint32_t b = 0; b < trees.size(); ++b) {
      // Bit for bit signature_distance, between entries and from a query.
      EXPECT_EQ(list.distance(a, b, solver), signature_distance(trees[a], trees[b]));
      EXPECT_EQ(list.distance(trees[a], b, solver), signature_distance(trees[a], trees[b]));
    }
  }
  EXPECT_GT(list.distance(0, 1, solver), 0.0);
  // Refused, and nothing changed: another kind, a malformed tree.
  EXPECT_EQ(code_of([&] { list.add(Signature(HeatSignature{})); }), ErrorCode::kInvalidArgument);
  Signature malformed = trees[0];
  malformed.as<TreeShaSignature>().nodes[1].parent = 1;
  EXPECT_EQ(code_of([&] { list.add(malformed); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(list.size(), trees.size());
  EXPECT_EQ(list.total_saved_bytes(), total);
  // A tree that is not rounded is kept as its saved form holds it.
  Signature unrounded = trees[1];
  unrounded.as<TreeShaSignature>().nodes[1].area = 0.1234567891234;
  const uint32_t slot = list.add(unrounded);
  EXPECT_EQ(list.signature(slot).as<TreeShaSignature>().nodes[1].area, static_cast<double>(0.1234567891234f));
  // compacted keeps the listed slots in their order; truncate drops the tail; add_staged moves.
  SignatureList picked = list.compacted({2, 0});
  ASSERT_EQ(picked.size(), 2u);
  EXPECT_EQ(picked.distance(0, 1, solver), signature_distance(trees[2], trees[0]));
  EXPECT_EQ(picked.total_saved_bytes(), list.saved_bytes(2) + list.saved_bytes(0));
  list.truncate(trees.size());
  EXPECT_EQ(list.size(), trees.size());
  EXPECT_EQ(list.total_saved_bytes(), total);
  EXPECT_EQ(list.add_staged(picked, 1), trees.size());
  EXPECT_EQ(list.distance(trees[0], static_cast<uint32_t>(trees.size()), solver), 0.0);
  EXPECT_EQ(list.total_saved_bytes(), total + serialized_signature_size(trees[0]));
}

TEST(SignatureListIndex, treesha_is_indexed_exactly_and_the_refusal_names_every_indexable_kind) {
  EXPECT_EQ(kind_entry(SignatureKind::kTreeSha).index, IndexStorage::kSignatures);
  EXPECT_TRUE(index_kind_supported(SignatureKind::kTreeSha));
  const SignatureIndex index(treesha_options());
  EXPECT_TRUE(index.exact());
  ASSERT_NE(index.signature_list(), nullptr);
  EXPECT_EQ(index.vectors(), nullptr);
  std::string why;
  EXPECT_FALSE(index_kind_supported(SignatureKind::kMlsd, &why));
  EXPECT_NE(why.find("not a metric"), std::string::npos) << why;
  EXPECT_NE(why.find("index the BDLA, D2, heat or TreeSha kind (or fused, served by filter-and-refine)"),
            std::string::npos)
      << why;
}

TEST(SignatureListIndex, knn_and_range_equal_brute_force_on_real_trees) {
  const auto& real = real_trees();
  if (real.empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  const auto lib = library(real, 300, 0.05);
  const SignatureIndex index = build(lib);
  EXPECT_EQ(index.size(), lib.size());
  for (size_t q = 0; q < 30; ++q) {
    // The real trees themselves (at distance 0 from an entry) and perturbed copies no entry is.
    const Signature query = q < 10 ? real[q * 4] : jitter_tree(real[q % real.size()], 0.08, 7000 + q);
    expect_exact(index, query);
    const auto hits = index.knn(query, 5);
    ASSERT_EQ(hits.size(), 5u);
    for (const IndexHit& h : hits) EXPECT_EQ(h.distance, signature_distance(query, lib[(h.id - 5) / 3]));
    if (q < 10) {
      EXPECT_EQ(hits[0].distance, 0.0);
    }
  }
}

TEST(SignatureListIndex, knn_and_range_equal_brute_force_on_generated_creatures) {
  std::vector<Signature> trees, queries;
  for (int c = 0; c < kCreatureClassCount; ++c) {
    for (uint64_t seed = 1; seed <= 3; ++seed) trees.push_back(creature_tree(static_cast<CreatureClass>(c), seed));
    queries.push_back(creature_tree(static_cast<CreatureClass>(c), 9));  // a pose the index does not hold
  }
  const auto lib = library(trees, 160, 0.05, 1);
  const SignatureIndex index = build(lib);
  for (const Signature& q : queries) expect_exact(index, q);
  for (size_t q = 0; q < trees.size(); ++q) expect_exact(index, jitter_tree(trees[q], 0.1, 900 + q));
}

TEST(SignatureListIndex, adds_batches_removals_and_rebuilds_stay_exact) {
  const auto& real = real_trees();
  if (real.empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  const auto lib = library(real, 400, 0.05, 2);
  std::vector<Signature> queries;
  for (size_t q = 0; q < 8; ++q) queries.push_back(jitter_tree(real[q * 5], 0.08, 31 + q));
  SignatureIndex index(treesha_options());
  std::vector<uint64_t> ids;
  std::vector<const Signature*> ptrs;
  for (size_t i = 0; i < 150; ++i) ids.push_back(i), ptrs.push_back(&lib[i]);
  ASSERT_TRUE(index.add_batch(ids, ptrs));
  for (const Signature& q : queries) expect_exact(index, q);
  for (size_t i = 150; i < 300; ++i) index.add(i, lib[i]);  // into the built tree, with automatic rebuilds
  EXPECT_EQ(index.size(), 300u);
  for (const Signature& q : queries) expect_exact(index, q);
  ids.clear(), ptrs.clear();
  for (size_t i = 300; i < lib.size(); ++i) ids.push_back(i), ptrs.push_back(&lib[i]);
  ASSERT_TRUE(index.add_batch(ids, ptrs));  // a batch into a non-empty index
  for (const Signature& q : queries) expect_exact(index, q);
  for (size_t i = 0; i < lib.size(); i += 3) EXPECT_TRUE(index.remove(i));
  EXPECT_FALSE(index.contains(3));
  for (const Signature& q : queries) {
    expect_exact(index, q);
    for (const IndexHit& h : index.knn(q, 10)) EXPECT_NE(h.id % 3, 0u);
  }
  index.rebuild();
  EXPECT_EQ(index.size(), lib.size() - (lib.size() + 2) / 3);
  for (const Signature& q : queries) expect_exact(index, q);
  index.add(3, lib[3]);  // a removed id comes back
  EXPECT_EQ(index.knn(lib[3], 1)[0].id, 3u);
  EXPECT_EQ(index.knn(lib[3], 1)[0].distance, 0.0);
  index.verify();
  // Threaded and single-threaded builds answer the same.
  const std::vector<Signature> some(lib.begin(), lib.begin() + 200);
  const SignatureIndex one = build(some, 0), three = build(some, 3);
  for (const Signature& q : queries) expect_same(one.knn(q, 10), three.knn(q, 10));
}

TEST(SignatureListIndex, a_failing_add_or_batch_leaves_the_index_unchanged) {
  const auto& real = real_trees();
  if (real.empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  const auto lib = library(real, 200, 0.05, 3);
  SignatureIndex index(treesha_options());
  for (size_t i = 0; i < 60; ++i) index.add(i, lib[i]);
  index.set_label(7, "meshes/cat7.off");
  const std::string before = index.serialize();
  const Signature query = jitter_tree(real[3], 0.08, 5);
  const auto answer = index.knn(query, 10);
  std::vector<uint64_t> ids;
  std::vector<const Signature*> ptrs;
  for (size_t i = 60; i < lib.size(); ++i) ids.push_back(i), ptrs.push_back(&lib[i]);
  const auto unchanged = [&](const char* what) {
    SCOPED_TRACE(what);
    EXPECT_TRUE(index.serialize() == before);
    EXPECT_EQ(index.size(), 60u);
    EXPECT_FALSE(index.contains(100));
    expect_same(index.knn(query, 10), answer);
  };
  // A heat signature in the batch, a malformed tree, a repeated id: refused before anything changes.
  HeatSignature heat;
  heat.times = {0.01, 0.1};
  heat.quantiles = {-1.0, -0.5, -2.0, -1.5};
  const Signature other(std::move(heat));
  std::vector<const Signature*> bad = ptrs;
  bad[70] = &other;
  EXPECT_EQ(code_of([&] { index.add_batch(ids, bad); }), ErrorCode::kInvalidArgument);
  unchanged("another kind in the batch");
  Signature malformed = lib[100];
  malformed.as<TreeShaSignature>().nodes.back().level = 99;
  bad = ptrs;
  bad[40] = &malformed;
  EXPECT_EQ(code_of([&] { index.add_batch(ids, bad); }), ErrorCode::kInvalidArgument);
  unchanged("a malformed tree in the batch");
  // A tree of another time count passes the checks, then its distance fails while the tree is built.
  const Signature five_times = made_up_tree(5, 6, 1);
  bad = ptrs;
  bad[139] = &five_times;
  EXPECT_EQ(code_of([&] { index.add_batch(ids, bad); }), ErrorCode::kInvalidArgument);
  unchanged("a tree whose distance fails");
  EXPECT_FALSE(index.add_batch(ids, ptrs, [](size_t, size_t) { return false; }));
  unchanged("a cancelled batch");
  // The same for one add; it rebuilds the tree (so the bytes may move), the answers stay.
  EXPECT_EQ(code_of([&] { index.add(1000, five_times); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(index.size(), 60u);
  EXPECT_FALSE(index.contains(1000));
  expect_same(index.knn(query, 10), answer);
  EXPECT_EQ(code_of([&] { index.add(3, lib[100]); }), ErrorCode::kInvalidArgument);  // a present id
  ASSERT_TRUE(index.add_batch(ids, ptrs));
  EXPECT_EQ(index.size(), lib.size());
  expect_exact(index, query);
}

// Where the slots start in version 4: after the 144-byte header and TreeSha's three distance
// parameters (f64).
constexpr size_t kSlots = 144 + 3 * 8;

// Node 0's ranges sit after the header, the slots and the signatures (index_io.h, version 4).
size_t nodes_offset(const std::string& bytes) {
  const auto u64 = [&](size_t at) {
    uint64_t v = 0;
    for (int b = 7; b >= 0; --b) v = v << 8 | static_cast<uint8_t>(bytes[at + b]);
    return v;
  };
  return kSlots + 16 * u64(80) + u64(88);
}

void reseal(std::string& bytes) {
  const uint32_t crc = crc32c(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size() - 4);
  for (int b = 0; b < 4; ++b) bytes[bytes.size() - 4 + b] = static_cast<char>(crc >> (8 * b));
}

SignatureIndex load(const std::string& bytes) {
  return deserialize_index(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

TEST(SignatureListIndex, verify_passes_and_catches_a_forged_tree_with_a_valid_checksum) {
  const auto& real = real_trees();
  if (real.empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  SignatureIndex index(treesha_options(2));
  const auto lib = library(real, 200, 0.05, 4);
  for (size_t i = 0; i < lib.size(); ++i) index.add(i, lib[i]);
  index.verify();
  index.rebuild();
  index.verify();
  const std::string bytes = index.serialize();
  const size_t nodes_at = nodes_offset(bytes);
  // Node 0: its inner child's range narrowed to one value, or its outer child's range moved.
  for (size_t field : {20, 16}) {
    std::string forged = bytes;
    float lo = 0, hi = 0;
    std::memcpy(&lo, forged.data() + nodes_at + 12, 4);
    std::memcpy(&hi, forged.data() + nodes_at + 24, 4);
    if (field == 20)
      std::memcpy(forged.data() + nodes_at + 20, &lo, 4);  // hi[0] = lo[0]
    else
      std::memcpy(forged.data() + nodes_at + 16, &hi, 4);  // lo[1] = hi[1]
    reseal(forged);
    const SignatureIndex back = load(forged);  // the shape is fine
    try {
      back.verify();
      ADD_FAILURE() << "forged tree verified";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kCorruptData);
      EXPECT_NE(std::string(e.what()).find("does not match its signatures"), std::string::npos) << e.what();
    }
  }
}

TEST(SignatureListIndex, saved_form_round_trips_and_refuses_every_corruption_and_truncation) {
  const std::vector<Signature> trees = {creature_tree(CreatureClass::kQuadruped, 1),
                                        creature_tree(CreatureClass::kHand, 1),
                                        creature_tree(CreatureClass::kTable, 1)};
  const auto lib = library(trees, 120, 0.05, 5);
  SignatureIndex index = build(lib);
  index.remove(8);
  index.set_label(11, "meshes/hand1.off");
  const std::string bytes = index.serialize();
  EXPECT_EQ(bytes.size(), serialized_index_size(index));
  EXPECT_EQ(bytes[4], 4) << "format version 4";
  SignatureIndex back = load(bytes);
  EXPECT_TRUE(back.serialize() == bytes);
  EXPECT_EQ(serialized_index_size(back), bytes.size());
  EXPECT_EQ(back.kind(), SignatureKind::kTreeSha);
  EXPECT_EQ(back.size(), index.size());
  EXPECT_EQ(back.label(11), "meshes/hand1.off");
  EXPECT_FALSE(back.contains(8));
  EXPECT_EQ(back.memory().signature_bytes, index.memory().signature_bytes);
  back.verify();
  for (size_t q = 0; q < 10; ++q) {
    const Signature query = jitter_tree(trees[q % 3], 0.1, 50 + q);
    expect_same(back.knn(query, 7), index.knn(query, 7));
    expect_same(back.range(query, 0.3), index.range(query, 0.3));
  }
  back.add(8, lib[1]);  // a loaded index takes adds
  EXPECT_TRUE(back.contains(8));
  // An empty index saves and loads.
  const std::string empty = SignatureIndex(treesha_options()).serialize();
  EXPECT_EQ(load(empty).size(), 0u);

  // A small index: every truncation is kTruncated; every flipped byte is refused, and past the
  // header (only the checksum can tell) as kCorruptData.
  const std::vector<Signature> few(lib.begin(), lib.begin() + 5);
  const std::string good = build(few).serialize();
  for (size_t n = 0; n < good.size(); ++n)
    ASSERT_EQ(code_of([&] { deserialize_index(reinterpret_cast<const uint8_t*>(good.data()), n); }),
              ErrorCode::kTruncated)
        << "size " << n;
  for (size_t i = 0; i < good.size(); ++i) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ (1 << (i % 8)));
    const ErrorCode code = code_of([&] { load(bad); });
    if (i >= 144)
      EXPECT_EQ(code, ErrorCode::kCorruptData) << "byte " << i;
    else
      EXPECT_TRUE(code == ErrorCode::kMalformed || code == ErrorCode::kVersionMismatch ||
                  code == ErrorCode::kTruncated || code == ErrorCode::kCorruptData)
          << "byte " << i << ": " << static_cast<int>(code);
  }
  EXPECT_EQ(code_of([&] { load(good + "x"); }), ErrorCode::kMalformed);
  // Behind a valid checksum: a fourth distance parameter, a kernel width of 0, an entry whose own
  // checksum fails, an entry shorter than a signature, a signature of another kind.
  std::string options = good;
  options[12] = 32;
  options.insert(kSlots, 8, '\0');
  reseal(options);
  EXPECT_EQ(code_of([&] { load(options); }), ErrorCode::kCorruptData);
  std::string zero_width = good;
  for (int b = 0; b < 8; ++b) zero_width[144 + b] = 0;  // sigma_degree = 0
  reseal(zero_width);
  EXPECT_EQ(code_of([&] { load(zero_width); }), ErrorCode::kCorruptData);
  const size_t first = kSlots + 16 * few.size();  // the first entry's signature
  std::string inner = good;
  inner[first + 40] ^= 0x01;
  reseal(inner);
  EXPECT_EQ(code_of([&] { load(inner); }), ErrorCode::kCorruptData);
  std::string short_slot = good;
  for (int b = 0; b < 4; ++b) short_slot[kSlots + 8 + b] = b == 0 ? 20 : 0;  // slot 0's signature length: 20
  reseal(short_slot);
  EXPECT_EQ(code_of([&] { load(short_slot); }), ErrorCode::kCorruptData);
  try {
    load(inner);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("entry at byte " + std::to_string(first)), std::string::npos) << e.what();
  }
}

TEST(SignatureListIndex, the_tree_prunes_ten_nearest_queries) {
  const auto& real = real_trees();
  if (real.empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  const size_t n = 400, k = 10, queries = 40;
  const auto lib = library(real, n, 0.05, 6);
  const SignatureIndex index = build(lib);
  uint64_t evaluations = 0, pruned = 0;
  for (size_t q = 0; q < queries; ++q) {
    const Signature query = jitter_tree(real[q % real.size()], 0.08, 3000 + q);
    IndexQueryStats st;
    expect_same(index.knn(query, k, &st), index.brute_force_knn(query, k));
    EXPECT_EQ(st.entries, n);
    EXPECT_EQ(st.lower_bounds, 0u) << "no lower bound but the tree's";
    evaluations += st.exact_evaluations;
    pruned += st.pruned_by_tree;
  }
  const double per_query = static_cast<double>(evaluations) / queries;
  std::printf("  %zu entries, %zu-NN: %.1f exact evaluations a query (%.3f of the entries), %.1f pruned by the tree\n",
              n, k, per_query, per_query / n, static_cast<double>(pruned) / queries);
  EXPECT_LT(per_query, static_cast<double>(n));
}

}  // namespace
}  // namespace topomatch
