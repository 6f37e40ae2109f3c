// The metric index over the vector kinds (heat, D2; index/vector_store.h): exact answers against a
// brute-force scan and signature_distance on real signatures and perturbed copies, the lower bound
// never above the distance, refusals (non-metric kinds, mixed kinds, other layouts), the saved form
// (format version 2) under corruption, and the index left as it was when a batch fails midway.
#include "core/error.h"
#include "index/index_io.h"
#include "index/signature_index.h"
#include "index/vector_store.h"
#include "kinds/signature_distance.h"
#include "support/real_signatures.h"
#include "support/index_hits.h"
#include "support/signature_jitter.h"

#include "support/missing.h"
#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <stdexcept>
#include <utility>

namespace topomatch {
namespace {

using testing::expect_same;
using testing::jitter_vector_signature;

const std::vector<Signature>& real(SignatureKind kind) {
  static std::vector<Signature> heat, d2;
  std::vector<Signature>& out = kind == SignatureKind::kHeat ? heat : d2;
  if (out.empty())
    for (auto& s : testing::real_signatures("tosca5k", 2, kind)) out.push_back(std::move(s.signature));
  return out;
}

// A library of n entries: the real signatures, then perturbed copies of them.
std::vector<Signature> library(SignatureKind kind, size_t n, double sigma) {
  const auto& r = real(kind);
  std::vector<Signature> lib;
  for (size_t i = 0; i < n; ++i)
    lib.push_back(i < r.size() ? r[i] : jitter_vector_signature(r[i % r.size()], sigma, i));
  return lib;
}

void expect_code(ErrorCode code, const std::function<void()>& f, const char* text = nullptr) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    if (text) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  }
}

SignatureIndex build(SignatureKind kind, const std::vector<Signature>& lib, uint32_t threads = 0) {
  IndexOptions o;
  o.kind = kind;
  o.num_threads = threads;
  SignatureIndex index(o);
  std::vector<uint64_t> ids;
  std::vector<const Signature*> ptrs;
  for (size_t i = 0; i < lib.size(); ++i) ids.push_back(7 + 2 * i), ptrs.push_back(&lib[i]);
  EXPECT_TRUE(index.add_batch(ids, ptrs));
  return index;
}

class VectorIndex : public ::testing::TestWithParam<SignatureKind> {};

