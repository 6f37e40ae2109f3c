// kStrings (Hong & Kim, seed 001): topological strings of Shape Diameter Function values, compared
// by a Hungarian matching of the strings (not a metric).
#include "core/error.h"
#include "kinds/kind_table.h"
#include "kinds/signature_io.h"
#include "match/string_distance.h"
#include "signature/topological_strings.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace topomatch {
namespace {

// Returns the total node count.
uint32_t check_saved_strings(const std::vector<TopologicalString>& strings) {
  if (strings.empty()) fail(ErrorCode::kInvalidArgument, "strings signature has no strings");
  if (strings.size() > kMaxSignatureFeatures)
    fail(ErrorCode::kLimitExceeded, "signature has more than " + std::to_string(kMaxSignatureFeatures) + " strings");
  uint64_t nodes = 0;
  for (const TopologicalString& t : strings) {
    if (t.sdf.empty()) fail(ErrorCode::kInvalidArgument, "strings signature has an empty string");
    nodes += t.sdf.size();
  }
  if (nodes > kMaxStringNodes)
    fail(ErrorCode::kLimitExceeded, "signature has more than " + std::to_string(kMaxStringNodes) + " string nodes");
  return static_cast<uint32_t>(nodes);
}

// The sampled integral geodesic's float fields are 4 B per vertex and base (none when exact).
uint64_t strings_memory(const SurfaceMesh& mesh, const DescribeOptions& options) {
  return static_cast<uint64_t>(mesh.n_vertices()) *
         (kDescribeBytesPerVertexStrings +
          (options.strings.exact_integral_geodesic
               ? 0
               : static_cast<uint64_t>(options.strings.base_vertices) * kDescribeBytesPerVertexPerBase));
}

void strings_quantize(Signature& signature) {
  StringsSignature& s = signature.as<StringsSignature>();
  for (TopologicalString& t : s.strings) {
    for (double& x : t.position) x = to_float_precision(x);
    for (double& x : t.sdf) x = to_float_precision(x);
    t.geodesic_sum = std::min(1.0, std::max(0.0, t.geodesic_sum));
  }
}

Signature strings_describe(const SurfaceMesh& mesh, const DescribeContext& context) {
  return describe_in_one_stage(context, "strings", strings_quantize, [&](std::function<void()> check) {
    TopologicalStringOptions strings = context.options.strings;
    strings.check = std::move(check);
    return strings_signature(mesh, strings);
  });
}

void strings_check_distance(const DistanceOptions& options) {
  check_string_distance_options(options.strings);
}

double strings_kind_distance(const Signature& sa, const Signature& sb, const DistanceOptions& options, EmdSolver*) {
  const StringsSignature &a = sa.as<StringsSignature>(), &b = sb.as<StringsSignature>();
  return string_distance(a, b, options.strings);
}

// One flow entry per assigned pair of real strings, mass 1 / max(m, n) (signature_distance.h).
SignatureMatch strings_kind_match(const Signature& sa, const Signature& sb, const DistanceOptions& options) {
  const StringsSignature &a = sa.as<StringsSignature>(), &b = sb.as<StringsSignature>();
  const StringMatch m = string_match(a, b, options.strings);
  SignatureMatch match;
  match.distance = m.distance;
  for (const StringPair& p : m.pairs) {
    match.flow.push_back({p.a, p.b, 1.0 / m.size});
    match.cost.push_back(p.distance);
  }
  return match;
}

size_t strings_saved_size(const Signature& signature) {
  const StringsSignature& s = signature.as<StringsSignature>();
  const uint32_t nodes = check_saved_strings(s.strings);
  return framed_signature_size(s.strings.size() * kSignatureStringBytes + 4 * size_t(nodes));
}

std::string strings_save(const Signature& signature) {
  const StringsSignature& s = signature.as<StringsSignature>();
  const uint32_t nodes = check_saved_strings(s.strings);
  ByteWriter w;
  write_signature_header(w, SignatureKind::kStrings, {1, nodes, static_cast<uint32_t>(s.strings.size())});
  for (const TopologicalString& t : s.strings) {
    w.u32(t.tip);
    w.u32(static_cast<uint32_t>(t.sdf.size()));
    for (double x : t.position) w.f32(static_cast<float>(x));
    w.f64(t.geodesic_sum);
    for (double x : t.sdf) w.f32(static_cast<float>(x));
  }
  return finish_signature(w);
}

Signature strings_load(ByteReader& r, const uint8_t* data, const SavedHeader& header) {
  const uint32_t nodes = header.bands, m = header.count;
  if (m == 0) fail(ErrorCode::kMalformed, "signature byte 16: no strings");
  if (m > kMaxSignatureFeatures)
    fail(ErrorCode::kLimitExceeded, "signature byte 16: declares " + std::to_string(m) + " strings");
  if (nodes > kMaxStringNodes)
    fail(ErrorCode::kLimitExceeded, "signature byte 12: declares " + std::to_string(nodes) + " string nodes");
  if (nodes < m) fail(ErrorCode::kMalformed, "signature byte 12: fewer nodes than strings");
  check_signature_body(r, data, static_cast<uint64_t>(m) * kSignatureStringBytes + static_cast<uint64_t>(nodes) * 4);
  StringsSignature s;
  s.strings.resize(m);
  uint32_t left = nodes;
  for (TopologicalString& t : s.strings) {
    const size_t at = r.offset();
    t.tip = r.u32();
    const uint32_t count = r.u32();
    if (count == 0 || count > left)
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at + 4) + ": string node count " +
                                      std::to_string(count) + " is 0 or more than the nodes left");
    left -= count;
    for (double& x : t.position) {
      x = r.f32();
      if (!std::isfinite(x))
        fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": non-finite position");
    }
    t.geodesic_sum = r.f64();
    if (!(t.geodesic_sum >= 0) || !(t.geodesic_sum <= 1))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": geodesic sum outside [0, 1]");
    t.sdf.resize(count);
    for (double& x : t.sdf) {
      const size_t node_at = r.offset();
      x = r.f32();
      if (!(x >= 0) || !std::isfinite(x))
        fail(ErrorCode::kMalformed, "signature byte " + std::to_string(node_at) + ": SDF value negative or not finite");
    }
  }
  // The body size matched m strings and `nodes` nodes, so the counts add up exactly here.
  if (left != 0) fail(ErrorCode::kMalformed, "signature: the string node counts do not add up to byte 12's total");
  return Signature(std::move(s));
}

