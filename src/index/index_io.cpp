#include "index/index_io.h"

#include "core/byte_io.h"
#include "core/checksum.h"
#include "core/error.h"
#include "core/file_io.h"
#include "index/centroid_prefilter.h"
#include "index/signature_list.h"
#include "kinds/kind_table.h"
#include "kinds/signature_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace topomatch {
namespace {

constexpr char kMagic[4] = {'T', 'M', 'I', 'X'};
constexpr uint16_t kByteOrderMark = 0x0102;
constexpr size_t kHeaderBytes = 144;
constexpr size_t kSlotBytes = 16;
constexpr size_t kFeatureBytes = 8 + 8 + 2 + 3 * kHistogramBands * 2;
constexpr size_t kNodeBytes = 28;
constexpr size_t kLeafBytes = 4;
constexpr size_t kLeafEntryBytes = 8;

// A feature record (kFeatureBytes): little-endian f64 weight, f64 geodesic sum, u8 kind, u8 0,
// 60 u16. On a little-endian host these are plain copies; elsewhere the bytes are swapped.
constexpr bool kLittleEndianHost = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

template <class T>
void put_le(uint8_t* out, T v) {
  std::memcpy(out, &v, sizeof(T));
  if (!kLittleEndianHost) std::reverse(out, out + sizeof(T));
}
template <class T>
T get_le(const uint8_t* in) {
  uint8_t b[sizeof(T)];
  std::memcpy(b, in, sizeof(T));
  if (!kLittleEndianHost) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

void put_feature(uint8_t* out, const PackedFeature& f) {
  put_le(out, f.weight);
  put_le(out + 8, f.geodesic_sum);
  out[16] = f.kind;
  out[17] = 0;
  if (kLittleEndianHost) {
    std::memcpy(out + 18, f.hist, sizeof(f.hist));
  } else {
    for (size_t i = 0; i < 3 * kHistogramBands; ++i) put_le(out + 18 + 2 * i, f.hist[i]);
  }
}

// Returns false on a non-zero reserved byte.
bool get_feature(const uint8_t* in, PackedFeature& f) {
  f.weight = get_le<double>(in);
  f.geodesic_sum = get_le<double>(in + 8);
  f.kind = in[16];
  if (kLittleEndianHost) {
    std::memcpy(f.hist, in + 18, sizeof(f.hist));
  } else {
    for (size_t i = 0; i < 3 * kHistogramBands; ++i) f.hist[i] = get_le<uint16_t>(in + 18 + 2 * i);
  }
  return in[17] == 0;
}

// Little-endian output in 1 MB pieces to a sink, with the running CRC-32C, so a large index is
// written to its file without first being built in memory.
class Emitter {
 public:
  using Sink = std::function<void(const uint8_t*, size_t)>;
  explicit Emitter(Sink sink) : sink_(std::move(sink)) { buf_.reserve(kChunk); }
  void bytes(const void* p, size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    crc_ = crc32c(b, n, crc_);
    buf_.insert(buf_.end(), b, b + n);
    if (buf_.size() >= kChunk) flush();
  }
  void u8(uint8_t v) { bytes(&v, 1); }
  void u16(uint16_t v) { le(v); }
  void u32(uint32_t v) { le(v); }
  void u64(uint64_t v) { le(v); }
  void f32(float v) { le(v); }
  void f64(double v) { le(v); }
  // Appends the CRC of everything so far and flushes.
  void finish() {
    uint8_t c[4];
    put_le(c, crc_);
    buf_.insert(buf_.end(), c, c + 4);
    flush();
  }

 private:
  static constexpr size_t kChunk = size_t(1) << 20;
  template <class T>
  void le(T v) {
    uint8_t b[sizeof(T)];
    put_le(b, v);
    bytes(b, sizeof(T));
  }
  void flush() {
    if (!buf_.empty()) sink_(buf_.data(), buf_.size());
    buf_.clear();
  }
  Sink sink_;
  std::vector<uint8_t> buf_;
  uint32_t crc_ = 0;
};

[[noreturn]] void corrupt(const std::string& what) {
  fail(ErrorCode::kCorruptData, "index: " + what);
}

}  // namespace

struct IndexCodec {
  // Version 4: the distance parameters of the index's kind (KindEntry::distance_parameters).
  static std::vector<double> list_parameters(const SignatureIndex& ix) {
    const KindEntry& entry = kind_entry(ix.options_.kind);
    return entry.distance_parameters ? entry.distance_parameters(ix.options_.distance) : std::vector<double>{};
  }

