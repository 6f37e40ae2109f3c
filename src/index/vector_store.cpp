#include "index/vector_store.h"

#include "core/error.h"
#include "kinds/kind_table.h"
#include "signature/d2_distribution.h"
#include "signature/heat_kernel.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace topomatch {
namespace {

// The bound is compared with the search radius, so it is kept below the distance by more than the
// rounding of either side: a group sum of at most 64 values is off by under 64 ulps of the sum of
// their magnitudes, taken here as the magnitude of the sums (`scale`) with a thousandfold margin.
double shrink(double bound, double scale) {
  return std::max(0.0, bound * (1 - 1e-12) - 1e-11 * scale);
}

template <class V>
void grow(V& v, size_t more) {
  if (v.size() + more > v.capacity()) v.reserve(std::max(v.size() + more, 2 * v.capacity()));
}

size_t group_count_of(const VectorLayout& l) {
  return l.kind == SignatureKind::kHeat ? l.heat_times.size() + 1 : (l.doubles + 7) / 8;
}

// Heat: the sum of the quantiles at each time, then lambda_1 (lower_bound reads lambda_2 from the
// values). D2: sums of eight bins.
void groups_of(const VectorLayout& l, const float* f, const double* d, double* out) {
  if (l.kind == SignatureKind::kHeat) {
    const size_t times = l.heat_times.size(), per = l.floats / times;
    for (size_t t = 0; t < times; ++t) {
      double sum = 0;
      for (size_t i = 0; i < per; ++i) sum += static_cast<double>(f[t * per + i]);
      out[t] = sum;
    }
    out[times] = l.doubles > 0 ? d[0] : 0.0;
    return;
  }
  for (size_t g = 0; g * 8 < l.doubles; ++g) {
    double sum = 0;
    for (size_t i = g * 8; i < std::min<size_t>(l.doubles, g * 8 + 8); ++i) sum += d[i];
    out[g] = sum;
  }
}

}  // namespace

bool vector_store_kind(SignatureKind kind) {
  const KindEntry* k = find_kind(kind);
  return k && k->index == IndexStorage::kVectors;
}

VectorStore::VectorStore(SignatureKind kind, const DistanceOptions& options) : options_(options) {
  if (!vector_store_kind(kind))
    fail(ErrorCode::kInvalidArgument, std::string("index: no vector store for ") + signature_kind_name(kind));
  layout_.kind = kind;
  if (kind == SignatureKind::kHeat) check_heat_distance_options(options.heat);
}

void VectorStore::set_layout(const VectorLayout& layout) {
  const bool heat = layout.kind == SignatureKind::kHeat;
  bool ok = layout.kind == layout_.kind;
  if (heat) {
    const size_t t = layout.heat_times.size();
    ok = ok && t >= 1 && t <= kMaxHeatTimes && layout.floats % t == 0 && layout.floats / t >= 1 &&
         layout.floats / t <= kMaxHeatQuantiles && layout.doubles <= kMaxHeatSpectrum;
    for (size_t i = 0; ok && i < t; ++i)
      ok = std::isfinite(layout.heat_times[i]) && layout.heat_times[i] > 0 &&
           (i == 0 || layout.heat_times[i] > layout.heat_times[i - 1]);
  } else {
    ok = ok && layout.floats == 0 && layout.doubles >= 1 && layout.doubles <= 4096 && layout.heat_times.empty();
  }
  if (!ok) fail(ErrorCode::kCorruptData, "index: bad vector layout");
  layout_ = layout;
  has_layout_ = true;
}

VectorQuery VectorStore::pack(const Signature& s) const {
  if (s.kind() != layout_.kind)
    fail(ErrorCode::kInvalidArgument, std::string("index holds ") + signature_kind_name(layout_.kind) +
                                          " signatures; this one is " + signature_kind_name(s.kind()));
  VectorLayout l;
  l.kind = s.kind();
  VectorQuery q;
  if (const HeatSignature* heat = s.find<HeatSignature>()) {
    const HeatSignature& h = *heat;
    if (h.times.empty() || h.quantiles.empty() || h.quantiles.size() % h.times.size() != 0)
      fail(ErrorCode::kInvalidArgument, "index: heat signature has no descriptor");
    l.floats = static_cast<uint32_t>(h.quantiles.size());
    l.doubles = static_cast<uint32_t>(h.spectrum.size());
    l.heat_times = h.times;
    q.f.resize(h.quantiles.size());
    for (size_t i = 0; i < h.quantiles.size(); ++i) {
      q.f[i] = static_cast<float>(h.quantiles[i]);
      if (!std::isfinite(h.quantiles[i]) || static_cast<double>(q.f[i]) != h.quantiles[i])
        fail(ErrorCode::kInvalidArgument, "index: heat signature values must be finite and rounded to float");
    }
    q.d = h.spectrum;
  } else {
    const D2Signature& d2 = s.as<D2Signature>();
    if (d2.histogram.empty()) fail(ErrorCode::kInvalidArgument, "index: D2 signature has no histogram");
    l.doubles = static_cast<uint32_t>(d2.histogram.size());
    q.d = d2.histogram;
  }
  for (double x : q.d)
    if (!std::isfinite(x)) fail(ErrorCode::kInvalidArgument, "index: signature has a non-finite value");
  if (has_layout_ && !(l == layout_)) {
    const bool heat = s.kind() == SignatureKind::kHeat;
    const bool old_form = heat && (l.doubles == 0) != (layout_.doubles == 0);
    fail(ErrorCode::kInvalidArgument,
         old_form ? std::string("index: one heat descriptor has a spectrum and one has none (saved before format "
                                "version 3): describe the older mesh again")
         : heat   ? "index: the heat signature's times, quantile or eigenvalue counts differ from the index's (" +
                      std::to_string(l.floats) + " values, " + std::to_string(l.doubles) + " eigenvalues against " +
                      std::to_string(layout_.floats) + ", " + std::to_string(layout_.doubles) + ")"
                : "index: the D2 histogram has " + std::to_string(l.doubles) + " bins, the index's " +
                      std::to_string(layout_.doubles));
  }
  // The first signature's own layout is the store's.
  const VectorLayout& use = has_layout_ ? layout_ : l;
  q.groups.resize(group_count_of(use));
  groups_of(use, q.f.data(), q.d.data(), q.groups.data());
  return q;
}

