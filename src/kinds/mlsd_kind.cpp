// kMlsd (thesis chapter 4): Modified LSD points compared by a maximum-weight bipartite matching,
// 1 - Eq. 4.11 (not a metric).
#include "core/error.h"
#include "kinds/kind_table.h"
#include "kinds/signature_io.h"
#include "match/mlsd_distance.h"
#include "signature/mlsd_features.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace topomatch {
namespace {

uint64_t mlsd_memory(const SurfaceMesh& mesh, const DescribeOptions&) {
  return static_cast<uint64_t>(mesh.n_vertices()) * (kDescribeBytesPerVertex + 2 * kDescribeBytesPerVertexPerSeed);
}

void mlsd_quantize(Signature& signature) {
  MlsdSignature& s = signature.as<MlsdSignature>();
  for (MlsdPoint& p : s.points) {
    for (double& x : p.position) x = to_float_precision(x);
    for (double& x : p.curvature) x = dequantize_unit(quantize_unit(x));
    p.geodesic_sum = std::min(1.0, std::max(0.0, p.geodesic_sum));
  }
}

Signature mlsd_describe(const SurfaceMesh& mesh, const DescribeContext& context) {
  return describe_in_one_stage(context, "mlsd", mlsd_quantize, [&](const std::function<void()>&) {
    return mlsd_signature(mesh, context.options.mlsd);
  });
}

void mlsd_check_distance(const DistanceOptions& options) {
  check_mlsd_distance_options(options.mlsd);
}

double mlsd_kind_distance(const Signature& sa, const Signature& sb, const DistanceOptions& options, EmdSolver*) {
  const MlsdSignature &a = sa.as<MlsdSignature>(), &b = sb.as<MlsdSignature>();
  return mlsd_distance(a, b, options.mlsd);
}

// One flow entry per matched pair of points, maxima pairs first (signature_distance.h).
SignatureMatch mlsd_kind_match(const Signature& sa, const Signature& sb, const DistanceOptions& options) {
  const MlsdSignature &a = sa.as<MlsdSignature>(), &b = sb.as<MlsdSignature>();
  const MlsdMatch m = mlsd_match(a, b, options.mlsd);
  SignatureMatch match;
  match.distance = m.distance;
  for (const MlsdPointPair& p : m.pairs) {
    match.flow.push_back({p.a, p.b, p.share});
    match.cost.push_back(p.distance);
  }
  return match;
}

void check_mlsd(const MlsdSignature& s) {
  if (s.points.empty()) fail(ErrorCode::kInvalidArgument, "MLSD signature has no points");
  if (s.points.size() > kMaxSignatureFeatures)
    fail(ErrorCode::kLimitExceeded, "signature has more than " + std::to_string(kMaxSignatureFeatures) + " points");
}

size_t mlsd_saved_size(const Signature& signature) {
  const MlsdSignature& s = signature.as<MlsdSignature>();
  check_mlsd(s);
  return framed_signature_size(s.points.size() * kSignatureMlsdPointBytes);
}

std::string mlsd_save(const Signature& signature) {
  const MlsdSignature& s = signature.as<MlsdSignature>();
  check_mlsd(s);
  ByteWriter w;
  write_signature_header(w, SignatureKind::kMlsd, {1, kHistogramBands, static_cast<uint32_t>(s.points.size())});
  for (const MlsdPoint& p : s.points) {
    w.u8(static_cast<uint8_t>(p.type));
    w.u8(0);
    w.u8(0);
    w.u8(0);
    w.u32(p.vertex);
    for (double x : p.position) w.f32(static_cast<float>(x));
    w.f64(p.geodesic_sum);
    for (double x : p.curvature) w.u16(quantize_unit(x));
  }
  return finish_signature(w);
}

Signature mlsd_load(ByteReader& r, const uint8_t* data, const SavedHeader& header) {
  const uint32_t n = header.count;
  if (header.bands != kHistogramBands)
    fail(ErrorCode::kVersionMismatch, "signature has " + std::to_string(header.bands) + " histogram bands, not 20");
  if (n == 0) fail(ErrorCode::kMalformed, "signature byte 16: no points");
  if (n > kMaxSignatureFeatures)
    fail(ErrorCode::kLimitExceeded, "signature byte 16: declares " + std::to_string(n) + " points");
  check_signature_body(r, data, static_cast<uint64_t>(n) * kSignatureMlsdPointBytes);
  MlsdSignature s;
  s.points.resize(n);
  for (MlsdPoint& p : s.points) {
    const size_t at = r.offset();
    const uint8_t type = r.u8();
    if (type > static_cast<uint8_t>(MlsdPointType::kSaddle))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": unknown point type");
    p.type = static_cast<MlsdPointType>(type);
    if (r.u8() != 0 || r.u8() != 0 || r.u8() != 0)
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at + 1) + ": reserved bytes are not 0");
    p.vertex = r.u32();
    for (double& x : p.position) {
      x = r.f32();
      if (!std::isfinite(x))
        fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": non-finite position");
    }
    p.geodesic_sum = r.f64();
    if (!(p.geodesic_sum >= 0) || !(p.geodesic_sum <= 1))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": geodesic sum outside [0, 1]");
    for (double& x : p.curvature) x = dequantize_unit(r.u16());
  }
  return Signature(std::move(s));
}

std::vector<FeatureRecord> mlsd_read_features(const Signature& signature) {
  const std::vector<MlsdPoint>& points = signature.as<MlsdSignature>().points;
  std::vector<FeatureRecord> out;
  for (const MlsdPoint& p : points)
    out.push_back({FeatureKind::kPoint, p.vertex, p.type == MlsdPointType::kSaddle ? 1u : 0u, p.position,
                   1.0 / static_cast<double>(points.size()), p.geodesic_sum});
  return out;
}

void mlsd_map_vertices(Signature& signature, const std::vector<uint32_t>& to) {
  for (MlsdPoint& p : signature.as<MlsdSignature>().points) p.vertex = to.at(p.vertex);
}

}  // namespace

extern const KindEntry kMlsdKind{SignatureKind::kMlsd,
                                 "mlsd",
                                 "MLSD",
                                 /*metric=*/false,
                                 /*features=*/true,
                                 /*correspondence=*/true,
                                 /*format_version=*/1,
                                 /*versions_read=*/1u << 1,
                                 IndexStorage::kNone,
                                 mlsd_memory,
                                 mlsd_describe,
                                 mlsd_check_distance,
                                 mlsd_kind_distance,
                                 mlsd_kind_match,
                                 mlsd_quantize,
                                 mlsd_save,
                                 mlsd_saved_size,
                                 mlsd_load,
                                 /*filter_kind=*/SignatureKind{0},
                                 /*filter_part=*/nullptr,
                                 mlsd_read_features,
                                 mlsd_map_vertices};

}  // namespace topomatch
