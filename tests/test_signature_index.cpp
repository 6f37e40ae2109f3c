// The metric index: exact answers (the same as a brute-force scan and as signature_distance), on
// real signatures and perturbed copies of them; incremental adds and removals; the saved form under
// every single-byte corruption and truncation; concurrent queries against a writer.
#include "core/checksum.h"
#include "core/error.h"
#include "index/index_io.h"
#include "index/signature_index.h"
#include "io/mesh_io.h"
#include "kinds/signature_distance.h"
#include "mesh/repair.h"
#include "kinds/describe.h"
#include "support/real_signatures.h"
#include "support/index_hits.h"
#include "support/signature_jitter.h"

#include "support/missing.h"
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <random>
#include <thread>

namespace topomatch {
namespace {

using testing::expect_same;
using testing::jitter_signature;
using testing::random_signature;

// Real TOSCA signatures: every third mesh of the set (27 of cats, centaurs, dogs, horses, ...).
const std::vector<Signature>& real_signatures() {
  static const std::vector<Signature> sigs = [] {
    std::vector<Signature> out;
    for (auto& s : testing::real_signatures("tosca5k", 3)) out.push_back(std::move(s.signature));
    return out;
  }();
  return sigs;
}

std::vector<Signature> synthetic_library(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Signature> protos;
  for (int c = 0; c < 8; ++c) protos.push_back(random_signature(rng, 6 + c));
  std::vector<Signature> out;
  for (size_t i = 0; i < n; ++i) out.push_back(jitter_signature(protos[i % protos.size()], 0.02, seed * 1000 + i));
  return out;
}

TEST(SignatureIndex, knn_and_range_equal_brute_force_on_real_signatures) {
  const auto& real = real_signatures();
  if (real.empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  std::vector<Signature> lib;
  for (size_t i = 0; i < 1000; ++i)
    lib.push_back(i < real.size() ? real[i] : jitter_signature(real[i % real.size()], 0.01, i));
  std::vector<uint64_t> ids;
  std::vector<const Signature*> ptrs;
  for (size_t i = 0; i < lib.size(); ++i) ids.push_back(1000 + 3 * i), ptrs.push_back(&lib[i]);
  SignatureIndex index;
  ASSERT_TRUE(index.add_batch(ids, ptrs));
  EXPECT_EQ(index.size(), lib.size());
  uint64_t evaluations = 0, searched = 0;
  for (int q = 0; q < 12; ++q) {
    const Signature query = jitter_signature(real[q % real.size()], 0.01, 777 + q);
    for (size_t k : {1, 5, 10}) {
      IndexQueryStats st;
      const auto hits = index.knn(query, k, &st);
      expect_same(hits, index.brute_force_knn(query, k));
      evaluations += st.exact_evaluations;
      searched += st.entries;
      // The distance the index reports is signature_distance's, bit for bit.
      const size_t entry = (hits[0].id - 1000) / 3;
      EXPECT_EQ(hits[0].distance, signature_distance(query, lib[entry]));
    }
    const auto ten = index.knn(query, 10);
    expect_same(index.range(query, ten.back().distance), index.brute_force_range(query, ten.back().distance));
  }
  // Pruning is real: well under half of the entries are solved on average.
  EXPECT_LT(static_cast<double>(evaluations), 0.5 * static_cast<double>(searched));
}

TEST(SignatureIndex, incremental_adds_and_removals_stay_exact) {
  const auto lib = synthetic_library(700, 5);
  SignatureIndex index;
  for (size_t i = 0; i < lib.size(); ++i) index.add(i, lib[i]);  // several automatic rebuilds
  EXPECT_EQ(index.size(), lib.size());
  std::mt19937_64 rng(9);
  for (size_t i = 0; i < lib.size(); i += 3) EXPECT_TRUE(index.remove(i));
  EXPECT_FALSE(index.remove(0));
  EXPECT_FALSE(index.contains(3));
  EXPECT_TRUE(index.contains(4));
  for (int q = 0; q < 20; ++q) {
    const Signature query = jitter_signature(lib[q * 11], 0.02, 4242 + q);
    const auto hits = index.knn(query, 7);
    expect_same(hits, index.brute_force_knn(query, 7));
    for (const IndexHit& h : hits) EXPECT_NE(h.id % 3, 0u);
  }
  // Re-adding a removed id is allowed.
  index.add(3, lib[3]);
  EXPECT_TRUE(index.contains(3));
  EXPECT_EQ(index.knn(lib[3], 1)[0].id, 3u);
  EXPECT_EQ(index.knn(lib[3], 1)[0].distance, 0.0);
}

TEST(SignatureIndex, threaded_and_single_threaded_builds_agree) {
  const auto lib = synthetic_library(900, 8);
  std::vector<uint64_t> ids;
  std::vector<const Signature*> ptrs;
  for (size_t i = 0; i < lib.size(); ++i) ids.push_back(i), ptrs.push_back(&lib[i]);
  IndexOptions threaded;
  threaded.num_threads = 3;
  SignatureIndex a, b(threaded);
  a.add_batch(ids, ptrs);
  b.add_batch(ids, ptrs);
  for (int q = 0; q < 10; ++q) {
    const Signature query = jitter_signature(lib[q], 0.03, q);
    expect_same(a.knn(query, 10), b.knn(query, 10));
  }
}

TEST(SignatureIndex, cancelled_batch_leaves_the_index_unchanged) {
  const auto lib = synthetic_library(400, 3);
  SignatureIndex index;
  for (size_t i = 0; i < 50; ++i) index.add(i, lib[i]);
  std::vector<uint64_t> ids;
  std::vector<const Signature*> ptrs;
  for (size_t i = 50; i < lib.size(); ++i) ids.push_back(i), ptrs.push_back(&lib[i]);
  EXPECT_FALSE(index.add_batch(ids, ptrs, [](size_t, size_t) { return false; }));
  EXPECT_EQ(index.size(), 50u);
  EXPECT_FALSE(index.contains(60));
  expect_same(index.knn(lib[70], 5), index.brute_force_knn(lib[70], 5));
  EXPECT_TRUE(index.add_batch(ids, ptrs));
  EXPECT_EQ(index.size(), lib.size());
}

TEST(SignatureIndex, rejects_bad_input) {
  SignatureIndex index;
  std::mt19937_64 rng(1);
  const Signature s = random_signature(rng, 4);
  index.add(1, s);
  auto expect_code = [](ErrorCode code, const std::function<void()>& f) {
    try {
      f();
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), code) << e.what();
    }
  };
  expect_code(ErrorCode::kInvalidArgument, [&] { index.add(1, s); });  // repeated id
  expect_code(ErrorCode::kInvalidArgument, [&] { index.add(2, Signature{}); });
  Signature unquantised = s;
  unquantised.as<BdlaSignature>().features[0].k[0] = 0.123456789;
  expect_code(ErrorCode::kInvalidArgument, [&] { index.add(3, unquantised); });
  const Signature d2(D2Signature{});
  expect_code(ErrorCode::kInvalidArgument, [&] { index.add(4, d2); });
  expect_code(ErrorCode::kInvalidArgument, [&] { index.range(s, -1.0); });
  expect_code(ErrorCode::kInvalidArgument, [&] { index.set_label(99, "x"); });
  expect_code(ErrorCode::kInvalidArgument, [&] {
    IndexOptions o;
    o.distance.bdla.w_area = 0.5;  // weights no longer sum to 1
    SignatureIndex bad(o);
  });
  EXPECT_EQ(index.size(), 1u);
  EXPECT_TRUE(SignatureIndex().knn(s, 5).empty());
  EXPECT_TRUE(index.knn(s, 0).empty());
}

TEST(SignatureIndex, saved_form_round_trips) {
  const auto lib = synthetic_library(300, 21);
  SignatureIndex index;
  for (size_t i = 0; i < lib.size(); ++i) index.add(10 * i, lib[i]);
  index.remove(20);
  index.set_label(30, "meshes/cat3.off");
  const std::string bytes = index.serialize();
  SignatureIndex back = SignatureIndex::deserialize(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  EXPECT_EQ(back.serialize(), bytes);
  EXPECT_EQ(back.size(), index.size());
  EXPECT_EQ(back.label(30), "meshes/cat3.off");
  EXPECT_FALSE(back.contains(20));
  for (int q = 0; q < 10; ++q) {
    const Signature query = jitter_signature(lib[q * 7], 0.02, q);
    expect_same(back.knn(query, 6), index.knn(query, 6));
  }
  back.add(20, lib[2]);  // a loaded index takes adds
  EXPECT_TRUE(back.contains(20));
}

TEST(SignatureIndex, every_corrupted_byte_and_truncation_is_rejected) {
  std::mt19937_64 rng(2);
  SignatureIndex index;
  for (uint64_t i = 0; i < 8; ++i) index.add(i, random_signature(rng, 2 + i % 3));
  index.remove(5);
  index.set_label(3, "x");
  const std::string good = index.serialize();
  const auto* p = reinterpret_cast<const uint8_t*>(good.data());
  size_t rejected = 0;
  for (size_t at = 0; at < good.size(); ++at) {
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ (1 << (at % 8)));
    try {
      SignatureIndex::deserialize(reinterpret_cast<const uint8_t*>(bad.data()), bad.size());
      ADD_FAILURE() << "flipped byte " << at << " accepted";
    } catch (const Error& e) {
      ++rejected;
      EXPECT_NE(e.code(), ErrorCode::kInternal);
    }
  }
  for (size_t n = 0; n < good.size(); ++n) {
    try {
      SignatureIndex::deserialize(p, n);
      ADD_FAILURE() << "truncation to " << n << " bytes accepted";
    } catch (const Error& e) {
      ++rejected;
      EXPECT_TRUE(e.code() == ErrorCode::kTruncated || e.code() == ErrorCode::kMalformed ||
                  e.code() == ErrorCode::kCorruptData)
          << n << ": " << e.what();
    }
  }
  EXPECT_EQ(rejected, 2 * good.size());
  std::string trailing = good + "x";
  EXPECT_THROW(SignatureIndex::deserialize(reinterpret_cast<const uint8_t*>(trailing.data()), trailing.size()), Error);
}

// A file whose tree ranges were altered and its checksum recomputed: the shape checks pass, the
// distance check (verify, or load with verification) does not.
TEST(SignatureIndex, verify_finds_a_forged_tree_with_a_valid_checksum) {
  const auto lib = synthetic_library(200, 31);
  IndexOptions options;
  options.num_threads = 2;
  SignatureIndex index(options);
  for (size_t i = 0; i < lib.size(); ++i) index.add(i, lib[i]);
  index.rebuild();
  index.verify();
  std::string bytes = index.serialize();
  const auto* p = reinterpret_cast<const uint8_t*>(bytes.data());
  const auto u64 = [&](size_t at) {
    uint64_t v = 0;
    for (int b = 7; b >= 0; --b) v = v << 8 | p[at + b];
    return v;
  };
  // Layout in index_io.h: slots of 16 bytes and features of 138 from offset 144, then 28-byte nodes.
  const size_t nodes_at = 144 + 16 * u64(80) + 138 * u64(88);
  ASSERT_GT(u64(96), 1u);
  float lo = 0;
  std::memcpy(&lo, bytes.data() + nodes_at + 12, 4);
  std::memcpy(bytes.data() + nodes_at + 20, &lo, 4);  // node 0: hi[0] = lo[0]
  const uint32_t crc = crc32c(p, bytes.size() - 4);
  for (int b = 0; b < 4; ++b) bytes[bytes.size() - 4 + b] = static_cast<char>(crc >> (8 * b));
  SignatureIndex forged = SignatureIndex::deserialize(p, bytes.size());
  try {
    forged.verify();
    ADD_FAILURE() << "forged tree verified";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kCorruptData);
    EXPECT_NE(std::string(e.what()).find("does not match its signatures"), std::string::npos) << e.what();
  }
}

