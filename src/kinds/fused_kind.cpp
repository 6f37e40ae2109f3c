// kFused, a composite of three kinds' entries: the BDLA features, the topological strings and the
// heat kernel descriptor of one mesh, each described and saved exactly as its own kind, compared
// by (EMD + strings_weight * string distance) * heat distance ^ heat_exponent (signature_distance.h;
// not a metric, because the string distance is not).
#include "kinds/fused_kind.h"
#include "core/error.h"
#include "kinds/kind_table.h"
#include "kinds/signature_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>

namespace topomatch {
namespace {

const KindEntry& bdla() {
  return kind_entry(SignatureKind::kBdla);
}
const KindEntry& strings() {
  return kind_entry(SignatureKind::kStrings);
}
const KindEntry& heat() {
  return kind_entry(SignatureKind::kHeat);
}

// The parts run one after the other, so the peak is the largest part's.
uint64_t fused_memory(const SurfaceMesh& mesh, const DescribeOptions& options) {
  uint64_t peak = 0;
  for (const KindEntry* part : {&bdla(), &strings(), &heat()})
    peak = std::max(peak, part->memory_estimate(mesh, options));
  return peak;
}

void fused_quantize(Signature& signature) {
  FusedSignature& s = signature.as<FusedSignature>();
  bdla().quantize(s.bdla);
  strings().quantize(s.strings);
  heat().quantize(s.heat);
}

Signature fused_describe(const SurfaceMesh& mesh, const DescribeContext& context) {
  const DescribeOptions& options = context.options;
  // Each part exactly as its own kind describes it (so it equals that signature byte for byte):
  // BDLA, strings and heat in 15%, 30% and 55% of the progress range (their shares of the time at
  // 5k vertices, about 55, 110 and 210 ms); the earlier parts' "done" is not passed on.
  const auto part_progress = [&](double begin, double end, bool last) -> std::function<bool(double, const char*)> {
    if (!options.progress) return nullptr;
    return [&options, begin, end, last](double f, const char* name) {
      if (!last && std::strcmp(name, "done") == 0) return true;
      return options.progress(begin + (end - begin) * f, name);
    };
  };
  DescribeOptions part = options;
  part.max_vertices = part.max_faces = part.max_memory_bytes = 0;  // checked for the whole
  part.progress = part_progress(0.0, 0.15, false);
  FusedSignature s;
  s.bdla = bdla().describe(mesh, DescribeContext{part, context.regions});
  part.progress = part_progress(0.15, 0.45, false);
  s.strings = strings().describe(mesh, DescribeContext{part, nullptr});
  part.progress = part_progress(0.45, 1.0, true);
  s.heat = heat().describe(mesh, DescribeContext{part, nullptr});
  return Signature(std::move(s));
}

}  // namespace

void check_fused_distance_options(const FusedDistanceOptions& options) {
  if (!(options.strings_weight >= 0) || !std::isfinite(options.strings_weight))
    fail(ErrorCode::kInvalidArgument, "fused distance: strings_weight must be finite and non-negative");
  if (!(options.heat_exponent >= 0) || !std::isfinite(options.heat_exponent))
    fail(ErrorCode::kInvalidArgument, "fused distance: heat_exponent must be finite and non-negative");
}

namespace {

void fused_check_distance(const DistanceOptions& options) {
  check_fused_distance_options(options.fused);
}

double strings_term(const FusedSignature& a, const FusedSignature& b, const DistanceOptions& options) {
  check_fused_distance_options(options.fused);
  return options.fused.strings_weight * strings().distance(a.strings, b.strings, options, nullptr);
}

// heat distance ^ heat_exponent; 1 for two signatures without heat parts (format version 1).
double heat_factor(const FusedSignature& a, const FusedSignature& b, const DistanceOptions& options) {
  const bool ha = !a.heat_part().quantiles.empty(), hb = !b.heat_part().quantiles.empty();
  if (!ha && !hb) return 1;
  if (ha != hb)
    fail(ErrorCode::kInvalidArgument,
         "cannot compare a fused signature with a heat part and one without (saved before format version 2): "
         "describe the older mesh again");
  if (options.fused.heat_exponent == 0) return 1;
  return std::pow(heat().distance(a.heat, b.heat, options, nullptr), options.fused.heat_exponent);
}

double fused_distance(const Signature& sa, const Signature& sb, const DistanceOptions& options, EmdSolver* solver) {
  const FusedSignature &a = sa.as<FusedSignature>(), &b = sb.as<FusedSignature>();
  const double s = strings_term(a, b, options);
  const double h = heat_factor(a, b, options);
  return (bdla().distance(a.bdla, b.bdla, options, solver) + s) * h;
}

// The BDLA part's flow and costs, with the fused distance.
SignatureMatch fused_match(const Signature& sa, const Signature& sb, const DistanceOptions& options) {
  const FusedSignature &a = sa.as<FusedSignature>(), &b = sb.as<FusedSignature>();
  SignatureMatch match = bdla().match(a.bdla, b.bdla, options);
  match.distance = (match.distance + strings_term(a, b, options)) * heat_factor(a, b, options);
  return match;
}

// A fused signature has a heat part when it has heat values or times.
bool has_heat(const FusedSignature& s) {
  const HeatSignature& h = s.heat_part();
  if (h.quantiles.empty() && h.times.empty() && !h.spectrum.empty())
    fail(ErrorCode::kInvalidArgument, "fused signature has a heat spectrum but no heat descriptor");
  return !h.quantiles.empty() || !h.times.empty();
}

// Each part behind its u32 length, checked in the order fused_save makes them.
size_t fused_saved_size(const Signature& signature) {
  const FusedSignature& s = signature.as<FusedSignature>();
  size_t payload = 4 + bdla().saved_size(s.bdla);
  payload += 4 + strings().saved_size(s.strings);
  if (has_heat(s)) payload += 4 + heat().saved_size(s.heat);
  return framed_signature_size(payload);
}

// The parts as complete signatures of their own kinds (header, payload, checksum), each behind its
// byte length, so a part is checked and read exactly as a file of that kind. Format version 1
// holds the BDLA and strings parts; version 2 adds the heat part (a reader of version 1 refuses it
// with kVersionMismatch rather than misreading it); version 3 is version 2 with a heat part of
// version 3 (with its spectrum). Without heat, version 1 is written.
std::string fused_save(const Signature& signature) {
  const FusedSignature& s = signature.as<FusedSignature>();
  std::vector<std::string> parts = {bdla().save(s.bdla), strings().save(s.strings)};
  if (has_heat(s)) parts.push_back(heat().save(s.heat));
  const uint16_t version = parts.size() < 3 ? 1 : s.heat_part().spectrum.empty() ? 2 : 3;
  ByteWriter w;
  write_signature_header(w, SignatureKind::kFused, {version, 0, static_cast<uint32_t>(parts.size())});
  for (const std::string& part : parts) {
    w.u32(static_cast<uint32_t>(part.size()));
    w.bytes(part.data(), part.size());
  }
  return finish_signature(w);
}

// The heat part, by which the index filters fused signatures (their fused distance is not a metric).
Signature fused_filter_part(const Signature& signature) {
  const FusedSignature* s = signature.find<FusedSignature>();
  if (!s || s->heat_part().quantiles.empty())
    fail(ErrorCode::kInvalidArgument,
         "a fused signature without a heat part (saved before format version 2) cannot be indexed: describe the "
         "mesh again");
  return s->heat;
}

Signature fused_load(ByteReader& r, const uint8_t* data, const SavedHeader& header) {
  const uint16_t version = header.version;
  if (header.bands != 0) fail(ErrorCode::kMalformed, "signature byte 12: a fused signature's band count is not 0");
  const uint32_t parts = version >= 2 ? 3 : 2;
  if (header.count != parts)
    fail(ErrorCode::kMalformed, "signature byte 16: a version " + std::to_string(version) + " fused signature holds " +
                                    std::to_string(parts) + " parts, not " + std::to_string(header.count));
  r.need(4);
  check_signature_body(r, data, r.remaining() - 4);  // the whole payload, whatever the parts' lengths say
  FusedSignature s;
  const SignatureKind kinds[3] = {SignatureKind::kBdla, SignatureKind::kStrings, SignatureKind::kHeat};
  for (uint32_t p = 0; p < parts; ++p) {
    const SignatureKind kind = kinds[p];
    const size_t at = r.offset();
    r.need(4);
    const uint32_t length = r.u32();
    if (length > r.remaining() - 4)
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": part length " + std::to_string(length) +
                                      " runs past the payload");
    const uint8_t* bytes = r.take(length);
    // The part's kind is checked before it is read, so a fused part cannot nest another (no
    // recursion for a crafted file to exhaust the stack with).
    const uint32_t part_kind = length >= 12 ? peek_u32(bytes, 8) : 0;
    if (length >= 12 && part_kind != static_cast<uint32_t>(kind))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at + 12) + ": fused part is of kind " +
                                      std::to_string(part_kind) + ", not " +
                                      std::to_string(static_cast<uint32_t>(kind)));
    Signature part = deserialize_signature(bytes, length);
    if (kind == SignatureKind::kBdla) {
      s.bdla = std::move(part);
    } else if (kind == SignatureKind::kStrings) {
      s.strings = std::move(part);
    } else {
      // The outer version names the heat part's: 2 without a spectrum, 3 with one, so that the
      // signature saves back to the same bytes.
      if (part.as<HeatSignature>().spectrum.empty() != (version == 2))
        fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at + 4) + ": a version " +
                                        std::to_string(version) + " fused signature's heat part must be of version " +
                                        (version == 2 ? "1" : "3"));
      s.heat = std::move(part);
    }
  }
  if (r.remaining() != 4)
    fail(ErrorCode::kMalformed, "signature has " + std::to_string(r.remaining() - 4) + " bytes after its parts");
  return Signature(std::move(s));
}

// The BDLA part's features.
std::vector<FeatureRecord> fused_read_features(const Signature& signature) {
  return bdla().read_features(signature.as<FusedSignature>().bdla);
}

void fused_map_vertices(Signature& signature, const std::vector<uint32_t>& to) {
  FusedSignature& s = signature.as<FusedSignature>();
  bdla().map_vertices(s.bdla, to);
  strings().map_vertices(s.strings, to);
}

}  // namespace

extern const KindEntry kFusedKind{SignatureKind::kFused,
                                  "fused",
                                  "fused",
                                  /*metric=*/false,
                                  /*features=*/true,
                                  /*correspondence=*/true,
                                  /*format_version=*/3,
                                  /*versions_read=*/(1u << 1) | (1u << 2) | (1u << 3),
                                  IndexStorage::kRefine,
                                  fused_memory,
                                  fused_describe,
                                  fused_check_distance,
                                  fused_distance,
                                  fused_match,
                                  fused_quantize,
                                  fused_save,
                                  fused_saved_size,
                                  fused_load,
                                  SignatureKind::kHeat,
                                  fused_filter_part,
                                  fused_read_features,
                                  fused_map_vertices};

}  // namespace topomatch
