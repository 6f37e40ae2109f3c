// A cheap lower bound of the EMD between two signatures, from their weighted centroids (Rubner,
// Tomasi & Guibas 2000, Sec. 4.3.1). Eq. 5.18 is a weighted L1 norm ||D (x - y)||_1 and both
// signatures have total mass 1, so EMD(P, Q) >= ||D (c_P - c_Q)||_1.
//
// The centroid is kept small: the bands of each 20-band histogram are summed in groups
// (|sum_i x_i| <= sum_i |x_i|, so a coarser vector still bounds from below), coordinates whose
// weight is 0 are dropped, and each coordinate is stored as 16-bit fixed point. The bound subtracts
// the largest rounding error, so it stays a bound: lower_bound(a, b) <= EMD(a, b) always. Plain L2 over
// the scaled coordinates (what FLANN computes) is <= L1, hence a (weaker) bound too.
#pragma once

#include "index/signature_store.h"
#include "match/ground_distance.h"

#include <cstdint>
#include <vector>

namespace topomatch {

class CentroidBound {
 public:
  // bands_per_group divides 20 (1, 2, 4, 5, 10, 20); throws Error(kInvalidArgument) otherwise.
  CentroidBound(const GroundDistanceOptions& options, uint32_t bands_per_group);

  uint32_t dims() const { return static_cast<uint32_t>(step_.size()); }
  uint32_t bands_per_group() const { return bands_per_group_; }

  // The code of a signature: dims() 16-bit values.
  void encode(const PackedFeature* features, uint32_t count, uint16_t* out) const;
  // <= the EMD under the options given at construction.
  double lower_bound(const uint16_t* a, const uint16_t* b) const;
  // The scaled coordinates, for an L2 search structure: ||scaled(a) - scaled(b)||_2 <= lower_bound + slack.
  void scaled(const uint16_t* code, float* out) const;

 private:
  enum class Source : uint8_t { kGeodesic, kHistogram, kKind };
  struct Coordinate {
    Source source;
    uint32_t first, count;  // histogram values (K, A, H as 0..59) summed into this coordinate
    double range;           // the sum lies in [0, range]
  };
  uint32_t bands_per_group_;
  std::vector<Coordinate> coords_;
  std::vector<double> step_;  // scale * range / 65535: one code unit in distance
  double slack_ = 0;          // sum of steps: the most rounding can have taken off
};

}  // namespace topomatch
