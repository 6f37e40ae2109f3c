// kHeat (Sun et al. 2009; the heat-kernel family of TreeSha, seed 004): quantiles of the heat
// kernel signature at several times and the low Laplace spectrum, compared by the mean absolute
// difference of the log quantiles plus a weighted ShapeDNA distance (a metric).
#include "core/error.h"
#include "kinds/kind_table.h"
#include "kinds/signature_io.h"
#include "signature/heat_kernel.h"

#include <cmath>
#include <string>
#include <utility>

namespace topomatch {
namespace {

// The Krylov basis of the Laplace spectrum dominates (geometry/laplace_spectrum.h).
uint64_t heat_memory(const SurfaceMesh& mesh, const DescribeOptions& options) {
  return heat_kernel_memory_estimate(mesh.n_vertices(), options.heat);
}

void heat_quantize(Signature& signature) {
  HeatSignature& s = signature.as<HeatSignature>();
  for (double& x : s.quantiles) x = to_float_precision(x);
}

Signature heat_describe(const SurfaceMesh& mesh, const DescribeContext& context) {
  return describe_in_one_stage(context, "heat", heat_quantize, [&](const std::function<void()>&) {
    return heat_kernel_signature(mesh, context.options.heat);
  });
}

void heat_check_distance(const DistanceOptions& options) {
  check_heat_distance_options(options.heat);
}

double heat_distance(const Signature& sa, const Signature& sb, const DistanceOptions& options, EmdSolver*) {
  const HeatSignature &a = sa.as<HeatSignature>(), &b = sb.as<HeatSignature>();
  return heat_kernel_distance(a, b, options.heat);
}

void check_heat(const HeatSignature& s) {
  const size_t times = s.times.size();
  if (times == 0 || times > kMaxHeatTimes || s.quantiles.empty() || s.quantiles.size() % times != 0 ||
      s.quantiles.size() / times > kMaxHeatQuantiles)
    fail(ErrorCode::kInvalidArgument, "heat signature has " + std::to_string(times) + " times and " +
                                          std::to_string(s.quantiles.size()) + " values");
  const std::vector<double>& spectrum = s.spectrum;
  if (spectrum.size() > kMaxHeatSpectrum)
    fail(ErrorCode::kInvalidArgument, "heat signature has " + std::to_string(spectrum.size()) + " eigenvalues");
  for (size_t i = 0; i < spectrum.size(); ++i)
    if (!std::isfinite(spectrum[i]) || !(spectrum[i] >= 0) || (i > 0 && spectrum[i] < spectrum[i - 1]))
      fail(ErrorCode::kInvalidArgument, "heat signature's eigenvalues must be finite, non-negative, ascending");
}

size_t heat_saved_size(const Signature& signature) {
  const HeatSignature& s = signature.as<HeatSignature>();
  check_heat(s);
  const size_t version3 = s.spectrum.empty() ? 0 : 4 + 8 * s.spectrum.size();
  return framed_signature_size(version3 + 8 * s.times.size() + 4 * s.quantiles.size());
}

std::string heat_save(const Signature& signature) {
  const HeatSignature& s = signature.as<HeatSignature>();
  check_heat(s);
  const size_t times = s.times.size();
  // Version 3 adds the spectrum; without one, version 1 is written, which older readers read.
  const bool spectrum = !s.spectrum.empty();
  ByteWriter w;
  write_signature_header(w, SignatureKind::kHeat,
                         {static_cast<uint16_t>(spectrum ? 3 : 1), static_cast<uint32_t>(s.quantiles.size() / times),
                          static_cast<uint32_t>(times)});
  if (spectrum) w.u32(static_cast<uint32_t>(s.spectrum.size()));
  for (double t : s.times) w.f64(t);
  for (double x : s.quantiles) w.f32(static_cast<float>(x));
  for (double x : s.spectrum) w.f64(x);
  return finish_signature(w);
}

Signature heat_load(ByteReader& r, const uint8_t* data, const SavedHeader& header) {
  const uint32_t quantiles = header.bands, times = header.count;
  if (quantiles == 0 || quantiles > kMaxHeatQuantiles)
    fail(ErrorCode::kMalformed,
         "signature byte 12: heat quantile count " + std::to_string(quantiles) + " outside [1, 64]");
  if (times == 0 || times > kMaxHeatTimes)
    fail(ErrorCode::kMalformed, "signature byte 16: heat time count " + std::to_string(times) + " outside [1, 64]");
  uint32_t eigenvalues = 0;  // version 3: the u32 at byte 24, read here so the body's size is known
  if (header.version >= 3) {
    r.need(4);
    eigenvalues = peek_u32(data, kSignatureHeaderBytes);
    if (eigenvalues == 0 || eigenvalues > kMaxHeatSpectrum)
      fail(ErrorCode::kMalformed, "signature byte 24: heat eigenvalue count " + std::to_string(eigenvalues) +
                                      " outside [1, " + std::to_string(kMaxHeatSpectrum) + "]");
  }
  check_signature_body(r, data,
                       (header.version >= 3 ? 4 + static_cast<uint64_t>(eigenvalues) * 8 : 0) +
                           static_cast<uint64_t>(times) * 8 + static_cast<uint64_t>(times) * quantiles * 4);
  if (header.version >= 3) r.u32();
  HeatSignature s;
  s.times.resize(times);
  for (size_t i = 0; i < times; ++i) {
    const size_t at = r.offset();
    const double t = r.f64();
    if (!std::isfinite(t) || !(t > 0) || (i > 0 && !(t > s.times[i - 1])))
      fail(ErrorCode::kMalformed,
           "signature byte " + std::to_string(at) + ": heat times must be finite, positive, ascending");
    s.times[i] = t;
  }
  s.quantiles.resize(static_cast<size_t>(times) * quantiles);
  for (double& x : s.quantiles) {
    const size_t at = r.offset();
    x = r.f32();
    if (!std::isfinite(x))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": non-finite heat value");
  }
  s.spectrum.resize(eigenvalues);
  for (size_t i = 0; i < eigenvalues; ++i) {
    const size_t at = r.offset();
    const double x = r.f64();
    if (!std::isfinite(x) || !(x >= 0) || (i > 0 && x < s.spectrum[i - 1]))
      fail(ErrorCode::kMalformed,
           "signature byte " + std::to_string(at) + ": heat eigenvalues must be finite, non-negative, ascending");
    s.spectrum[i] = x;
  }
  return Signature(std::move(s));
}

}  // namespace

extern const KindEntry kHeatKind{SignatureKind::kHeat,
                                 "heat",
                                 "heat",
                                 /*metric=*/true,
                                 /*features=*/false,
                                 /*correspondence=*/false,
                                 /*format_version=*/3,
                                 /*versions_read=*/(1u << 1) | (1u << 3),
                                 IndexStorage::kVectors,
                                 heat_memory,
                                 heat_describe,
                                 heat_check_distance,
                                 heat_distance,
                                 /*match=*/nullptr,
                                 heat_quantize,
                                 heat_save,
                                 heat_saved_size,
                                 heat_load,
                                 /*filter_kind=*/SignatureKind{0},
                                 /*filter_part=*/nullptr,
                                 /*read_features=*/nullptr,
                                 /*map_vertices=*/nullptr};

}  // namespace topomatch
