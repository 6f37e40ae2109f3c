#include "match/ground_distance.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>

namespace topomatch {
namespace {

constexpr size_t kBands = static_cast<size_t>(kHistogramBands);
constexpr size_t kOffsetK = 1;
constexpr size_t kOffsetA = kOffsetK + kBands;
constexpr size_t kOffsetH = kOffsetA + kBands;
constexpr size_t kOffsetKind = kOffsetH + kBands;

// Eq. 5.18 as per-coordinate scales: W / (largest L1 of the block), so d = sum scale_i |x_i - y_i|.
struct Scales {
  double g, k, a, h, kind;
};

Scales scales(const GroundDistanceOptions& o) {
  return {o.w_geodesic, o.w_curvature / kHistogramBands, o.w_area / 2.0, o.w_distance / kHistogramBands,
          o.kind_penalty};
}

double weighted_l1(const FeatureVector& x, const FeatureVector& y, const Scales& s) {
  double k = 0, a = 0, h = 0;
  for (size_t b = 0; b < kBands; ++b) {
    k += std::abs(x[kOffsetK + b] - y[kOffsetK + b]);
    a += std::abs(x[kOffsetA + b] - y[kOffsetA + b]);
    h += std::abs(x[kOffsetH + b] - y[kOffsetH + b]);
  }
  return s.g * std::abs(x[0] - y[0]) + s.k * k + s.a * a + s.h * h +
         s.kind * std::abs(x[kOffsetKind] - y[kOffsetKind]);
}

bool finite_weight(double w) { return std::isfinite(w) && w >= 0; }

}  // namespace

void check_ground_distance_options(const GroundDistanceOptions& o) {
  if (!finite_weight(o.w_geodesic) || !finite_weight(o.w_curvature) || !finite_weight(o.w_area) ||
      !finite_weight(o.w_distance))
    fail(ErrorCode::kInvalidArgument, "ground distance: weights must be finite and non-negative");
  if (std::abs(o.w_geodesic + o.w_curvature + o.w_area + o.w_distance - 1.0) > 1e-9)
    fail(ErrorCode::kInvalidArgument, "ground distance: W1 + W2 + W3 + W4 must be 1 (Eq. 5.18)");
  if (!finite_weight(o.kind_penalty))
    fail(ErrorCode::kInvalidArgument, "ground distance: kind_penalty must be finite and non-negative");
}

FeatureVector feature_vector(const BdlaFeature& f) {
  FeatureVector x{};
  x[0] = f.geodesic_sum;
  for (size_t b = 0; b < kBands; ++b) {
    x[kOffsetK + b] = f.k[b];
    x[kOffsetA + b] = f.a[b];
    x[kOffsetH + b] = f.h[b];
  }
  x[kOffsetKind] = f.kind == FeatureKind::kRing ? 1.0 : 0.0;
  for (double v : x)
    if (!std::isfinite(v)) fail(ErrorCode::kInvalidArgument, "ground distance: feature value is not finite");
  return x;
}

double ground_distance(const FeatureVector& a, const FeatureVector& b, const GroundDistanceOptions& options) {
  check_ground_distance_options(options);
  return weighted_l1(a, b, scales(options));
}

double ground_distance(const BdlaFeature& a, const BdlaFeature& b, const GroundDistanceOptions& options) {
  return ground_distance(feature_vector(a), feature_vector(b), options);
}

std::vector<double> ground_distance_matrix(const BdlaSignature& a, const BdlaSignature& b,
                                           const GroundDistanceOptions& options) {
  check_ground_distance_options(options);
  std::vector<FeatureVector> xa, xb;
  xa.reserve(a.features.size());
  xb.reserve(b.features.size());
  for (const BdlaFeature& f : a.features) xa.push_back(feature_vector(f));
  for (const BdlaFeature& f : b.features) xb.push_back(feature_vector(f));
  std::vector<double> cost(xa.size() * xb.size());
  ground_distance_matrix(xa.data(), xa.size(), xb.data(), xb.size(), options, cost.data());
  return cost;
}

void ground_distance_matrix(const FeatureVector* a, size_t n, const FeatureVector* b, size_t m,
                            const GroundDistanceOptions& options, double* cost) {
  const Scales s = scales(options);
  // Four columns at a time: four independent accumulator chains (and SIMD lanes) that each add
  // in exactly weighted_l1's order, so every entry is bit for bit weighted_l1(a[i], b[j]).
  constexpr size_t kLanes = 4;
  const size_t m4 = m - m % kLanes;
  for (size_t i = 0; i < n; ++i) {
    const FeatureVector& x = a[i];
    for (size_t j = 0; j < m4; j += kLanes) {
      double k[kLanes] = {0, 0, 0, 0}, ar[kLanes] = {0, 0, 0, 0}, h[kLanes] = {0, 0, 0, 0};
      for (size_t band = 0; band < kBands; ++band)
        for (size_t l = 0; l < kLanes; ++l) {
          const FeatureVector& y = b[j + l];
          k[l] += std::abs(x[kOffsetK + band] - y[kOffsetK + band]);
          ar[l] += std::abs(x[kOffsetA + band] - y[kOffsetA + band]);
          h[l] += std::abs(x[kOffsetH + band] - y[kOffsetH + band]);
        }
      for (size_t l = 0; l < kLanes; ++l) {
        const FeatureVector& y = b[j + l];
        cost[i * m + j + l] = s.g * std::abs(x[0] - y[0]) + s.k * k[l] + s.a * ar[l] + s.h * h[l] +
                              s.kind * std::abs(x[kOffsetKind] - y[kOffsetKind]);
      }
    }
    for (size_t j = m4; j < m; ++j) cost[i * m + j] = weighted_l1(x, b[j], s);
  }
}

FeatureVector weighted_centroid(const BdlaSignature& signature) {
  FeatureVector c{};
  double total = 0;
  for (const BdlaFeature& f : signature.features) {
    if (!finite_weight(f.weight)) fail(ErrorCode::kInvalidArgument, "ground distance: bad feature weight");
    const FeatureVector x = feature_vector(f);
    for (size_t i = 0; i < c.size(); ++i) c[i] += f.weight * x[i];
    total += f.weight;
  }
  if (total > 0)
    for (double& v : c) v /= total;
  return c;
}

}  // namespace topomatch