  // Format version 3, the filter-and-refine kinds (index_io.h): the filter index's saved form and
  // each entry's own signature, by increasing id.
  static constexpr size_t kRefineHeaderBytes = 104;

  static std::vector<uint64_t> refine_ids(const SignatureIndex& ix) {
    std::vector<uint64_t> ids;
    ids.reserve(ix.refined_.size());
    for (const auto& entry : ix.refined_) ids.push_back(entry.first);
    std::sort(ids.begin(), ids.end());
    return ids;
  }

  // The caller holds the reader lock.
  static size_t refine_size(const SignatureIndex& ix) {
    size_t n = kRefineHeaderBytes + serialized_index_size(*ix.filter_) + 4;
    for (const auto& entry : ix.refined_) n += 12 + serialized_signature_size(entry.second);
    return n;
  }

  static std::string refine_save(const SignatureIndex& ix) {
    std::string out;
    out.reserve(refine_size(ix));
    const std::string filter = serialize_index(*ix.filter_);
    Emitter w([&](const uint8_t* p, size_t n) { out.append(reinterpret_cast<const char*>(p), n); });
    w.bytes(kMagic, 4);
    w.u16(3);
    w.u16(kByteOrderMark);
    w.u32(static_cast<uint32_t>(ix.options_.kind));
    w.u32(static_cast<uint32_t>(ix.filter_->options().kind));
    w.u32(ix.options_.refine_factor);
    w.u32(0);
    const DistanceOptions& d = ix.options_.distance;
    for (double x : {d.bdla.w_geodesic, d.bdla.w_curvature, d.bdla.w_area, d.bdla.w_distance, d.bdla.kind_penalty,
                     d.strings.alpha, d.fused.strings_weight, d.fused.heat_exponent})
      w.f64(x);
    w.u64(ix.refined_.size());
    w.u64(filter.size());
    w.bytes(filter.data(), filter.size());
    for (uint64_t id : refine_ids(ix)) {
      const std::string sig = serialize_signature(ix.refined_.at(id));
      w.u64(id);
      w.u32(static_cast<uint32_t>(sig.size()));
      w.bytes(sig.data(), sig.size());
    }
    w.finish();
    return out;
  }

