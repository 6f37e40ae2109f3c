#include "core/error.h"
#include "kinds/signature_distance.h"
#include "match/ground_distance.h"
#include "signature/bdla_features.h"
#include "signature/heat_kernel.h"
#include "signature/signature.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace topomatch {
namespace {

// Uniform in [0, 1) from raw mt19937_64 bits (no <random> distributions: identical everywhere).
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

BdlaFeature random_feature(std::mt19937_64& rng) {
  BdlaFeature f;
  f.kind = (rng() & 1) ? FeatureKind::kRing : FeatureKind::kPoint;
  f.geodesic_sum = uniform(rng);
  double total = 0;
  for (int b = 0; b < kHistogramBands; ++b) {
    f.k[b] = uniform(rng);
    f.h[b] = uniform(rng);
    f.a[b] = (rng() % 3 == 0) ? 0.0 : uniform(rng);  // some empty bands
    total += f.a[b];
  }
  if (total == 0) f.a[0] = total = 1;
  for (double& a : f.a) a /= total;
  return f;
}

BdlaSignature random_signature(std::mt19937_64& rng, size_t n) {
  BdlaSignature s;
  double total = 0;
  for (size_t i = 0; i < n; ++i) {
    s.features.push_back(random_feature(rng));
    s.features.back().weight = 0.05 + uniform(rng);
    total += s.features.back().weight;
  }
  for (BdlaFeature& f : s.features) f.weight /= total;
  return s;
}

// A feasible transport between two signatures of total weight 1: the north-west corner rule on
// the features taken in random orders (every such flow is a vertex of the transport polytope).
double random_transport_cost(std::mt19937_64& rng, const BdlaSignature& a, const BdlaSignature& b,
                             const std::vector<double>& cost) {
  std::vector<size_t> ia(a.features.size()), ib(b.features.size());
  std::iota(ia.begin(), ia.end(), size_t{0});
  std::iota(ib.begin(), ib.end(), size_t{0});
  std::shuffle(ia.begin(), ia.end(), rng);
  std::shuffle(ib.begin(), ib.end(), rng);
  std::vector<double> supply, demand;
  for (size_t i : ia) supply.push_back(a.features[i].weight);
  for (size_t j : ib) demand.push_back(b.features[j].weight);
  double total = 0;
  size_t p = 0, q = 0;
  while (p < supply.size() && q < demand.size()) {
    const double f = std::min(supply[p], demand[q]);
    total += f * cost[ia[p] * b.features.size() + ib[q]];
    supply[p] -= f;
    demand[q] -= f;
    if (supply[p] <= demand[q]) ++p;
    else ++q;
  }
  return total;
}

TEST(GroundDistance, is_zero_on_identical_features_and_symmetric) {
  std::mt19937_64 rng(1);
  GroundDistanceOptions o;
  o.kind_penalty = 0.3;
  for (int i = 0; i < 200; ++i) {
    const BdlaFeature x = random_feature(rng), y = random_feature(rng);
    EXPECT_EQ(ground_distance(x, x, o), 0.0);
    EXPECT_EQ(ground_distance(x, y, o), ground_distance(y, x, o));
    EXPECT_GT(ground_distance(x, y, o), 0.0);
  }
}

TEST(GroundDistance, satisfies_the_triangle_inequality) {
  std::mt19937_64 rng(2);
  GroundDistanceOptions o{0.1, 0.2, 0.3, 0.4, 0.25};
  for (int i = 0; i < 2000; ++i) {
    const BdlaFeature x = random_feature(rng), y = random_feature(rng), z = random_feature(rng);
    EXPECT_LE(ground_distance(x, z, o), ground_distance(x, y, o) + ground_distance(y, z, o) + 1e-12);
  }
}

TEST(GroundDistance, each_term_is_normalised_to_one) {
  BdlaFeature x, y;
  x.geodesic_sum = 0;
  y.geodesic_sum = 1;
  x.k.fill(0);
  y.k.fill(1);
  x.h.fill(1);
  y.h.fill(0);
  x.a[0] = 1;
  y.a[kHistogramBands - 1] = 1;
  EXPECT_NEAR(ground_distance(x, y), 1.0, 1e-15);  // the largest distance of Eq. 5.18
  EXPECT_NEAR(ground_distance(x, y, {1, 0, 0, 0, 0}), 1.0, 1e-15);
  EXPECT_NEAR(ground_distance(x, y, {0, 0, 1, 0, 0}), 1.0, 1e-15);
  y.kind = FeatureKind::kRing;
  EXPECT_NEAR(ground_distance(x, y, {0.25, 0.25, 0.25, 0.25, 0.5}), 1.5, 1e-15);
}

TEST(GroundDistance, weights_select_the_terms) {
  std::mt19937_64 rng(3);
  const BdlaFeature x = random_feature(rng), y = random_feature(rng);
  double k = 0, a = 0, h = 0;
  for (int b = 0; b < kHistogramBands; ++b) {
    k += std::abs(x.k[b] - y.k[b]);
    a += std::abs(x.a[b] - y.a[b]);
    h += std::abs(x.h[b] - y.h[b]);
  }
  const double g = std::abs(x.geodesic_sum - y.geodesic_sum);
  EXPECT_NEAR(ground_distance(x, y, {1, 0, 0, 0, 0}), g, 1e-15);
  EXPECT_NEAR(ground_distance(x, y, {0, 1, 0, 0, 0}), k / 20, 1e-15);
  EXPECT_NEAR(ground_distance(x, y, {0, 0, 1, 0, 0}), a / 2, 1e-15);
  EXPECT_NEAR(ground_distance(x, y, {0, 0, 0, 1, 0}), h / 20, 1e-15);
  EXPECT_NEAR(ground_distance(x, y, {0.4, 0.3, 0.2, 0.1, 0}), 0.4 * g + 0.3 * k / 20 + 0.2 * a / 2 + 0.1 * h / 20,
              1e-15);
  BdlaFeature ring = x;
  ring.kind = x.kind == FeatureKind::kRing ? FeatureKind::kPoint : FeatureKind::kRing;
  EXPECT_EQ(ground_distance(x, ring), 0.0);  // the thesis: kinds are not told apart
  EXPECT_NEAR(ground_distance(x, ring, {0.25, 0.25, 0.25, 0.25, 0.2}), 0.2, 1e-15);
}

TEST(GroundDistance, rejects_invalid_weights) {
  const BdlaFeature x;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const GroundDistanceOptions& o :
       {GroundDistanceOptions{-0.25, 0.5, 0.5, 0.25, 0}, GroundDistanceOptions{0.25, 0.25, 0.25, 0.2, 0},
        GroundDistanceOptions{0.5, 0.5, 0.5, 0.5, 0}, GroundDistanceOptions{nan, 0.25, 0.25, 0.25, 0},
        GroundDistanceOptions{0.25, 0.25, 0.25, 0.25, -1}}) {
    try {
      ground_distance(x, x, o);
      ADD_FAILURE() << "accepted invalid weights";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    }
    EXPECT_THROW(ground_distance_matrix(BdlaSignature{}, BdlaSignature{}, o), Error);
  }
  EXPECT_NO_THROW(ground_distance(x, x, {0.1, 0.2, 0.3, 0.4, 0}));
}