std::vector<FeatureRecord> strings_read_features(const Signature& signature) {
  const std::vector<TopologicalString>& strings = signature.as<StringsSignature>().strings;
  std::vector<FeatureRecord> out;
  for (const TopologicalString& t : strings)
    out.push_back({FeatureKind::kPoint, t.tip, static_cast<uint32_t>(t.sdf.size()), t.position,
                   1.0 / static_cast<double>(strings.size()), t.geodesic_sum});
  return out;
}

void strings_map_vertices(Signature& signature, const std::vector<uint32_t>& to) {
  for (TopologicalString& t : signature.as<StringsSignature>().strings) t.tip = to.at(t.tip);
}

}  // namespace

extern const KindEntry kStringsKind{SignatureKind::kStrings,
                                    "strings",
                                    "strings",
                                    /*metric=*/false,
                                    /*features=*/true,
                                    /*correspondence=*/true,
                                    /*format_version=*/1,
                                    /*versions_read=*/1u << 1,
                                    IndexStorage::kNone,
                                    strings_memory,
                                    strings_describe,
                                    strings_check_distance,
                                    strings_kind_distance,
                                    strings_kind_match,
                                    strings_quantize,
                                    strings_save,
                                    strings_saved_size,
                                    strings_load,
                                    /*filter_kind=*/SignatureKind{0},
                                    /*filter_part=*/nullptr,
                                    strings_read_features,
                                    strings_map_vertices};

}  // namespace topomatch
