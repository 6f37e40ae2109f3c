// The index's own copy of its signatures, packed: per feature the EMD mass, the normalised geodesic
// sum, the point/ring kind and the K, A, H histograms as the 16-bit values a saved signature holds
// (signatures are quantised when they are made, so nothing is lost), 144 bytes a feature instead of
// the ~540 of a BdlaFeature. A distance unpacks one side into feature vectors and runs the same cost
// function and EMD solver as signature_distance, so it is bit for bit the same number.
#pragma once

#include "core/huge_pages.h"
#include "match/emd.h"
#include "match/ground_distance.h"
#include "signature/signature.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace topomatch {

struct PackedFeature {
  double weight = 0;
  double geodesic_sum = 0;
  uint16_t hist[3 * kHistogramBands] = {};  // K, A, H, each value * 65535
  uint8_t kind = 0;                         // FeatureKind
};

// A signature unpacked for distance evaluation: feature vectors and masses.
struct UnpackedSignature {
  std::vector<FeatureVector> x;
  std::vector<double> w;
};

// Per-thread scratch for evaluations (the EMD solver keeps its buffers between calls).
struct DistanceScratch {
  UnpackedSignature first, other;  // entry-to-entry distances unpack both sides
  std::vector<double> cost;
  EmdSolver solver;
};

class SignatureStore {
 public:
  // Throws Error(kInvalidArgument) for a signature that is not of kind kBdla, has no features, more
  // than 65536, a non-finite or negative value, or histograms that are not quantised (every
  // signature made or loaded by the library is).
  uint32_t add(const Signature& signature);
  // Appends already validated packed features (the index loader).
  uint32_t add_packed(const PackedFeature* features, uint32_t count);

  size_t size() const { return offsets_.size() - 1; }
  uint32_t feature_count(uint32_t slot) const { return static_cast<uint32_t>(offsets_[slot + 1] - offsets_[slot]); }
  const PackedFeature* features(uint32_t slot) const { return features_.data() + offsets_[slot]; }
  size_t total_features() const { return features_.size(); }

  void unpack(uint32_t slot, UnpackedSignature& out) const;
  // EMD from `query` (rows) to entry `slot` (columns) under the ground distance `options`.
  double distance(const UnpackedSignature& query, uint32_t slot, const GroundDistanceOptions& options,
                  DistanceScratch& scratch) const;
  double distance(uint32_t a, uint32_t b, const GroundDistanceOptions& options, DistanceScratch& scratch) const;

  void reserve(size_t entries, size_t features) {
    offsets_.reserve(entries + 1);
    features_.reserve(features);
  }
  // Drops the slots from `count` on.
  void truncate(size_t count);
  // Keeps the slots listed in `keep`, in that order (slot i of the result is keep[i]).
  SignatureStore compacted(const std::vector<uint32_t>& keep) const;

  size_t feature_bytes() const { return features_.capacity() * sizeof(PackedFeature); }
  size_t bookkeeping_bytes() const { return offsets_.capacity() * sizeof(uint64_t); }

 private:
  std::vector<PackedFeature, HugePageAllocator<PackedFeature>> features_;
  std::vector<uint64_t> offsets_{0};
};

// 16-bit histogram value -> the double a Signature holds (q / 65535, from a table).
double unit_from_u16(uint16_t q);
// The inverse for a quantised value; returns false if x is not exactly q / 65535 for some q.
bool u16_from_unit(double x, uint16_t& q);

}  // namespace topomatch
