// Candidates with small centroid bounds, to start an exact search with a small radius. With FLANN
// (CMake option TOPOMATCH_WITH_FLANN) the scaled centroids live in FLANN's single kd-tree under L2;
// without it the 16-bit codes are scanned. Either way the result only seeds the search: exactness
// never depends on it, so FLANN's float arithmetic cannot cost a true neighbour.
#pragma once

#include "index/centroid_bound.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace topomatch {

class CentroidPrefilter {
 public:
  CentroidPrefilter(const CentroidBound& bound, bool use_flann);
  ~CentroidPrefilter();

  static bool flann_available();
  bool uses_flann() const;

  // Replaces the contents: codes of `count` slots (dims() each), live flags.
  void rebuild(const uint16_t* codes, const uint8_t* live, size_t count);
  // Adds slot `slot` (== number of slots added so far) with its code.
  void add(uint32_t slot, const uint16_t* code);
  void remove(uint32_t slot);

  // Up to k live slots with the smallest bounds (exactly smallest for the scan, approximately by L2
  // for FLANN). `codes`/`live` are the index's arrays (the scan reads them in place).
  std::vector<uint32_t> nearest(const uint16_t* query_code, size_t k, const uint16_t* codes, const uint8_t* live,
                                size_t count) const;

  size_t memory_bytes() const;

 private:
  struct Flann;
  const CentroidBound& bound_;
  std::unique_ptr<Flann> flann_;
};

}  // namespace topomatch