size_t VectorStore::group_count() const {
  return group_count_of(layout_);
}

uint32_t VectorStore::add(const Signature& s) {
  const VectorQuery q = pack(s);
  if (!has_layout_) {
    VectorLayout l;
    l.kind = s.kind();
    l.floats = static_cast<uint32_t>(q.f.size());
    l.doubles = static_cast<uint32_t>(q.d.size());
    if (const HeatSignature* h = s.find<HeatSignature>()) l.heat_times = h->times;
    layout_ = l;
    has_layout_ = true;
  }
  return add_packed(q.f.data(), q.d.data());
}

uint32_t VectorStore::add_packed(const float* f, const double* d) {
  if (!has_layout_) fail(ErrorCode::kInternal, "index: vector store has no layout");
  if (count_ >= 0xFFFFFFF0u) fail(ErrorCode::kLimitExceeded, "index: too many entries");
  const size_t groups = group_count();
  // Grow all three first (geometrically: an exact reserve per entry would copy the whole store
  // each time), so a failed allocation leaves the store as it was.
  grow(f_, layout_.floats);
  grow(d_, layout_.doubles);
  grow(g_, groups);
  f_.insert(f_.end(), f, f + layout_.floats);
  d_.insert(d_.end(), d, d + layout_.doubles);
  g_.resize(g_.size() + groups);
  groups_of(layout_, f, d, g_.data() + g_.size() - groups);
  return static_cast<uint32_t>(count_++);
}

double VectorStore::distance_values(const float* fa, const double* da, const float* fb, const double* db) const {
  if (layout_.kind == SignatureKind::kHeat)
    return heat_kernel_distance_values(fa, fb, layout_.floats, da, db, layout_.doubles, options_.heat.spectrum_weight);
  return d2_distance_values(da, db, layout_.doubles);
}

double VectorStore::distance(const VectorQuery& q, uint32_t slot) const {
  return distance_values(q.f.data(), q.d.data(), floats(slot), doubles(slot));
}

double VectorStore::distance(uint32_t a, uint32_t b) const {
  return distance_values(floats(a), doubles(a), floats(b), doubles(b));
}

double VectorStore::lower_bound(const VectorQuery& q, uint32_t slot) const {
  const size_t groups = group_count();
  const double* g = g_.data() + static_cast<size_t>(slot) * groups;
  if (layout_.kind == SignatureKind::kHeat) {
    const size_t times = layout_.heat_times.size();
    double sum = 0, scale = 0;
    for (size_t t = 0; t < times; ++t) {
      sum += std::abs(q.groups[t] - g[t]);
      scale += std::abs(q.groups[t]) + std::abs(g[t]);
    }
    double bound = sum / static_cast<double>(layout_.floats);
    if (layout_.doubles > 0 && options_.heat.spectrum_weight > 0) {
      const double d1 = q.groups[times] - g[times];
      const double d2 = layout_.doubles > 1 ? (q.d[1] - doubles(slot)[1]) / 2 : 0.0;
      bound += options_.heat.spectrum_weight * std::sqrt(d1 * d1 + d2 * d2);
    }
    return shrink(bound, scale / static_cast<double>(layout_.floats));
  }
  double sum = 0, scale = 0;
  for (size_t i = 0; i < groups; ++i) {
    sum += std::abs(q.groups[i] - g[i]);
    scale += std::abs(q.groups[i]) + std::abs(g[i]);
  }
  return shrink(sum, scale);
}

void VectorStore::truncate(size_t count) {
  if (count >= count_) return;
  f_.resize(count * layout_.floats);
  d_.resize(count * layout_.doubles);
  g_.resize(count * group_count());
  count_ = count;
}

void VectorStore::reserve(size_t entries) {
  f_.reserve(entries * layout_.floats);
  d_.reserve(entries * layout_.doubles);
  g_.reserve(entries * group_count());
}

VectorStore VectorStore::compacted(const std::vector<uint32_t>& keep) const {
  VectorStore out(layout_.kind, options_);
  out.layout_ = layout_;
  out.has_layout_ = has_layout_;
  out.reserve(keep.size());
  for (uint32_t slot : keep) out.add_packed(floats(slot), doubles(slot));
  return out;
}

}  // namespace topomatch