TEST(GroundDistance, cost_matrix_is_row_major_pairwise_distances) {
  std::mt19937_64 rng(4);
  const BdlaSignature a = random_signature(rng, 3), b = random_signature(rng, 5);
  const GroundDistanceOptions o{0.3, 0.3, 0.2, 0.2, 0.1};
  const std::vector<double> cost = ground_distance_matrix(a, b, o);
  ASSERT_EQ(cost.size(), 15u);
  for (size_t i = 0; i < 3; ++i)
    for (size_t j = 0; j < 5; ++j) EXPECT_EQ(cost[i * 5 + j], ground_distance(a.features[i], b.features[j], o));
  EXPECT_TRUE(ground_distance_matrix(a, BdlaSignature{}).empty());
  // Another kind cannot reach ground_distance_matrix any more (it takes BDLA payloads); the kind-level
  // distance refuses it.
  const Signature other(HeatSignature{});
  EXPECT_THROW(signature_distance(Signature(a), other), Error);
  BdlaSignature broken = b;
  broken.features[2].h[3] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ground_distance_matrix(a, broken), Error);
}

// The matrix is computed four columns at a time; every entry must still be the pairwise value to
// the bit, for every column count (tails of 1 to 3 included).
TEST(GroundDistance, blocked_cost_matrix_is_bit_identical_to_pairwise_distances) {
  std::mt19937_64 rng(6);
  const GroundDistanceOptions o{0.1, 0.4, 0.2, 0.3, 0.05};
  for (int n = 1; n <= 3; ++n)
    for (int m = 1; m <= 11; ++m) {
      const BdlaSignature a = random_signature(rng, n), b = random_signature(rng, m);
      const std::vector<double> cost = ground_distance_matrix(a, b, o);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < m; ++j)
          ASSERT_EQ(cost[i * m + j], ground_distance(a.features[i], b.features[j], o)) << n << "x" << m;
    }
}

TEST(GroundDistance, centroid_distance_bounds_every_feasible_transport) {
  std::mt19937_64 rng(5);
  const GroundDistanceOptions o{0.3, 0.2, 0.3, 0.2, 0.15};
  double tightest = 1e9;
  for (int trial = 0; trial < 200; ++trial) {
    const BdlaSignature a = random_signature(rng, 1 + rng() % 6), b = random_signature(rng, 1 + rng() % 6);
    const std::vector<double> cost = ground_distance_matrix(a, b, o);
    const double bound = ground_distance(weighted_centroid(a), weighted_centroid(b), o);
    for (int flow = 0; flow < 10; ++flow) {
      const double work = random_transport_cost(rng, a, b, cost);
      EXPECT_LE(bound, work + 1e-12);
      tightest = std::min(tightest, work - bound);
    }
  }
  EXPECT_GE(tightest, -1e-12);
  // One feature each: the only transport moves everything, and the bound is exact.
  const BdlaSignature a = random_signature(rng, 1), b = random_signature(rng, 1);
  EXPECT_NEAR(ground_distance(weighted_centroid(a), weighted_centroid(b), o),
              ground_distance(a.features[0], b.features[0], o), 1e-15);
}

TEST(GroundDistance, centroid_is_the_weighted_mean) {
  BdlaSignature s;
  BdlaFeature x, y;
  x.weight = 0.25;
  x.geodesic_sum = 1.0;
  x.a[0] = 1;
  y.weight = 0.75;
  y.kind = FeatureKind::kRing;
  y.a[1] = 1;
  s.features = {x, y};
  const FeatureVector c = weighted_centroid(s);
  EXPECT_DOUBLE_EQ(c[0], 0.25);
  EXPECT_DOUBLE_EQ(c[1 + kHistogramBands], 0.25);  // A band 0
  EXPECT_DOUBLE_EQ(c[1 + kHistogramBands + 1], 0.75);                    // A band 1
  EXPECT_DOUBLE_EQ(c[kFeatureVectorSize - 1], 0.75);                     // the ring share
  s.features[0].weight = -1;
  EXPECT_THROW(weighted_centroid(s), Error);
}

}  // namespace
}  // namespace topomatch
