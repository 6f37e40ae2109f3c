// The index's own copy of signatures of the fixed-length metric kinds, packed in flat arrays: the
// heat kind's log HKS quantiles as the floats its saved form keeps (signatures are rounded to float
// when they are made, so nothing is lost) and its eigenvalues as doubles, and D2's histogram as
// doubles. Every entry of one store has the same layout (the first entry's, or the loaded file's);
// the distance is the kind's own (heat_kernel.h, d2_distribution.h) on the same values in the same
// order, so it is bit for bit what signature_distance returns.
//
// A lower bound for the search: per entry a few group sums of its values. For an L1 term
// |sum_g a - sum_g b| <= sum_g |a - b|, and for the spectrum's L2 term the first two scaled
// eigenvalues alone are a lower bound of the whole norm.
#pragma once

#include "core/huge_pages.h"
#include "kinds/signature_distance.h"
#include "signature/signature.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace topomatch {

// What every entry of a store holds.
struct VectorLayout {
  SignatureKind kind = SignatureKind::kHeat;
  uint32_t floats = 0;             // heat: times x quantiles log HKS values; D2: 0
  uint32_t doubles = 0;            // heat: the eigenvalues kept; D2: the histogram's bins
  std::vector<double> heat_times;  // heat: the diffusion times every entry shares; D2: empty
  bool operator==(const VectorLayout& o) const {
    return kind == o.kind && floats == o.floats && doubles == o.doubles && heat_times == o.heat_times;
  }
};

// A query (or any signature) in the store's layout, with its lower-bound groups.
struct VectorQuery {
  std::vector<float> f;
  std::vector<double> d;
  std::vector<double> groups;
};

// Whether the index can keep signatures of `kind` in a VectorStore (heat and D2).
bool vector_store_kind(SignatureKind kind);

class VectorStore {
 public:
  // kind must satisfy vector_store_kind; the options' field of that kind is checked and kept.
  VectorStore(SignatureKind kind, const DistanceOptions& options);

  SignatureKind kind() const { return layout_.kind; }
  const VectorLayout& layout() const { return layout_; }
  bool has_layout() const { return has_layout_; }
  // For the loader: the layout of the saved entries. Throws Error(kCorruptData) when it is not one
  // the kind can have.
  void set_layout(const VectorLayout& layout);

  // Packs a signature in the store's layout (the first one sets it). Throws Error(kInvalidArgument)
  // for another kind, another layout (other times, quantile or spectrum counts, bins), a
  // non-finite value, or HKS values not rounded to float (every signature made or loaded by the
  // library is).
  VectorQuery pack(const Signature& signature) const;
  uint32_t add(const Signature& signature);
  // Appends packed values (the loader, the index's staging); values must be the layout's sizes.
  uint32_t add_packed(const float* f, const double* d);

  size_t size() const { return count_; }
  const float* floats(uint32_t slot) const { return f_.data() + static_cast<size_t>(slot) * layout_.floats; }
  const double* doubles(uint32_t slot) const { return d_.data() + static_cast<size_t>(slot) * layout_.doubles; }

  double distance(const VectorQuery& query, uint32_t slot) const;
  double distance(uint32_t a, uint32_t b) const;
  // At most distance(query, slot), cheaply.
  double lower_bound(const VectorQuery& query, uint32_t slot) const;

  void truncate(size_t count);
  VectorStore compacted(const std::vector<uint32_t>& keep) const;
  void reserve(size_t entries);

  size_t value_bytes() const { return f_.capacity() * sizeof(float) + d_.capacity() * sizeof(double); }
  size_t bound_bytes() const { return g_.capacity() * sizeof(double); }

 private:
  size_t group_count() const;
  double distance_values(const float* fa, const double* da, const float* fb, const double* db) const;

  VectorLayout layout_;
  bool has_layout_ = false;
  DistanceOptions options_;
  size_t count_ = 0;
  // Huge pages: a query reads entries at random, and with 4 KB pages most reads also miss the TLB.
  std::vector<float, HugePageAllocator<float>> f_;
  std::vector<double, HugePageAllocator<double>> d_;
  std::vector<double, HugePageAllocator<double>> g_;  // group_count() lower-bound sums per entry
};

}  // namespace topomatch