TEST_P(VectorIndex, knn_and_range_equal_brute_force_on_real_signatures) {
  const SignatureKind kind = GetParam();
  if (real(kind).empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  const auto lib = library(kind, 3000, kind == SignatureKind::kHeat ? 0.02 : 0.3);
  const SignatureIndex index = build(kind, lib);
  EXPECT_EQ(index.size(), lib.size());
  uint64_t evaluations = 0, searched = 0;
  for (int q = 0; q < 16; ++q) {
    const Signature query = jitter_vector_signature(real(kind)[q % real(kind).size()], 0.01, 9000 + q);
    for (size_t k : {1, 5, 10}) {
      IndexQueryStats st;
      const auto hits = index.knn(query, k, &st);
      expect_same(hits, index.brute_force_knn(query, k));
      evaluations += st.exact_evaluations;
      searched += st.entries;
      // The distance the index reports is signature_distance's, bit for bit.
      for (const IndexHit& h : hits) EXPECT_EQ(h.distance, signature_distance(query, lib[(h.id - 7) / 2]));
    }
    const auto ten = index.knn(query, 10);
    expect_same(index.range(query, ten.back().distance), index.brute_force_range(query, ten.back().distance));
  }
  // Pruning is real: well under half of the entries are evaluated on average.
  EXPECT_LT(static_cast<double>(evaluations), 0.5 * static_cast<double>(searched));
}

TEST_P(VectorIndex, lower_bound_never_exceeds_the_distance) {
  const SignatureKind kind = GetParam();
  if (real(kind).empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  const auto lib = library(kind, 300, 0.05);
  VectorStore store(kind, DistanceOptions{});
  for (const Signature& s : lib) store.add(s);
  size_t tight = 0;
  for (size_t a = 0; a < lib.size(); a += 7) {
    const VectorQuery q = store.pack(lib[a]);
    for (uint32_t b = 0; b < store.size(); ++b) {
      const double d = store.distance(q, b), lb = store.lower_bound(q, b);
      ASSERT_LE(lb, d) << a << " " << b;
      EXPECT_GE(lb, 0.0);
      EXPECT_EQ(d, store.distance(static_cast<uint32_t>(a), b));
      if (lb > 0.5 * d) ++tight;
    }
  }
  // The bound is worth computing: above half the distance for a good share of the pairs.
  EXPECT_GT(tight, 300u);
}

TEST_P(VectorIndex, saved_form_round_trips_and_rejects_every_corruption) {
  const SignatureKind kind = GetParam();
  if (real(kind).empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  const auto lib = library(kind, 200, 0.02);
  SignatureIndex index = build(kind, lib);
  index.remove(9);
  index.set_label(11, "meshes/cat1.off");
  const std::string bytes = index.serialize();
  SignatureIndex back = SignatureIndex::deserialize(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  EXPECT_TRUE(back.serialize() == bytes);
  EXPECT_EQ(back.kind(), kind);
  EXPECT_EQ(back.size(), index.size());
  EXPECT_EQ(back.label(11), "meshes/cat1.off");
  EXPECT_FALSE(back.contains(9));
  back.verify();
  for (int q = 0; q < 8; ++q) {
    const Signature query = jitter_vector_signature(lib[q * 5], 0.01, q);
    expect_same(back.knn(query, 6), index.knn(query, 6));
  }
  back.add(9, lib[1]);  // a loaded index takes adds
  EXPECT_TRUE(back.contains(9));
  // A small index: every single-byte change and every truncation is refused.
  const std::vector<Signature> few(lib.begin(), lib.begin() + 6);
  const std::string good = build(kind, few).serialize();
  for (size_t i = 0; i < good.size(); ++i) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    EXPECT_THROW(deserialize_index(reinterpret_cast<const uint8_t*>(bad.data()), bad.size()), Error) << "byte " << i;
  }
  for (size_t n = 0; n < good.size(); n += 3)
    EXPECT_THROW(deserialize_index(reinterpret_cast<const uint8_t*>(good.data()), n), Error) << "size " << n;
}

TEST_P(VectorIndex, a_batch_that_fails_midway_leaves_the_index_as_it_was) {
  const SignatureKind kind = GetParam();
  if (real(kind).empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  const auto lib = library(kind, 400, 0.02);
  IndexOptions o;
  o.kind = kind;
  SignatureIndex index(o);
  for (size_t i = 0; i < 50; ++i) index.add(i, lib[i]);
  std::vector<uint64_t> ids;
  std::vector<const Signature*> ptrs;
  for (size_t i = 50; i < lib.size(); ++i) ids.push_back(i), ptrs.push_back(&lib[i]);
  const std::string before = index.serialize();
  // A failure that is not a cancellation, in the middle of the tree build.
  EXPECT_THROW(index.add_batch(ids, ptrs,
                               [](size_t done, size_t) -> bool {
                                 if (done > 100) throw std::runtime_error("injected failure");
                                 return true;
                               }),
               std::runtime_error);
  EXPECT_TRUE(index.serialize() == before);
  EXPECT_FALSE(index.contains(60));
  // A bad signature in the middle of a batch is refused before anything changes.
  std::vector<const Signature*> with_bad = ptrs;
  // A signature of the other kind with that kind's payload left empty.
  Signature other = kind == SignatureKind::kHeat ? Signature(D2Signature{}) : Signature(HeatSignature{});
  with_bad[100] = &other;
  expect_code(ErrorCode::kInvalidArgument, [&] { index.add_batch(ids, with_bad); });
  EXPECT_TRUE(index.serialize() == before);
  EXPECT_TRUE(index.add_batch(ids, ptrs));
  EXPECT_EQ(index.size(), lib.size());
  expect_same(index.knn(lib[70], 5), index.brute_force_knn(lib[70], 5));
}

TEST_P(VectorIndex, threaded_and_single_threaded_builds_agree) {
  const SignatureKind kind = GetParam();
  if (real(kind).empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  const auto lib = library(kind, 600, 0.02);
  const SignatureIndex a = build(kind, lib, 0), b = build(kind, lib, 3);
  for (int q = 0; q < 10; ++q) {
    const Signature query = jitter_vector_signature(lib[q], 0.03, q);
    expect_same(a.knn(query, 10), b.knn(query, 10));
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, VectorIndex, ::testing::Values(SignatureKind::kHeat, SignatureKind::kD2),
                         [](const ::testing::TestParamInfo<SignatureKind>& p) {
                           return std::string(p.param == SignatureKind::kHeat ? "heat" : "d2");
                         });

TEST(VectorIndexRefusals, kinds_whose_distance_is_not_a_metric_are_refused) {
  for (SignatureKind kind : {SignatureKind::kMlsd, SignatureKind::kStrings, SignatureKind::kReeb}) {
    std::string why;
    EXPECT_FALSE(index_kind_supported(kind, &why));
    EXPECT_NE(why.find("not a metric"), std::string::npos) << why;
    IndexOptions o;
    o.kind = kind;
    expect_code(
        ErrorCode::kInvalidArgument, [&] { SignatureIndex index(o); }, "not a metric");
  }
  for (SignatureKind kind : {SignatureKind::kBdla, SignatureKind::kHeat, SignatureKind::kD2, SignatureKind::kFused})
    EXPECT_TRUE(index_kind_supported(kind));  // fused by filter-and-refine (test_refine_index.cpp)
  IndexOptions o;
  o.kind = static_cast<SignatureKind>(99);
  expect_code(
      ErrorCode::kInvalidArgument, [&] { SignatureIndex index(o); }, "unknown");
}

TEST(VectorIndexRefusals, queries_and_entries_of_another_kind_or_layout_are_refused) {
  HeatSignature payload;
  payload.times = {0.01, 0.1};
  payload.quantiles = {-1.0, -0.5, -2.0, -1.5};
  payload.spectrum = {10.0, 20.0, 30.0};
  Signature heat(std::move(payload));
  IndexOptions o;
  o.kind = SignatureKind::kHeat;
  SignatureIndex index(o);
  EXPECT_TRUE(index.knn(heat, 3).empty());  // an empty index answers nothing
  index.add(1, heat);
  Signature bdla;  // an empty BDLA signature
  expect_code(
      ErrorCode::kInvalidArgument, [&] { index.knn(bdla, 1); }, "index holds heat signatures");
  expect_code(
      ErrorCode::kInvalidArgument, [&] { index.add(2, bdla); }, "index holds heat signatures");
  Signature other_times = heat;
  other_times.as<HeatSignature>().times = {0.02, 0.1};
  expect_code(
      ErrorCode::kInvalidArgument, [&] { index.add(3, other_times); }, "differ");
  Signature old_form = heat;
  old_form.as<HeatSignature>().spectrum.clear();
  expect_code(
      ErrorCode::kInvalidArgument, [&] { index.knn(old_form, 1); }, "describe the older mesh again");
  Signature unrounded = heat;
  unrounded.as<HeatSignature>().quantiles[0] = 0.1;  // not a float
  expect_code(
      ErrorCode::kInvalidArgument, [&] { index.add(4, unrounded); }, "rounded to float");
  Signature nan = heat;
  nan.as<HeatSignature>().spectrum[1] = std::nan("");
  expect_code(
      ErrorCode::kInvalidArgument, [&] { index.add(5, nan); }, "non-finite");
  EXPECT_EQ(index.size(), 1u);
  const auto hits = index.knn(heat, 2);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0].distance, 0.0);
  // A BDLA index refuses heat signatures and queries the same way.
  SignatureIndex b;
  expect_code(ErrorCode::kInvalidArgument, [&] { b.add(1, heat); });
  expect_code(
      ErrorCode::kInvalidArgument, [&] { b.knn(heat, 1); }, "the query is heat");
}

}  // namespace
}  // namespace topomatch
