#include "index/signature_store.h"

#include "core/error.h"

#include <array>
#include <cmath>
#include <string>

namespace topomatch {
namespace {

constexpr size_t kBands = static_cast<size_t>(kHistogramBands);

const std::array<double, 65536>& unit_table() {
  static const std::array<double, 65536> table = [] {
    std::array<double, 65536> t{};
    for (size_t q = 0; q < t.size(); ++q) t[q] = static_cast<double>(q) / 65535.0;  // dequantize_unit
    return t;
  }();
  return table;
}

PackedFeature pack(const BdlaFeature& f) {
  PackedFeature p;
  if (!std::isfinite(f.weight) || f.weight < 0)
    fail(ErrorCode::kInvalidArgument, "index: signature has a negative or non-finite feature weight");
  if (!std::isfinite(f.geodesic_sum) || f.geodesic_sum < 0 || f.geodesic_sum > 1)
    fail(ErrorCode::kInvalidArgument, "index: signature has a geodesic sum outside [0, 1]");
  if (f.kind != FeatureKind::kPoint && f.kind != FeatureKind::kRing)
    fail(ErrorCode::kInvalidArgument, "index: signature has an unknown feature kind");
  p.weight = f.weight;
  p.geodesic_sum = f.geodesic_sum;
  p.kind = static_cast<uint8_t>(f.kind);
  const std::array<double, kHistogramBands>* hists[3] = {&f.k, &f.a, &f.h};
  for (size_t h = 0; h < 3; ++h)
    for (size_t b = 0; b < kBands; ++b)
      if (!u16_from_unit((*hists[h])[b], p.hist[h * kBands + b]))
        fail(ErrorCode::kInvalidArgument,
             "index: signature histograms are not quantised (make signatures "
             "with describe_mesh or load them)");
  return p;
}

void unpack_feature(const PackedFeature& p, FeatureVector& x) {
  const auto& t = unit_table();
  x[0] = p.geodesic_sum;
  for (size_t i = 0; i < 3 * kBands; ++i) x[1 + i] = t[p.hist[i]];
  x[1 + 3 * kBands] = p.kind ? 1.0 : 0.0;
}

}  // namespace

double unit_from_u16(uint16_t q) {
  return unit_table()[q];
}

bool u16_from_unit(double x, uint16_t& q) {
  if (!(x >= 0) || x > 1) return false;
  const long r = std::lround(x * 65535.0);
  q = static_cast<uint16_t>(r);
  return unit_table()[q] == x;
}

uint32_t SignatureStore::add(const Signature& signature) {
  const BdlaSignature* b = signature.find<BdlaSignature>();
  if (!b) fail(ErrorCode::kInvalidArgument, "index: signature kind is not BDLA");
  const BdlaSignature& s = *b;
  if (s.features.empty()) fail(ErrorCode::kInvalidArgument, "index: signature has no features");
  if (s.features.size() > 65536) fail(ErrorCode::kLimitExceeded, "index: signature has more than 65536 features");
  std::vector<PackedFeature> packed;
  packed.reserve(s.features.size());
  for (const BdlaFeature& f : s.features) packed.push_back(pack(f));
  return add_packed(packed.data(), static_cast<uint32_t>(packed.size()));
}

uint32_t SignatureStore::add_packed(const PackedFeature* features, uint32_t count) {
  if (size() >= 0xFFFFFFF0u) fail(ErrorCode::kLimitExceeded, "index: too many entries");
  features_.insert(features_.end(), features, features + count);
  offsets_.push_back(features_.size());
  return static_cast<uint32_t>(size() - 1);
}

void SignatureStore::unpack(uint32_t slot, UnpackedSignature& out) const {
  const uint32_t n = feature_count(slot);
  const PackedFeature* f = features(slot);
  out.x.resize(n);
  out.w.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    unpack_feature(f[i], out.x[i]);
    out.w[i] = f[i].weight;
  }
}

double SignatureStore::distance(const UnpackedSignature& q, uint32_t slot, const GroundDistanceOptions& options,
                                DistanceScratch& s) const {
  unpack(slot, s.other);
  const size_t n = q.x.size(), m = s.other.x.size();
  s.cost.resize(n * m);
  ground_distance_matrix(q.x.data(), n, s.other.x.data(), m, options, s.cost.data());
  return s.solver.solve(q.w.data(), static_cast<uint32_t>(n), s.other.w.data(), static_cast<uint32_t>(m), s.cost.data())
      .distance;
}

double SignatureStore::distance(uint32_t a, uint32_t b, const GroundDistanceOptions& options,
                                DistanceScratch& s) const {
  unpack(a, s.first);  // the tree build's hot path: both sides unpack into reused buffers
  return distance(s.first, b, options, s);
}

void SignatureStore::truncate(size_t count) {
  if (count >= size()) return;
  features_.resize(offsets_[count]);
  offsets_.resize(count + 1);
}

SignatureStore SignatureStore::compacted(const std::vector<uint32_t>& keep) const {
  SignatureStore out;
  size_t total = 0;
  for (uint32_t slot : keep) total += feature_count(slot);
  out.features_.reserve(total);
  out.offsets_.reserve(keep.size() + 1);
  for (uint32_t slot : keep) out.add_packed(features(slot), feature_count(slot));
  return out;
}

}  // namespace topomatch
