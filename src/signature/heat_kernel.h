// The heat kernel signature (Sun, Ovsjanikov & Guibas 2009), the autodiffusion function of
// TreeSha (seed 004, its Eq. 1-2 up to the normalisation): for the unit-area mesh,
//   HKS(x, t) = k_t(x, x) = sum_i exp(-lambda_i t) phi_i(x)^2,
// the heat left at x after time t from a unit source at x, from the smallest eigenpairs of the
// cotangent Laplacian (geometry/laplace_spectrum.h). It depends only on the metric, so it does not
// change when the shape bends without stretching; small t sees the local curvature, large t the
// size and thickness of the part x is on (a finger, a limb, the torso).
//
// The shape descriptor: at each of a few log-spaced times, the area-weighted quantiles (5% .. 95%)
// of log HKS over the surface; two shapes are compared by the mean absolute difference of these
// numbers, a metric (L1). Beside them the descriptor keeps the n smallest non-zero-index eigenvalues
// lambda_1 .. lambda_n themselves (ShapeDNA's numbers, Reuter et al. 2006): the HKS quantiles say
// how heat spreads over the surface, the spectrum how the whole shape vibrates, and shapes of one
// class agree on both. Their term in the distance is ShapeDNA's, the L2 distance of lambda_i / i. The times are fixed
// on the unit-area scale, so the descriptors of all meshes are comparable: t_min = 10^-2.2 is 4.6 / lambda_60 on
// typical shapes (every dropped term weighs below exp(-4.6) = 1%, Sun et al.'s truncation rule with 4.6 for their 4 ln
// 10), t_max = 10^0.2 where the heat has spread over a whole limb. How the defaults were chosen, in-sample
// and held out: docs/KINDS.md ("The heat kernel signature") and docs/HELD_OUT.md.
#pragma once

#include "mesh/surface_mesh.h"
#include "signature/signature.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace topomatch {

constexpr uint32_t kMaxHeatTimes = 64;
constexpr uint32_t kMaxHeatQuantiles = 64;
constexpr uint32_t kMaxHeatEigenpairs = 1000;
constexpr uint32_t kMaxHeatSpectrum = kMaxHeatEigenpairs - 1;
// The Ritz residual the heat kind solves its spectrum to (LaplaceSpectrumOptions::tolerance).
constexpr double kHeatSpectrumTolerance = 1e-4;

struct HeatKernelOptions {
  uint32_t eigenpairs = 60;               // smallest Laplacian eigenpairs in the sum
  double min_time = 0.00630957344480193;  // 10^-2.2, unit-area mesh
  double max_time = 1.58489319246111349;  // 10^0.2
  uint32_t times = 7;                     // log-spaced in [min_time, max_time]
  uint32_t quantiles = 10;                // area-weighted quantiles at (i + 0.5) / quantiles, i = 0 .. quantiles-1
  uint32_t spectrum = 20;                 // eigenvalues lambda_1 .. lambda_spectrum kept, < eigenpairs; 0 keeps none
                                          // (the descriptor of format version 1)
};

// The spectrum's weight: distance = mean |quantile difference| + spectrum_weight x
// sqrt(sum_i ((lambda_i(a) - lambda_i(b)) / i)^2); with 20 eigenvalues and the default weight the
// two terms have about equal medians on the real sets (docs/KINDS.md, docs/HELD_OUT.md).
struct HeatDistanceOptions {
  double spectrum_weight = 0.008;  // finite, >= 0; 0 leaves the spectrum out
};

// Throws Error(kInvalidArgument) for a negative or non-finite spectrum_weight.
void check_heat_distance_options(const HeatDistanceOptions& options);

// The times the options name, ascending.
std::vector<double> heat_kernel_times(const HeatKernelOptions& options);

// Throws Error(kInvalidArgument) for options out of range (eigenpairs 0 or above
// kMaxHeatEigenpairs, times or quantiles 0 or above 64, times not finite, min_time <= 0 or
// max_time < min_time, max_time > min_time with one time), and laplace_spectrum's errors.
void check_heat_kernel_options(const HeatKernelOptions& options);

// The heat kind's payload.
struct HeatSignature {
  static constexpr SignatureKind kKind = SignatureKind::kHeat;
  std::vector<double> times;      // the diffusion times, ascending (unit-area mesh)
  std::vector<double> quantiles;  // log HKS quantiles, times.size() x quantiles, time-major
  std::vector<double> spectrum;   // lambda_1 .. lambda_n of the unit-area mesh (empty in format version 1)
};

// The heat signature of the mesh, the HKS quantiles rounded to float as the saved form keeps them.
// A mesh with fewer eigenpairs than spectrum + 1 (under 21 vertices by default) repeats its
// largest eigenvalue to fill the spectrum, so that every descriptor of the options is comparable.
HeatSignature heat_kernel_signature(const SurfaceMesh& mesh, const HeatKernelOptions& options = {});

// Mean absolute difference of the quantiles plus spectrum_weight times the L2 distance of
// lambda_i / i: a sum of two metrics, a metric. Throws Error(kInvalidArgument) when the times,
// quantile counts or spectrum sizes differ (one descriptor with a spectrum and one without, from a
// format version 1 file: describe the older mesh again), a value is not finite, or the options are bad.
double heat_kernel_distance(const HeatSignature& a, const HeatSignature& b, const HeatDistanceOptions& options = {});

// heat_kernel_distance on raw values, unchecked: n quantile values per side (float or double, as
// kept) and m eigenvalues. The index's packed copies use it, so both give the same number.
template <class T>
double heat_kernel_distance_values(const T* qa, const T* qb, size_t n, const double* sa, const double* sb, size_t m,
                                   double spectrum_weight) {
  double sum = 0;
  for (size_t i = 0; i < n; ++i) sum += std::abs(static_cast<double>(qa[i]) - static_cast<double>(qb[i]));
  double squares = 0;
  for (size_t i = 0; i < m; ++i) {
    const double d = (sa[i] - sb[i]) / static_cast<double>(i + 1);
    squares += d * d;
  }
  const double quantiles = sum / static_cast<double>(n);
  return spectrum_weight == 0 ? quantiles : quantiles + spectrum_weight * std::sqrt(squares);
}

// Peak bytes heat_kernel_signature allocates for a mesh of n vertices.
uint64_t heat_kernel_memory_estimate(uint64_t n, const HeatKernelOptions& options = {});

}  // namespace topomatch