  static SignatureIndex refine_load(const uint8_t* data, size_t size) {
    ByteReader r(data, size, "index");
    r.need(kRefineHeaderBytes + 4);
    if (crc32c(data, size - 4) != static_cast<uint32_t>(get_le<uint32_t>(data + size - 4)))
      corrupt("checksum mismatch");
    r.take(8);  // magic, version, byte order: checked by load
    const uint32_t kind = r.u32(), filter_kind = r.u32();
    const KindEntry* entry = find_kind(static_cast<SignatureKind>(kind));
    if (!entry || entry->index != IndexStorage::kRefine || static_cast<uint32_t>(entry->filter_kind) != filter_kind)
      fail(ErrorCode::kVersionMismatch, "index: signature kind " + std::to_string(kind) + " filtered by kind " +
                                            std::to_string(filter_kind) +
                                            " is not one this library indexes in format version 3");
    const uint32_t refine_factor = r.u32();
    if (r.u32() != 0) fail(ErrorCode::kMalformed, "index: reserved header bytes are not zero");
    double v[8];
    for (double& x : v) x = r.f64();
    const uint64_t n = r.u64(), filter_bytes = r.u64();
    if (filter_bytes > r.remaining() - 4) corrupt("the filter index runs past the file");
    const uint8_t* filter_data = r.take(static_cast<size_t>(filter_bytes));
    // The filter index is of an exact kind (version 1, 2 or 4), never itself filtered: refused
    // before loading it, so that a forged file nesting version 3 files in each other cannot recurse
    // as deep as it nests them (2 MB of them overflowed the stack).
    if (filter_bytes >= 6 && get_le<uint16_t>(filter_data + 4) == 3) corrupt("the filter index is itself filtered");
    SignatureIndex filter = load(filter_data, static_cast<size_t>(filter_bytes));
    if (static_cast<uint32_t>(filter.options().kind) != filter_kind) corrupt("the filter index is of another kind");
    if (n != filter.size() || n > (r.remaining() - 4) / 12) corrupt("entry count does not match the filter index");
    IndexOptions o = filter.options();
    o.kind = static_cast<SignatureKind>(kind);
    o.refine_factor = refine_factor;
    o.distance.bdla.w_geodesic = v[0];
    o.distance.bdla.w_curvature = v[1];
    o.distance.bdla.w_area = v[2];
    o.distance.bdla.w_distance = v[3];
    o.distance.bdla.kind_penalty = v[4];
    o.distance.strings.alpha = v[5];
    o.distance.fused.strings_weight = v[6];
    o.distance.fused.heat_exponent = v[7];
    SignatureIndex ix(o);  // checks the options (Error(kInvalidArgument) -> malformed below)
    ix.filter_ = std::make_unique<SignatureIndex>(std::move(filter));
    ix.refined_.reserve(static_cast<size_t>(n));
    for (uint64_t i = 0; i < n; ++i) {
      const size_t at = r.offset();
      r.need(12);
      const uint64_t id = r.u64();
      const uint32_t length = r.u32();
      if (length > r.remaining() - 4) corrupt("entry at byte " + std::to_string(at) + " runs past the file");
      Signature s = deserialize_signature(r.take(length), length);
      if (s.kind() != o.kind) corrupt("entry " + std::to_string(id) + " is of another kind");
      if (!ix.filter_->contains(id)) corrupt("entry " + std::to_string(id) + " is not in the filter index");
      if (!ix.refined_.emplace(id, std::move(s)).second) corrupt("repeated id " + std::to_string(id));
    }
    if (r.remaining() != 4) fail(ErrorCode::kMalformed, "index: trailing bytes");
    return ix;
  }

  // Bytes the saved form takes.
  static size_t saved_size(const SignatureIndex& ix, bool& labels, size_t& label_bytes, size_t& leaf_entries) {
    labels = !ix.labels_.empty();
    label_bytes = 0;
    if (labels)
      for (size_t s = 0; s < ix.ids_.size(); ++s) label_bytes += 2 + (s < ix.labels_.size() ? ix.labels_[s].size() : 0);
    leaf_entries = 0;
    for (const auto& leaf : ix.tree_.leaves()) leaf_entries += leaf.size();
    const size_t payload = ix.vectors_ ? ix.vectors_->layout().heat_times.size() * 8 +
                                             ix.ids_.size() * (4 * size_t(ix.vectors_->layout().floats) +
                                                               8 * size_t(ix.vectors_->layout().doubles))
                           : ix.list_ ? 8 * list_parameters(ix).size() + ix.list_->total_saved_bytes()
                                      : ix.store_.total_features() * kFeatureBytes;
    return kHeaderBytes + ix.ids_.size() * kSlotBytes + payload + ix.tree_.nodes().size() * kNodeBytes +
           ix.tree_.leaves().size() * kLeafBytes + leaf_entries * kLeafEntryBytes + label_bytes + 4;
  }

  static size_t size(const SignatureIndex& ix) {
    std::shared_lock<std::shared_mutex> lock(ix.mutex_);
    if (ix.filter_) return refine_size(ix);
    bool labels;
    size_t label_bytes, leaf_entries;
    return saved_size(ix, labels, label_bytes, leaf_entries);
  }

