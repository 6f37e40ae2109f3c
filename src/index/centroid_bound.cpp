#include "index/centroid_bound.h"

#include "core/error.h"

#include <cmath>
#include <cstdlib>

namespace topomatch {

CentroidBound::CentroidBound(const GroundDistanceOptions& o, uint32_t g) : bands_per_group_(g) {
  check_ground_distance_options(o);
  if (g == 0 || kHistogramBands % g != 0)
    fail(ErrorCode::kInvalidArgument, "index: bands_per_group must divide " + std::to_string(kHistogramBands));
  const uint32_t bands = kHistogramBands;
  // Eq. 5.18's per-coordinate scales (ground_distance.cpp): W1, W2/20, W3/2, W4/20, kind penalty.
  auto push = [&](Source source, uint32_t first, uint32_t count, double range, double scale) {
    if (scale <= 0) return;
    coords_.push_back({source, first, count, range});
    step_.push_back(scale * range / 65535.0);
  };
  push(Source::kGeodesic, 0, 1, 1.0, o.w_geodesic);
  for (uint32_t b = 0; b < bands; b += g) push(Source::kHistogram, b, g, g, o.w_curvature / bands);  // K in [0, 1]
  for (uint32_t b = 0; b < bands; b += g) push(Source::kHistogram, bands + b, g, 1.0, o.w_area / 2.0);  // A sums to 1
  for (uint32_t b = 0; b < bands; b += g) push(Source::kHistogram, 2 * bands + b, g, g, o.w_distance / bands);
  push(Source::kKind, 0, 1, 1.0, o.kind_penalty);
  // Each side's code is within half a step of its true value; 1e-12 covers the double arithmetic.
  for (double s : step_) slack_ += s;
  slack_ = slack_ * (1 + 1e-9) + 1e-12;
}

void CentroidBound::encode(const PackedFeature* f, uint32_t n, uint16_t* out) const {
  double c[kFeatureVectorSize] = {};
  double total = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const double w = f[i].weight;
    total += w;
    for (size_t d = 0; d < coords_.size(); ++d) {
      const Coordinate& co = coords_[d];
      double v;
      if (co.source == Source::kHistogram) {
        uint32_t sum = 0;  // exact: the bands' 16-bit values, summed as integers
        for (uint32_t j = co.first; j < co.first + co.count; ++j) sum += f[i].hist[j];
        v = sum / 65535.0;
      } else {
        v = co.source == Source::kGeodesic ? f[i].geodesic_sum : (f[i].kind ? 1.0 : 0.0);
      }
      c[d] += w * v;
    }
  }
  for (size_t d = 0; d < coords_.size(); ++d) {
    const double v = total > 0 ? c[d] / total / coords_[d].range : 0.0;
    out[d] = static_cast<uint16_t>(std::lround(std::min(1.0, std::max(0.0, v)) * 65535.0));
  }
}

double CentroidBound::lower_bound(const uint16_t* a, const uint16_t* b) const {
  double sum = 0;
  for (size_t d = 0; d < step_.size(); ++d) sum += step_[d] * std::abs(static_cast<int>(a[d]) - static_cast<int>(b[d]));
  return sum - slack_;
}

void CentroidBound::scaled(const uint16_t* code, float* out) const {
  for (size_t d = 0; d < step_.size(); ++d) out[d] = static_cast<float>(step_[d] * code[d]);
}

}  // namespace topomatch