// Eight threads query while one adds and removes. Entries 0..99 are never removed, so a query by
// one of them always finds itself first at distance 0; every answer is sorted.
TEST(SignatureIndexConcurrent, queries_run_against_a_writer) {
  const auto lib = synthetic_library(600, 17);
  SignatureIndex index;
  for (size_t i = 0; i < 300; ++i) index.add(i, lib[i]);
  std::atomic<bool> stop{false};
  std::atomic<int> failures{0}, queries{0};
  std::vector<std::thread> readers;
  for (int t = 0; t < 8; ++t)
    readers.emplace_back([&, t] {
      for (int q = 0; !stop || q < 20; ++q) {
        const size_t self = (t * 37 + q * 11) % 100;
        const auto hits = index.knn(lib[self], 5);
        if (hits.empty() || hits[0].distance != 0.0 || hits[0].id != self) ++failures;
        for (size_t i = 1; i < hits.size(); ++i)
          if (hits[i].distance < hits[i - 1].distance) ++failures;
        ++queries;
        if (q > 400) break;
      }
    });
  for (size_t i = 300; i < lib.size(); ++i) {
    index.add(i, lib[i]);
    if (i % 4 == 0) index.remove(i - 150);
  }
  stop = true;
  for (auto& r : readers) r.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_GT(queries.load(), 8 * 20 - 1);
  expect_same(index.knn(lib[5], 10), index.brute_force_knn(lib[5], 10));
}

}  // namespace
}  // namespace topomatch
