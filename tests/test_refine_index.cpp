// Filter-and-refine (index/signature_index.h): a fused index keeps an exact heat index of the
// entries' heat parts and re-ranks refine_factor x k heat candidates by the fused distance. On
// real tosca5k fused signatures and perturbed copies: every distance it returns is the fused
// distance, a factor covering the library gives exactly the brute-force answer, the default
// factor's recall is measured and printed, range queries and bad entries are refused, and the saved
// form (format version 3) round-trips and rejects every corruption.
#include "core/error.h"
#include "index/index_io.h"
#include "index/signature_index.h"
#include "kinds/fused_kind.h"
#include "kinds/signature_distance.h"
#include "support/missing.h"
#include "support/real_signatures.h"
#include "support/signature_jitter.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <set>
#include <string>
#include <vector>

namespace topomatch {
namespace {

// Features (BDLA's perturbation) and heat part (the vector kinds') moved; the strings kept.
Signature jitter_fused(const Signature& s, double sigma, uint64_t seed) {
  return testing::jitter_vector_signature(testing::jitter_signature(s, sigma, seed), sigma, seed ^ 0x9e3779b9u);
}

const std::vector<Signature>& real_fused() {
  static std::vector<Signature> out;
  if (out.empty())
    for (auto& s : testing::real_signatures("tosca5k", 2, SignatureKind::kFused)) out.push_back(std::move(s.signature));
  return out;
}

// The real signatures, then perturbed copies.
std::vector<Signature> library(size_t n, double sigma) {
  const auto& r = real_fused();
  std::vector<Signature> lib;
  for (size_t i = 0; i < n; ++i) lib.push_back(i < r.size() ? r[i] : jitter_fused(r[i % r.size()], sigma, i));
  return lib;
}

SignatureIndex build(const std::vector<Signature>& lib, uint32_t refine_factor = 10) {
  IndexOptions o;
  o.kind = SignatureKind::kFused;
  o.refine_factor = refine_factor;
  SignatureIndex index(o);
  std::vector<uint64_t> ids;
  std::vector<const Signature*> ptrs;
  for (size_t i = 0; i < lib.size(); ++i) ids.push_back(i), ptrs.push_back(&lib[i]);
  EXPECT_TRUE(index.add_batch(ids, ptrs));
  return index;
}

// The code f throws, or 0 when it throws nothing.
int code_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return static_cast<int>(e.code());
  }
  return 0;
}
constexpr int kInvalid = static_cast<int>(ErrorCode::kInvalidArgument);

