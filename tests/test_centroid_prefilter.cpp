// The index's centroid prefilter in both of its forms: the built-in scan of the 16-bit codes (every
// build) and FLANN's kd-tree (builds with TOPOMATCH_WITH_FLANN; CI's sanitizer build has it). The
// scan must return exactly the k live slots with the smallest centroid bounds; FLANN returns live
// slots only, the L2-nearest after adds and removes; and an index seeded by either gives the same
// exact answers, since the prefilter only seeds the search radius.
#include "index/centroid_bound.h"
#include "index/centroid_prefilter.h"
#include "index/signature_index.h"
#include "index/signature_store.h"
#include "support/signature_jitter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

namespace topomatch {
namespace {

using testing::jitter_signature;
using testing::random_signature;

std::vector<Signature> library(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Signature> protos;
  for (int c = 0; c < 6; ++c) protos.push_back(random_signature(rng, 5 + 2 * c));
  std::vector<Signature> out;
  for (size_t i = 0; i < n; ++i) out.push_back(jitter_signature(protos[i % protos.size()], 0.03, seed * 7919 + i));
  return out;
}

struct Codes {
  CentroidBound bound{GroundDistanceOptions{}, 5};
  std::vector<uint16_t> codes;
  std::vector<uint8_t> live;
  const uint16_t* code(size_t slot) const { return codes.data() + slot * bound.dims(); }
};

Codes encode(const std::vector<Signature>& sigs) {
  Codes c;
  SignatureStore store;
  c.codes.resize(sigs.size() * c.bound.dims());
  for (size_t i = 0; i < sigs.size(); ++i) {
    const uint32_t slot = store.add(sigs[i]);
    c.bound.encode(store.features(slot), store.feature_count(slot), c.codes.data() + i * c.bound.dims());
  }
  c.live.assign(sigs.size(), 1);
  return c;
}

// The k live slots of smallest bound by brute force, ties by slot.
std::vector<std::pair<double, uint32_t>> smallest_bounds(const Codes& c, const uint16_t* q, size_t k) {
  std::vector<std::pair<double, uint32_t>> all;
  for (size_t s = 0; s < c.live.size(); ++s)
    if (c.live[s]) all.push_back({c.bound.lower_bound(q, c.code(s)), static_cast<uint32_t>(s)});
  std::sort(all.begin(), all.end());
  all.resize(std::min(k, all.size()));
  return all;
}

double squared_l2(const Codes& c, const uint16_t* a, const uint16_t* b) {
  std::vector<float> x(c.bound.dims()), y(c.bound.dims());
  c.bound.scaled(a, x.data());
  c.bound.scaled(b, y.data());
  double sum = 0;
  for (size_t i = 0; i < x.size(); ++i) sum += (static_cast<double>(x[i]) - y[i]) * (static_cast<double>(x[i]) - y[i]);
  return sum;
}

TEST(CentroidPrefilter, scan_returns_exactly_the_live_slots_of_smallest_bound) {
  const auto sigs = library(400, 3);
  Codes c = encode(sigs);
  for (size_t s = 0; s < c.live.size(); s += 7) c.live[s] = 0;  // tombstones are never returned
  CentroidPrefilter scan(c.bound, /*use_flann=*/false);
  EXPECT_FALSE(scan.uses_flann());
  scan.rebuild(c.codes.data(), c.live.data(), c.live.size());
  for (size_t q = 0; q < 40; ++q) {
    const uint16_t* query = c.code((q * 37) % c.live.size());
    for (size_t k : {1, 8, 50, 1000}) {
      const auto got = scan.nearest(query, k, c.codes.data(), c.live.data(), c.live.size());
      const auto want = smallest_bounds(c, query, k);
      ASSERT_EQ(got.size(), want.size()) << "k " << k;
      // The same bounds in the same order (slots may differ only between equal bounds).
      for (size_t r = 0; r < got.size(); ++r) {
        ASSERT_TRUE(c.live[got[r]]);
        EXPECT_EQ(c.bound.lower_bound(query, c.code(got[r])), want[r].first)
            << "query " << q << " k " << k << " rank " << r;
      }
    }
  }
  EXPECT_TRUE(scan.nearest(c.code(0), 0, c.codes.data(), c.live.data(), c.live.size()).empty());
  EXPECT_TRUE(scan.nearest(c.code(0), 5, c.codes.data(), c.live.data(), 0).empty());
}

TEST(CentroidPrefilter, flann_returns_live_l2_nearest_after_adds_and_removes) {
  if (!CentroidPrefilter::flann_available()) GTEST_SKIP() << "built without TOPOMATCH_WITH_FLANN";
  const auto sigs = library(300, 5);
  Codes c = encode(sigs);
  CentroidPrefilter flann(c.bound, /*use_flann=*/true);
  ASSERT_TRUE(flann.uses_flann());
  // Half built at once, the rest added one by one, then every fifth slot removed.
  const size_t half = c.live.size() / 2;
  flann.rebuild(c.codes.data(), c.live.data(), half);
  for (size_t s = half; s < c.live.size(); ++s) flann.add(static_cast<uint32_t>(s), c.code(s));
  for (size_t s = 0; s < c.live.size(); s += 5) {
    c.live[s] = 0;
    flann.remove(static_cast<uint32_t>(s));
  }
  EXPECT_GT(flann.memory_bytes(), c.live.size() * c.bound.dims() * sizeof(float) / 2);
  for (size_t q = 0; q < 30; ++q) {
    const uint16_t* query = c.code((q * 11 + 1) % c.live.size());
    const size_t k = 10;
    const auto got = flann.nearest(query, k, c.codes.data(), c.live.data(), c.live.size());
    ASSERT_EQ(got.size(), k);
    // FLANN's single kd-tree with unlimited checks is an exact L2 search (in float): the k-th
    // distance it returns is the true k-th smallest L2 distance among live slots.
    std::vector<double> l2;
    for (size_t s = 0; s < c.live.size(); ++s)
      if (c.live[s]) l2.push_back(squared_l2(c, query, c.code(s)));
    std::sort(l2.begin(), l2.end());
    for (size_t r = 0; r < got.size(); ++r) {
      ASSERT_TRUE(c.live[got[r]]) << "a removed slot came back";
      EXPECT_LE(squared_l2(c, query, c.code(got[r])), l2[k - 1] * (1 + 1e-5) + 1e-12);
    }
  }
}

TEST(CentroidPrefilter, index_answers_do_not_depend_on_the_prefilter) {
  const auto sigs = library(600, 9);
  std::vector<uint64_t> ids;
  std::vector<const Signature*> ptrs;
  for (size_t i = 0; i < sigs.size(); ++i) ids.push_back(i), ptrs.push_back(&sigs[i]);
  IndexOptions with, without;
  with.use_flann = true;
  without.use_flann = false;
  SignatureIndex a(with), b(without);
  ASSERT_TRUE(a.add_batch(ids, ptrs));
  ASSERT_TRUE(b.add_batch(ids, ptrs));
  EXPECT_EQ(a.uses_flann(), CentroidPrefilter::flann_available());
  EXPECT_FALSE(b.uses_flann());
  for (uint64_t id = 0; id < sigs.size(); id += 9) {
    ASSERT_TRUE(a.remove(id));
    ASSERT_TRUE(b.remove(id));
  }
  for (int q = 0; q < 25; ++q) {
    const Signature query = jitter_signature(sigs[(q * 23) % sigs.size()], 0.02, 4242 + q);
    const auto x = a.knn(query, 10), y = b.knn(query, 10), z = b.brute_force_knn(query, 10);
    ASSERT_EQ(x.size(), 10u);
    ASSERT_EQ(x.size(), y.size());
    ASSERT_EQ(x.size(), z.size());
    for (size_t r = 0; r < x.size(); ++r) {
      EXPECT_EQ(x[r].id, z[r].id) << "query " << q << " rank " << r;
      EXPECT_EQ(x[r].distance, z[r].distance);
      EXPECT_EQ(y[r].id, z[r].id);
      EXPECT_EQ(y[r].distance, z[r].distance);
    }
  }
}

}  // namespace
}  // namespace topomatch
