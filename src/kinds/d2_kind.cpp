// kD2 (Osada et al. 2001): the D2 shape distribution, compared by the L1 distance of the
// histograms (a metric).
#include "core/error.h"
#include "kinds/kind_table.h"
#include "kinds/signature_io.h"
#include "signature/d2_distribution.h"

#include <cmath>
#include <string>
#include <utility>

namespace topomatch {
namespace {

uint64_t d2_memory(const SurfaceMesh& mesh, const DescribeOptions&) {
  return static_cast<uint64_t>(mesh.n_vertices()) * (kDescribeBytesPerVertex + 2 * kDescribeBytesPerVertexPerSeed);
}

void d2_quantize(Signature&) {}  // saved exactly

Signature d2_describe(const SurfaceMesh& mesh, const DescribeContext& context) {
  return describe_in_one_stage(context, "d2", d2_quantize,
                               [&](const std::function<void()>&) { return d2_signature(mesh, context.options.d2); });
}

double d2_kind_distance(const Signature& sa, const Signature& sb, const DistanceOptions&, EmdSolver*) {
  const D2Signature &a = sa.as<D2Signature>(), &b = sb.as<D2Signature>();
  return d2_distance(a.histogram, b.histogram);
}

void check_d2(const D2Signature& s) {
  if (s.histogram.empty() || s.histogram.size() > kMaxD2Bins)
    fail(ErrorCode::kInvalidArgument, "D2 signature has " + std::to_string(s.histogram.size()) + " bins");
}

size_t d2_saved_size(const Signature& signature) {
  const D2Signature& s = signature.as<D2Signature>();
  check_d2(s);
  return framed_signature_size(8 * s.histogram.size());
}

std::string d2_save(const Signature& signature) {
  const D2Signature& s = signature.as<D2Signature>();
  check_d2(s);
  ByteWriter w;
  write_signature_header(w, SignatureKind::kD2, {1, static_cast<uint32_t>(s.histogram.size()), 1});
  for (double x : s.histogram) w.f64(x);
  return finish_signature(w);
}

Signature d2_load(ByteReader& r, const uint8_t* data, const SavedHeader& header) {
  const uint32_t bins = header.bands;
  if (bins == 0 || bins > kMaxD2Bins)
    fail(ErrorCode::kMalformed, "signature byte 12: D2 bin count " + std::to_string(bins) + " outside [1, 4096]");
  if (header.count != 1) fail(ErrorCode::kMalformed, "signature byte 16: a D2 signature holds one histogram");
  check_signature_body(r, data, static_cast<uint64_t>(bins) * 8);
  D2Signature s;
  s.histogram.resize(bins);
  double total = 0;
  for (double& x : s.histogram) {
    const size_t at = r.offset();
    x = r.f64();
    if (!(x >= 0) || !(x <= 1))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": D2 bin outside [0, 1]");
    total += x;
  }
  if (std::abs(total - 1.0) > 1e-9)
    fail(ErrorCode::kMalformed, "D2 histogram sums to " + std::to_string(total) + ", not 1");
  return Signature(std::move(s));
}

}  // namespace

extern const KindEntry kD2Kind{SignatureKind::kD2,
                               "d2",
                               "D2",
                               /*metric=*/true,
                               /*features=*/false,
                               /*correspondence=*/false,
                               /*format_version=*/1,
                               /*versions_read=*/1u << 1,
                               IndexStorage::kVectors,
                               d2_memory,
                               d2_describe,
                               /*check_distance_options=*/nullptr,
                               d2_kind_distance,
                               /*match=*/nullptr,
                               d2_quantize,
                               d2_save,
                               d2_saved_size,
                               d2_load,
                               /*filter_kind=*/SignatureKind{0},
                               /*filter_part=*/nullptr,
                               /*read_features=*/nullptr,
                               /*map_vertices=*/nullptr};

}  // namespace topomatch