TEST(RefineIndex, returns_fused_distances_and_with_a_wide_factor_the_brute_force_answer) {
  if (real_fused().empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  const auto lib = library(160, 0.05);
  const SignatureIndex index = build(lib);
  EXPECT_FALSE(index.exact());
  ASSERT_NE(index.filter(), nullptr);
  EXPECT_EQ(index.filter()->kind(), SignatureKind::kHeat);
  EXPECT_EQ(index.size(), lib.size());
  const SignatureIndex wide = build(lib, 100);  // 10 x 100 candidates: the whole library
  size_t found = 0, wanted = 0;
  for (int q = 0; q < 20; ++q) {
    const Signature query = jitter_fused(lib[(q * 7) % lib.size()], 0.03, 100 + q);
    IndexQueryStats stats;
    const std::vector<IndexHit> hits = index.knn(query, 10, &stats);
    ASSERT_EQ(hits.size(), 10u);
    EXPECT_EQ(stats.refined, 100u);
    for (size_t i = 0; i < hits.size(); ++i) {
      EXPECT_EQ(hits[i].distance, signature_distance(query, lib[hits[i].id]));  // bit for bit
      if (i > 0) {
        EXPECT_LE(hits[i - 1].distance, hits[i].distance);
      }
    }
    const std::vector<IndexHit> truth = index.brute_force_knn(query, 10);
    const std::vector<IndexHit> all = wide.knn(query, 10);
    ASSERT_EQ(all.size(), truth.size());
    for (size_t i = 0; i < truth.size(); ++i) {
      EXPECT_EQ(all[i].id, truth[i].id);
      EXPECT_EQ(all[i].distance, truth[i].distance);
    }
    std::set<uint64_t> t;
    for (const IndexHit& h : truth) t.insert(h.id);
    for (const IndexHit& h : hits) found += t.count(h.id);
    wanted += truth.size();
  }
  const double recall = static_cast<double>(found) / static_cast<double>(wanted);
  std::printf("fused filter-and-refine, factor 10, 160 entries, 20 queries: recall@10 %.3f\n", recall);
  EXPECT_GE(recall, 0.5);  // an approximation, not noise (bench/bench_index --refine measures it at scale)
}

TEST(RefineIndex, refuses_range_queries_and_bad_entries_and_changes_nothing) {
  if (real_fused().empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  const auto lib = library(40, 0.05);
  SignatureIndex index = build(lib);
  const std::string before = index.serialize();
  EXPECT_EQ(code_of([&] { index.range(lib[0], 1.0); }), kInvalid);
  EXPECT_EQ(code_of([&] { index.add(3, lib[4]); }), kInvalid);  // present id
  Signature no_heat = lib[5];
  no_heat.as<FusedSignature>().heat = Signature(HeatSignature{});
  EXPECT_EQ(code_of([&] { index.add(100, no_heat); }), kInvalid);
  const Signature heat = lib[5].as<FusedSignature>().heat;
  EXPECT_EQ(code_of([&] { index.add(100, heat); }), kInvalid);
  EXPECT_EQ(code_of([&] { index.knn(heat, 3); }), kInvalid);
  std::vector<uint64_t> ids{100, 101, 102};
  std::vector<const Signature*> batch{&lib[1], &no_heat, &lib[2]};
  EXPECT_EQ(code_of([&] { index.add_batch(ids, batch); }), kInvalid);
  ids = {100, 3, 102};
  batch = {&lib[1], &lib[2], &lib[3]};
  EXPECT_EQ(code_of([&] { index.add_batch(ids, batch); }), kInvalid);
  EXPECT_TRUE(index.serialize() == before);
  EXPECT_FALSE(index.contains(100));
  // Removing drops the entry from both parts; a re-added id is found again.
  EXPECT_TRUE(index.remove(3));
  EXPECT_FALSE(index.contains(3));
  EXPECT_FALSE(index.remove(3));
  for (const IndexHit& h : index.knn(lib[3], 39)) EXPECT_NE(h.id, 3u);
  index.add(3, lib[3]);
  EXPECT_EQ(index.knn(lib[3], 1).at(0).id, 3u);
  index.verify();
}

TEST(RefineIndex, saved_form_round_trips_and_rejects_every_corruption) {
  if (real_fused().empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  const auto lib = library(60, 0.05);
  SignatureIndex index = build(lib, 7);
  index.remove(9);
  index.set_label(11, "meshes/cat1.off");
  const std::string bytes = index.serialize();
  EXPECT_EQ(bytes.size(), serialized_index_size(index));
  SignatureIndex back = SignatureIndex::deserialize(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  EXPECT_TRUE(back.serialize() == bytes);
  EXPECT_EQ(back.kind(), SignatureKind::kFused);
  EXPECT_EQ(back.options().refine_factor, 7u);
  EXPECT_EQ(back.size(), index.size());
  EXPECT_EQ(back.label(11), "meshes/cat1.off");
  EXPECT_FALSE(back.contains(9));
  back.verify();
  for (int q = 0; q < 6; ++q) {
    const Signature query = jitter_fused(lib[q * 5], 0.02, q);
    const auto a = back.knn(query, 5), b = index.knn(query, 5);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i].id == b[i].id && a[i].distance == b[i].distance);
  }
  // A small index: every single-byte change and every truncation is refused.
  const std::vector<Signature> few(lib.begin(), lib.begin() + 3);
  const std::string good = build(few).serialize();
  for (size_t i = 0; i < good.size(); ++i) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    EXPECT_THROW(deserialize_index(reinterpret_cast<const uint8_t*>(bad.data()), bad.size()), Error) << "byte " << i;
  }
  for (size_t n = 0; n < good.size(); n += 7)
    EXPECT_THROW(deserialize_index(reinterpret_cast<const uint8_t*>(good.data()), n), Error) << "size " << n;
}

}  // namespace
}  // namespace topomatch
