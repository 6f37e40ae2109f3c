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
// numbers, a metric (L1). The times are fixed on the unit-area scale, so the descriptors of all
// meshes are comparable: t_min = 10^-2.2 is 4.6 / lambda_60 on typical shapes (every dropped term
// weighs below exp(-4.6) = 1%, Sun et al.'s truncation rule with 4.6 for their 4 ln 10), t_max =
// 10^0.2 where the heat has spread over a whole limb. Chosen by measurement on tosca5k (README).
#pragma once

#include "mesh/surface_mesh.h"
#include "signature/signature.h"

#include <cstdint>
#include <vector>

namespace topomatch {

constexpr uint32_t kMaxHeatTimes = 64;
constexpr uint32_t kMaxHeatQuantiles = 64;
constexpr uint32_t kMaxHeatEigenpairs = 1000;

struct HeatKernelOptions {
  uint32_t eigenpairs = 60;   // smallest Laplacian eigenpairs in the sum
  double min_time = 0.00630957344480193;  // 10^-2.2, unit-area mesh
  double max_time = 1.58489319246111349;  // 10^0.2
  uint32_t times = 7;         // log-spaced in [min_time, max_time]
  uint32_t quantiles = 10;    // area-weighted quantiles at (i + 0.5) / quantiles, i = 0 .. quantiles-1
};

// The times the options name, ascending.
std::vector<double> heat_kernel_times(const HeatKernelOptions& options);

// Throws Error(kInvalidArgument) for options out of range (eigenpairs 0 or above
// kMaxHeatEigenpairs, times or quantiles 0 or above 64, times not finite, min_time <= 0 or
// max_time < min_time, max_time > min_time with one time), and laplace_spectrum's errors.
void check_heat_kernel_options(const HeatKernelOptions& options);

// Signature{kind = kHeat, heat_times, heat (times x quantiles log HKS, time-major)}, the values
// rounded to float as the saved form keeps them.
Signature heat_kernel_signature(const SurfaceMesh& mesh, const HeatKernelOptions& options = {});

// Mean absolute difference of two descriptors of the same times and quantile count: a metric.
// Throws Error(kInvalidArgument) when their times or sizes differ or a value is not finite.
double heat_kernel_distance(const Signature& a, const Signature& b);

// Peak bytes heat_kernel_signature allocates for a mesh of n vertices.
uint64_t heat_kernel_memory_estimate(uint64_t n, const HeatKernelOptions& options = {});

}  // namespace topomatch
