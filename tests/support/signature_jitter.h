// Signatures for index tests and benchmarks: perturbed copies of real signatures (so a library of
// many entries keeps the class structure of the real data) and random valid ones.
#pragma once

#include "kinds/fused_kind.h"
#include "kinds/signature_io.h"
#include "signature/bdla_features.h"
#include "signature/d2_distribution.h"
#include "signature/heat_kernel.h"
#include "signature/signature.h"

#include <algorithm>
#include <cstdint>
#include <random>
#include <utility>

namespace topomatch::testing {

// The BDLA features of a BDLA or fused signature.
inline BdlaSignature& bdla_features_of(Signature& s) {
  if (FusedSignature* f = s.find<FusedSignature>()) return f->bdla.as<BdlaSignature>();
  return s.as<BdlaSignature>();
}

// Every value (of the BDLA features of a BDLA or fused signature) moved by Gaussian noise of `sigma` (histogram bands
// clamped to [0, 1], the A histogram renormalised, masses scaled by 1 + noise), then quantised like a computed
// signature.
inline Signature jitter_signature(const Signature& s, double sigma, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  Signature out = s;
  BdlaSignature& b = bdla_features_of(out);
  for (BdlaFeature& f : b.features) {
    f.geodesic_sum = std::clamp(f.geodesic_sum + noise(rng), 0.0, 1.0);
    for (double& x : f.k) x = std::clamp(x + noise(rng), 0.0, 1.0);
    for (double& x : f.h) x = std::clamp(x + noise(rng), 0.0, 1.0);
    double total = 0;
    for (double& x : f.a) total += (x = std::max(0.0, x + noise(rng) * 0.2));
    if (total > 0)
      for (double& x : f.a) x /= total;
    f.weight = std::max(1e-6, f.weight * (1.0 + noise(rng)));
  }
  double total = 0;
  for (const BdlaFeature& f : b.features) total += f.weight;
  for (BdlaFeature& f : b.features) f.weight /= total;
  quantize_signature(out);
  return out;
}

// Heat (or a fused signature's heat part): every log HKS quantile moved by Gaussian noise of `sigma` and rounded to
// float as a computed one; every eigenvalue scaled by 1 + noise (kept ascending). D2: every bin moved by noise of sigma
// / bins, clamped at 0 and renormalised.
inline Signature jitter_vector_signature(const Signature& s, double sigma, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  Signature out = s;
  FusedSignature* fused = out.find<FusedSignature>();
  if (HeatSignature* h = fused ? fused->heat.find<HeatSignature>() : out.find<HeatSignature>()) {
    for (double& x : h->quantiles) x = static_cast<double>(static_cast<float>(x + noise(rng)));
    for (double& x : h->spectrum) x = std::max(0.0, x * (1.0 + noise(rng)));
    std::sort(h->spectrum.begin(), h->spectrum.end());
  }
  D2Signature* d2 = out.find<D2Signature>();
  if (d2 && !d2->histogram.empty()) {
    double total = 0;
    const double scale = 1.0 / static_cast<double>(d2->histogram.size());
    for (double& x : d2->histogram) total += (x = std::max(0.0, x + noise(rng) * scale));
    for (double& x : d2->histogram) x /= total;
  }
  return out;
}

inline Signature random_signature(std::mt19937_64& rng, int features) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BdlaSignature s;
  for (int i = 0; i < features; ++i) {
    BdlaFeature f;
    f.kind = u(rng) < 0.5 ? FeatureKind::kPoint : FeatureKind::kRing;
    f.geodesic_sum = u(rng);
    f.weight = 0.05 + u(rng);
    double total = 0;
    for (int b = 0; b < kHistogramBands; ++b) {
      f.k[b] = u(rng);
      f.h[b] = u(rng);
      total += (f.a[b] = u(rng));
    }
    for (double& x : f.a) x /= total;
    s.features.push_back(f);
  }
  double total = 0;
  for (const BdlaFeature& f : s.features) total += f.weight;
  for (BdlaFeature& f : s.features) f.weight /= total;
  Signature out(std::move(s));
  quantize_signature(out);
  return out;
}

}  // namespace topomatch::testing