  static std::string save(const SignatureIndex& ix) {
    std::shared_lock<std::shared_mutex> lock(ix.mutex_);
    if (ix.filter_) return refine_save(ix);
    bool labels;
    size_t label_bytes, leaf_entries;
    std::string out;
    out.reserve(saved_size(ix, labels, label_bytes, leaf_entries));
    emit(ix, [&](const uint8_t* p, size_t n) { out.append(reinterpret_cast<const char*>(p), n); });
    return out;
  }

  static void save_file(const SignatureIndex& ix, const std::string& path) {
    std::shared_lock<std::shared_mutex> lock(ix.mutex_);
    AtomicFileWriter file(path);
    if (ix.filter_) {
      const std::string bytes = refine_save(ix);
      file.write(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    } else {
      emit(ix, [&](const uint8_t* p, size_t n) { file.write(p, n); });
    }
    file.commit();
  }

  // The caller holds the reader lock.
  static void emit(const SignatureIndex& ix, Emitter::Sink sink) {
    bool labels;
    size_t label_bytes, leaf_entries;
    saved_size(ix, labels, label_bytes, leaf_entries);
    Emitter w(std::move(sink));
    w.bytes(kMagic, 4);
    const VectorStore* vs = ix.vectors_.get();
    const SignatureList* list = ix.list_.get();
    // BDLA indexes keep format version 1, so that older libraries still read them.
    w.u16(vs ? 2 : list ? 4 : 1);
    w.u16(kByteOrderMark);
    w.u32(static_cast<uint32_t>(ix.options_.kind));
    if (vs) {
      const VectorLayout& l = vs->layout();
      w.u32(l.floats);
      w.u32(l.doubles);
      w.u32(static_cast<uint32_t>(l.heat_times.size()));
      w.f64(l.kind == SignatureKind::kHeat ? ix.options_.distance.heat.spectrum_weight : 0.0);
      for (int i = 0; i < 3; ++i) w.u64(0);
    } else if (list) {
      // The bytes of the kind's distance parameters, written after the header.
      w.u32(static_cast<uint32_t>(8 * list_parameters(ix).size()));
      for (int i = 0; i < 5; ++i) w.u64(0);
    } else {
      w.u32(kHistogramBands);
      const GroundDistanceOptions& gd = ix.options_.distance.bdla;
      for (double v : {gd.w_geodesic, gd.w_curvature, gd.w_area, gd.w_distance, gd.kind_penalty}) w.f64(v);
    }
    w.u32(ix.options_.leaf_size);
    w.u32(ix.options_.bands_per_group);
    w.u64(ix.options_.seed);
    w.f64(ix.options_.max_dead_fraction);
    w.u64(ix.ids_.size());
    w.u64(vs ? 0 : list ? list->total_saved_bytes() : ix.store_.total_features());
    w.u64(ix.tree_.nodes().size());
    w.u64(ix.tree_.leaves().size());
    w.u64(leaf_entries);
    w.u64(labels ? label_bytes : 0);
    w.u64(ix.built_count_);
    w.u64(0);
    if (vs)
      for (double t : vs->layout().heat_times) w.f64(t);
    if (list)
      for (double p : list_parameters(ix)) w.f64(p);
    for (size_t s = 0; s < ix.ids_.size(); ++s) {
      w.u64(ix.ids_[s]);
      w.u32(vs     ? 1
            : list ? list->saved_bytes(static_cast<uint32_t>(s))
                   : ix.store_.feature_count(static_cast<uint32_t>(s)));
      w.u8(ix.live_[s]);
      w.u8(0), w.u8(0), w.u8(0);
    }
    if (vs) {
      const VectorLayout& l = vs->layout();
      for (size_t s = 0; s < ix.ids_.size(); ++s) {
        const float* f = vs->floats(static_cast<uint32_t>(s));
        const double* d = vs->doubles(static_cast<uint32_t>(s));
        for (uint32_t i = 0; i < l.floats; ++i) w.f32(f[i]);
        for (uint32_t i = 0; i < l.doubles; ++i) w.f64(d[i]);
      }
    } else if (list) {
      for (size_t s = 0; s < ix.ids_.size(); ++s) {
        const std::string bytes = serialize_signature(list->signature(static_cast<uint32_t>(s)));
        if (bytes.size() != list->saved_bytes(static_cast<uint32_t>(s)))
          fail(ErrorCode::kInternal, "index: a signature's saved form is not the size its kind said");
        w.bytes(bytes.data(), bytes.size());
      }
    } else {
      uint8_t record[kFeatureBytes];
      for (size_t s = 0; s < ix.ids_.size(); ++s) {
        const PackedFeature* f = ix.store_.features(static_cast<uint32_t>(s));
        for (uint32_t i = 0; i < ix.store_.feature_count(static_cast<uint32_t>(s)); ++i) {
          put_feature(record, f[i]);
          w.bytes(record, kFeatureBytes);
        }
      }
    }
    for (const VpNode& n : ix.tree_.nodes()) {
      w.u32(n.vantage);
      w.u32(n.child[0]);
      w.u32(n.child[1]);
      w.f32(n.lo[0]), w.f32(n.lo[1]), w.f32(n.hi[0]), w.f32(n.hi[1]);
    }
    for (const auto& leaf : ix.tree_.leaves()) w.u32(static_cast<uint32_t>(leaf.size()));
    for (const auto& leaf : ix.tree_.leaves())
      for (const VpLeafEntry& e : leaf) w.u32(e.slot), w.f32(e.parent_distance);
    if (labels)
      for (size_t s = 0; s < ix.ids_.size(); ++s) {
        const std::string empty;
        const std::string& l = s < ix.labels_.size() ? ix.labels_[s] : empty;
        w.u16(static_cast<uint16_t>(l.size()));
        w.bytes(l.data(), l.size());
      }
    w.finish();
  }

  static SignatureIndex load(const uint8_t* data, size_t size) {
    if (!data && size) fail(ErrorCode::kInvalidArgument, "index: null data");
    ByteReader r(data, size, "index");
    r.need(kHeaderBytes + 4);
    char magic[4];
    for (char& c : magic) c = static_cast<char>(r.u8());
    if (std::memcmp(magic, kMagic, 4) != 0) fail(ErrorCode::kMalformed, "index: not a topomatch index (bad magic)");
    const uint16_t version = r.u16();
    if (version == 0 || version > kIndexFormatVersion)
      fail(ErrorCode::kVersionMismatch, "index format version " + std::to_string(version) +
                                            " is not supported (this library reads 1.." +
                                            std::to_string(kIndexFormatVersion) + ")");
    if (r.u16() != kByteOrderMark) fail(ErrorCode::kVersionMismatch, "index: written with another byte order");
    if (version == 3) {
      try {
        return refine_load(data, size);
      } catch (const Error& e) {
        if (e.code() == ErrorCode::kInvalidArgument) fail(ErrorCode::kMalformed, std::string(e.what()));
        throw;
      }
    }
    const uint32_t kind = r.u32();
    // Version 1 holds BDLA signatures; version 2 the vector kinds (heat, D2); version 4 the kinds
    // kept as whole signatures (TreeSha).
    const bool vector_kind = vector_store_kind(static_cast<SignatureKind>(kind));
    const bool list_kind = signature_list_kind(static_cast<SignatureKind>(kind));
    if (version == 1 ? kind != static_cast<uint32_t>(SignatureKind::kBdla) : version == 2 ? !vector_kind : !list_kind)
      fail(ErrorCode::kVersionMismatch, "index: signature kind " + std::to_string(kind) +
                                            " is not one this library indexes in format version " +
                                            std::to_string(version));
    const uint32_t stored_crc = static_cast<uint32_t>(data[size - 4]) | static_cast<uint32_t>(data[size - 3]) << 8 |
                                static_cast<uint32_t>(data[size - 2]) << 16 |
                                static_cast<uint32_t>(data[size - 1]) << 24;
    IndexOptions o;
    o.kind = static_cast<SignatureKind>(kind);
    VectorLayout layout;
    layout.kind = o.kind;
    uint32_t time_count = 0, option_bytes = 0;
    if (vector_kind) {
      layout.floats = r.u32();
      layout.doubles = r.u32();
      time_count = r.u32();
      const double weight = r.f64();
      if (o.kind == SignatureKind::kHeat) o.distance.heat.spectrum_weight = weight;
      if (r.u64() | r.u64() | r.u64() || (o.kind != SignatureKind::kHeat && weight != 0))
        fail(ErrorCode::kMalformed, "index: reserved header bytes are not zero");
      if (time_count > kMaxHeatTimes || layout.floats > 4096 || layout.doubles > 4096)
        corrupt("vector layout out of range");
    } else if (list_kind) {
      option_bytes = r.u32();
      if (r.u64() | r.u64() | r.u64() | r.u64() | r.u64())
        fail(ErrorCode::kMalformed, "index: reserved header bytes are not zero");
    } else {
      if (r.u32() != static_cast<uint32_t>(kHistogramBands))
        fail(ErrorCode::kVersionMismatch, "index: other band count");
      o.distance.bdla.w_geodesic = r.f64();
      o.distance.bdla.w_curvature = r.f64();
      o.distance.bdla.w_area = r.f64();
      o.distance.bdla.w_distance = r.f64();
      o.distance.bdla.kind_penalty = r.f64();
    }
    o.leaf_size = r.u32();
    o.bands_per_group = r.u32();
    o.seed = r.u64();
    o.max_dead_fraction = r.f64();
    const uint64_t n = r.u64(), features = r.u64(), node_count = r.u64(), leaf_count = r.u64(), leaf_entries = r.u64(),
                   label_bytes = r.u64(), built = r.u64(), flags = r.u64();
    if (flags != 0) fail(ErrorCode::kMalformed, "index: unknown flags");
    // Every section's size against the bytes present, before allocating (each count alone is
    // bounded first so the products cannot overflow).
    const uint64_t body = size - kHeaderBytes - 4;
    for (uint64_t c : {n, features, node_count, leaf_count, leaf_entries, label_bytes})
      if (c > body) fail(ErrorCode::kTruncated, "index: a section count exceeds the file size");
    if (vector_kind && features != 0) corrupt("a vector index with features");
    const uint64_t entry_bytes = 4 * uint64_t(layout.floats) + 8 * uint64_t(layout.doubles);
    // Version 4's "features" are the signatures' bytes.
    const uint64_t feature_bytes = list_kind ? 1 : kFeatureBytes;
    const uint64_t need = n * kSlotBytes + features * feature_bytes + 8 * uint64_t(time_count) + option_bytes +
                          n * entry_bytes + node_count * kNodeBytes + leaf_count * kLeafBytes +
                          leaf_entries * kLeafEntryBytes + label_bytes;
    if (need > body)
      fail(ErrorCode::kTruncated,
           "index: " + std::to_string(body) + " bytes of data, the header needs " + std::to_string(need));
    if (need < body) fail(ErrorCode::kMalformed, "index: trailing bytes after the data");
    if (crc32c(data, size - 4) != stored_crc) corrupt("checksum mismatch");
    if (n > 0xFFFFFFF0u) corrupt("too many entries");
    if (list_kind) {  // the kind's distance parameters, right after the header
      const KindEntry& entry = kind_entry(o.kind);
      if (option_bytes % 8 != 0 || option_bytes > 8 * 64) corrupt("distance parameters out of range");
      std::vector<double> parameters(option_bytes / 8);
      for (double& p : parameters) p = r.f64();
      if (!entry.set_distance_parameters) {
        if (!parameters.empty())
          fail(ErrorCode::kVersionMismatch, "index: the file has " + std::to_string(parameters.size()) + " " +
                                                signature_kind_name(o.kind) +
                                                " distance parameters; this library's distance of the kind has none");
      } else {
        try {
          entry.set_distance_parameters(o.distance, parameters);
        } catch (const Error& e) {
          corrupt(std::string("stored distance parameters: ") + e.what());
        }
      }
    }

    SignatureIndex ix = [&] {
      try {
        return SignatureIndex(o);
      } catch (const Error& e) {
        corrupt(std::string("stored options: ") + e.what());
      }
    }();
    if (vector_kind) {
      layout.heat_times.resize(time_count);
      for (double& t : layout.heat_times) t = r.f64();
      // An index that never held an entry has no layout yet (all zero): it saves and loads as such.
      const bool no_layout = layout.floats == 0 && layout.doubles == 0 && time_count == 0;
      if (no_layout && n != 0) corrupt("entries without a vector layout");
      try {
        if (!no_layout) ix.vectors_->set_layout(layout);
      } catch (const Error& e) {
        corrupt(e.what());
      }
    }
    std::vector<uint32_t> counts(n);
    ix.ids_.resize(n);
    ix.live_.resize(n);
    uint64_t total = 0;
    for (uint64_t s = 0; s < n; ++s) {
      ix.ids_[s] = r.u64();
      counts[s] = r.u32();
      ix.live_[s] = r.u8();
      if (r.u8() | r.u8() | r.u8()) fail(ErrorCode::kMalformed, "index: reserved bytes are not zero");
      if (list_kind ? counts[s] < kSignatureHeaderBytes + 4
                    : counts[s] == 0 || counts[s] > 65536 || (vector_kind && counts[s] != 1))
        corrupt("entry with " + std::to_string(counts[s]) + (list_kind ? " signature bytes" : " features"));
      if (ix.live_[s] > 1) corrupt("bad live flag");
      total += counts[s];
    }
    if (!vector_kind && total != features)
      corrupt(list_kind ? "signature lengths do not add up" : "feature counts do not add up");
    std::vector<PackedFeature> packed;
    if (vector_kind) {
      ix.vectors_->reserve(n);
      std::vector<float> f(layout.floats);
      std::vector<double> d(layout.doubles);
      for (uint64_t s = 0; s < n; ++s) {
        for (float& x : f)
          if (!std::isfinite(x = r.f32())) corrupt("non-finite value");
        for (double& x : d)
          if (!std::isfinite(x = r.f64())) corrupt("non-finite value");
        ix.vectors_->add_packed(f.data(), d.data());
      }
    } else if (list_kind) {
      // Each entry through its kind's reader (its own header and checksum), then the list's checks.
      ix.list_->reserve(n);
      for (uint64_t s = 0; s < n; ++s) {
        const std::string at = "entry at byte " + std::to_string(r.offset());
        const uint8_t* bytes = r.take(counts[s]);
        Signature signature;
        try {
          signature = deserialize_signature(bytes, counts[s]);
        } catch (const Error& e) {
          throw Error(e.code(), "index: " + at + ": " + e.what());
        }
        if (signature.kind() != o.kind) corrupt(at + " is of another kind");
        try {
          ix.list_->add(std::move(signature));
        } catch (const Error& e) {
          corrupt(at + ": " + e.what());
        }
        if (ix.list_->saved_bytes(static_cast<uint32_t>(s)) != counts[s])
          corrupt(at + " does not save back to its own length");
      }
    } else {
      ix.store_.reserve(n, features);
    }
    for (uint64_t s = 0; !vector_kind && !list_kind && s < n; ++s) {
      packed.resize(counts[s]);
      double mass = 0;
      const uint8_t* records = r.take(static_cast<size_t>(counts[s]) * kFeatureBytes);
      for (size_t i = 0; i < packed.size(); ++i) {
        PackedFeature& f = packed[i];
        if (!get_feature(records + i * kFeatureBytes, f))
          fail(ErrorCode::kMalformed, "index: reserved byte is not zero");
        if (!(std::isfinite(f.weight) && f.weight >= 0) || !(f.geodesic_sum >= 0 && f.geodesic_sum <= 1) || f.kind > 1)
          corrupt("feature value out of range");
        mass += f.weight;
      }
      if (std::abs(mass - 1.0) > 1e-9) corrupt("entry masses do not sum to 1");
      ix.store_.add_packed(packed.data(), counts[s]);
    }
    std::vector<VpNode> nodes(node_count);
    for (VpNode& nd : nodes) {
      nd.vantage = r.u32();
      nd.child[0] = r.u32();
      nd.child[1] = r.u32();
      nd.lo[0] = r.f32(), nd.lo[1] = r.f32(), nd.hi[0] = r.f32(), nd.hi[1] = r.f32();
    }
    std::vector<std::vector<VpLeafEntry>> leaves(leaf_count);
    uint64_t entries_declared = 0;
    for (auto& leaf : leaves) {
      const uint32_t c = r.u32();
      entries_declared += c;
      if (entries_declared > leaf_entries) corrupt("leaf sizes exceed the leaf entries");
      leaf.resize(c);
    }
    if (entries_declared != leaf_entries) corrupt("leaf sizes do not add up");
    for (auto& leaf : leaves)
      for (VpLeafEntry& e : leaf) e.slot = r.u32(), e.parent_distance = r.f32();
    if (label_bytes) {
      ix.labels_.resize(n);
      for (uint64_t s = 0; s < n; ++s) {
        const uint16_t len = r.u16();
        r.need(len);
        ix.labels_[s].assign(reinterpret_cast<const char*>(r.data() + r.offset()), len);
        for (uint16_t i = 0; i < len; ++i) r.u8();
      }
    }
    if (r.offset() != size - 4) corrupt("section sizes do not match the data");
    VpTreeOptions topt;
    topt.leaf_size = o.leaf_size;
    topt.seed = o.seed;
    ix.tree_.adopt(std::move(nodes), std::move(leaves), topt, static_cast<uint32_t>(n));
    if (ix.tree_.entry_count() != n) corrupt("the tree does not hold every entry");
    ix.live_count_ = 0;
    if (ix.bound_) {
      ix.codes_.resize(n * ix.bound_->dims());
      for (uint64_t s = 0; s < n; ++s)
        ix.bound_->encode(ix.store_.features(static_cast<uint32_t>(s)), counts[s],
                          ix.codes_.data() + s * ix.bound_->dims());
    }
    for (uint64_t s = 0; s < n; ++s) ix.live_count_ += ix.live_[s];
    if (built > n) corrupt("bad build count");
    ix.built_count_ = built;
    ix.id_table_grow(4.0 / 3.0);
    for (uint64_t s = 0; s < n; ++s)
      if (ix.live_[s] && ix.find_slot(ix.ids_[s]) != s) corrupt("repeated id " + std::to_string(ix.ids_[s]));
    ix.prefilter_rebuild_locked();
    return ix;
  }
};

std::string serialize_index(const SignatureIndex& index) {
  return IndexCodec::save(index);
}
size_t serialized_index_size(const SignatureIndex& index) {
  return IndexCodec::size(index);
}
void save_index_file(const SignatureIndex& index, const std::string& path) {
  IndexCodec::save_file(index, path);
}
SignatureIndex load_index_file(const std::string& path) {
  const MappedFile file(path);
  try {
    return IndexCodec::load(file.data(), file.size());
  } catch (const Error& e) {
    throw Error(e.code(), path + ": " + e.what());
  }
}
SignatureIndex deserialize_index(const uint8_t* data, size_t size) {
  return IndexCodec::load(data, size);
}

std::string SignatureIndex::serialize() const {
  return serialize_index(*this);
}
SignatureIndex SignatureIndex::deserialize(const uint8_t* data, size_t size) {
  return deserialize_index(data, size);
}

}  // namespace topomatch
