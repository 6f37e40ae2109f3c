// kBdla (thesis chapter 5): Bi-Directional LSD Analysis, then per-point and per-ring features,
// compared by the Earth Mover's Distance under Eq. 5.18's ground distance (a metric: both
// signatures carry total mass 1 and the ground distance is a norm).
#include "core/error.h"
#include "geodesic/integral_geodesic.h"
#include "geodesic/surface_centre.h"
#include "kinds/kind_table.h"
#include "kinds/signature_io.h"
#include "match/ground_distance.h"
#include "signature/bdla_features.h"
#include "topology/bidirectional_analysis.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace topomatch {
namespace {

uint64_t bdla_memory(const SurfaceMesh& mesh, const DescribeOptions& options) {
  return static_cast<uint64_t>(mesh.n_vertices()) *
         (kDescribeBytesPerVertex + options.topology.seed_count * kDescribeBytesPerVertexPerSeed);
}

void quantize_features(BdlaSignature& s) {
  double total = 0;
  for (BdlaFeature& f : s.features) {
    for (double& p : f.position) p = to_float_precision(p);
    for (auto* hist : {&f.k, &f.a, &f.h})
      for (double& x : *hist) x = dequantize_unit(quantize_unit(x));
    f.geodesic_sum = std::min(1.0, std::max(0.0, f.geodesic_sum));
    total += f.weight;
  }
  // Renormalise only when off by more than rounding, so that a second call changes nothing.
  if (total > 0 && std::abs(total - 1.0) > 1e-12)
    for (BdlaFeature& f : s.features) f.weight /= total;
}

void bdla_quantize(Signature& s) {
  quantize_features(s.as<BdlaSignature>());
}

Signature bdla_describe(const SurfaceMesh& mesh, const DescribeContext& context) {
  const DescribeOptions& options = context.options;
  // Fractions from the measured split of the time at 28k vertices, 18% topology, 52% centre,
  // 29% features (tests/test_limits.cpp, stage_times_of_a_describe, prints it).
  context.stage(0.0, "topology");
  BdlaOptions topology = options.topology;
  topology.check = context.within(0.0, 0.18, "topology");
  BdlaResult regions = bidirectional_lsd_analysis(mesh, topology);
  // The surface centre search is most of the feature stage, so it runs here as a stage of its
  // own, the same search bdla_signature would make, and is handed over as known_centre.
  BdlaFeatureOptions features = options.features;
  if (!features.known_centre.is_valid()) {
    context.stage(0.18, "centre");
    IntegralGeodesicOptions integral = features.centre.integral;
    integral.check = context.within(0.18, 0.7, "centre");
    IntegralGeodesicSolver solver(mesh, integral);
    features.known_centre = features.centre_samples > 0
                                ? sampled_surface_centre(solver, mesh, features.centre, features.centre_samples).centre
                                : hierarchical_surface_centre(solver, mesh, features.centre).centre;
  }
  context.stage(0.7, "features");
  features.check = context.within(0.7, 0.99, "features");
  BdlaSignature s = bdla_signature(mesh, regions, features);
  context.stage(0.99, "quantize");
  quantize_features(s);
  context.stage(1.0, "done");
  if (context.regions) *context.regions = std::move(regions);
  return Signature(std::move(s));
}

void bdla_check_distance(const DistanceOptions& options) {
  check_ground_distance_options(options.bdla);
}

void masses(const BdlaSignature& s, std::vector<double>& out) {
  out.resize(s.features.size());
  for (size_t i = 0; i < s.features.size(); ++i) out[i] = s.features[i].weight;
}

void check_features(const BdlaSignature& a, const BdlaSignature& b) {
  if (a.features.empty() || b.features.empty()) fail(ErrorCode::kInvalidArgument, "a signature has no features");
}

double bdla_distance(const Signature& sa, const Signature& sb, const DistanceOptions& options, EmdSolver* solver) {
  const BdlaSignature &a = sa.as<BdlaSignature>(), &b = sb.as<BdlaSignature>();
  check_features(a, b);
  const std::vector<double> cost = ground_distance_matrix(a, b, options.bdla);
  std::vector<double> wa, wb;
  masses(a, wa);
  masses(b, wb);
  const auto n = static_cast<uint32_t>(wa.size()), m = static_cast<uint32_t>(wb.size());
  return solver ? solver->solve(wa.data(), n, wb.data(), m, cost.data()).distance
                : earth_movers_distance(wa.data(), n, wb.data(), m, cost.data()).distance;
}

SignatureMatch bdla_match(const Signature& sa, const Signature& sb, const DistanceOptions& options) {
  const BdlaSignature &a = sa.as<BdlaSignature>(), &b = sb.as<BdlaSignature>();
  check_features(a, b);
  const std::vector<double> cost = ground_distance_matrix(a, b, options.bdla);
  std::vector<double> wa, wb;
  masses(a, wa);
  masses(b, wb);
  EmdOptions o;
  o.compute_flow = true;
  const uint32_t m = static_cast<uint32_t>(wb.size());
  EmdResult r = earth_movers_distance(wa.data(), static_cast<uint32_t>(wa.size()), wb.data(), m, cost.data(), o);
  SignatureMatch match;
  match.distance = r.distance;
  match.flow = std::move(r.flow);
  std::stable_sort(match.flow.begin(), match.flow.end(), [](const EmdFlow& x, const EmdFlow& y) {
    return x.mass != y.mass ? x.mass > y.mass : (x.from != y.from ? x.from < y.from : x.to < y.to);
  });
  match.cost.reserve(match.flow.size());
  for (const EmdFlow& f : match.flow) match.cost.push_back(cost[static_cast<size_t>(f.from) * m + f.to]);
  return match;
}

void check_count(const BdlaSignature& s) {
  if (s.features.size() > kMaxSignatureFeatures)
    fail(ErrorCode::kLimitExceeded, "signature has more than " + std::to_string(kMaxSignatureFeatures) + " features");
}

size_t bdla_saved_size(const Signature& signature) {
  const BdlaSignature& s = signature.as<BdlaSignature>();
  check_count(s);
  return framed_signature_size(s.features.size() * kSignatureFeatureBytes);
}

std::string bdla_save(const Signature& signature) {
  const BdlaSignature& s = signature.as<BdlaSignature>();
  check_count(s);
  ByteWriter w;
  w.reserve(bdla_saved_size(signature));
  write_signature_header(w, SignatureKind::kBdla, {1, kHistogramBands, static_cast<uint32_t>(s.features.size())});
  for (const BdlaFeature& f : s.features) {
    w.u8(static_cast<uint8_t>(f.kind));
    w.u8(0);
    w.u8(0);
    w.u8(0);
    w.u32(f.vertex);
    w.u32(f.region);
    for (double p : f.position) w.f32(static_cast<float>(p));
    w.f64(f.weight);
    w.f64(f.geodesic_sum);
    for (const auto* hist : {&f.k, &f.a, &f.h})
      for (double x : *hist) w.u16(quantize_unit(x));
  }
  return finish_signature(w);
}

Signature bdla_load(ByteReader& r, const uint8_t* data, const SavedHeader& header) {
  if (header.bands != kHistogramBands)
    fail(ErrorCode::kVersionMismatch, "signature has " + std::to_string(header.bands) + " histogram bands, not 20");
  const uint32_t n = header.count;
  if (n == 0) fail(ErrorCode::kMalformed, "signature byte 16: no features");
  if (n > kMaxSignatureFeatures)
    fail(ErrorCode::kLimitExceeded, "signature byte 16: declares " + std::to_string(n) + " features");
  check_signature_body(r, data, static_cast<uint64_t>(n) * kSignatureFeatureBytes);
  BdlaSignature s;
  s.features.resize(n);
  double total = 0;
  for (uint32_t i = 0; i < n; ++i) {
    BdlaFeature& f = s.features[i];
    const size_t at = r.offset();
    const uint8_t kind_byte = r.u8();
    if (kind_byte > static_cast<uint8_t>(FeatureKind::kRing))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": unknown feature kind");
    f.kind = static_cast<FeatureKind>(kind_byte);
    // Reserved bytes must be 0, so a later version can use them (found by fuzz/fuzz_signature).
    if (r.u8() != 0 || r.u8() != 0 || r.u8() != 0)
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at + 1) + ": reserved bytes are not 0");
    f.vertex = r.u32();
    f.region = r.u32();
    for (double& p : f.position) {
      p = r.f32();
      if (!std::isfinite(p))
        fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": non-finite position");
    }
    f.weight = r.f64();
    f.geodesic_sum = r.f64();
    if (!(f.weight > 0) || !(f.weight <= 1) || !(f.geodesic_sum >= 0) || !(f.geodesic_sum <= 1))
      fail(ErrorCode::kMalformed, "signature byte " + std::to_string(at) + ": weight or geodesic sum out of range");
    total += f.weight;
    for (auto* hist : {&f.k, &f.a, &f.h})
      for (double& x : *hist) x = dequantize_unit(r.u16());
  }
  if (std::abs(total - 1.0) > 1e-9)
    fail(ErrorCode::kMalformed, "signature weights sum to " + std::to_string(total) + ", not 1");
  return Signature(std::move(s));
}

std::vector<FeatureRecord> bdla_read_features(const Signature& signature) {
  std::vector<FeatureRecord> out;
  for (const BdlaFeature& f : signature.as<BdlaSignature>().features)
    out.push_back({f.kind, f.vertex, f.region, f.position, f.weight, f.geodesic_sum});
  return out;
}

void bdla_map_vertices(Signature& signature, const std::vector<uint32_t>& to) {
  for (BdlaFeature& f : signature.as<BdlaSignature>().features) f.vertex = to.at(f.vertex);
}

}  // namespace

extern const KindEntry kBdlaKind{SignatureKind::kBdla,
                                 "bdla",
                                 "BDLA",
                                 /*metric=*/true,
                                 /*features=*/true,
                                 /*correspondence=*/true,
                                 /*format_version=*/1,
                                 /*versions_read=*/1u << 1,
                                 IndexStorage::kFeatures,
                                 bdla_memory,
                                 bdla_describe,
                                 bdla_check_distance,
                                 bdla_distance,
                                 bdla_match,
                                 bdla_quantize,
                                 bdla_save,
                                 bdla_saved_size,
                                 bdla_load,
                                 /*filter_kind=*/SignatureKind{0},
                                 /*filter_part=*/nullptr,
                                 bdla_read_features,
                                 bdla_map_vertices};

}  // namespace topomatch
