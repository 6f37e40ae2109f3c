#include "signature/heat_kernel.h"

#include "core/error.h"
#include "geometry/laplace_spectrum.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace topomatch {

std::vector<double> heat_kernel_times(const HeatKernelOptions& options) {
  check_heat_kernel_options(options);
  std::vector<double> t(options.times);
  const double lo = std::log(options.min_time), hi = std::log(options.max_time);
  for (uint32_t i = 0; i < options.times; ++i)
    t[i] = options.times == 1 ? options.min_time : std::exp(lo + (hi - lo) * i / (options.times - 1));
  return t;
}

void check_heat_kernel_options(const HeatKernelOptions& o) {
  if (o.eigenpairs == 0 || o.eigenpairs > kMaxHeatEigenpairs)
    fail(ErrorCode::kInvalidArgument,
         "heat kernel: eigenpairs must be in [1, " + std::to_string(kMaxHeatEigenpairs) + "]");
  if (o.times == 0 || o.times > kMaxHeatTimes)
    fail(ErrorCode::kInvalidArgument, "heat kernel: times must be in [1, " + std::to_string(kMaxHeatTimes) + "]");
  if (o.quantiles == 0 || o.quantiles > kMaxHeatQuantiles)
    fail(ErrorCode::kInvalidArgument,
         "heat kernel: quantiles must be in [1, " + std::to_string(kMaxHeatQuantiles) + "]");
  if (!(std::isfinite(o.min_time) && std::isfinite(o.max_time) && o.min_time > 0 && o.max_time >= o.min_time))
    fail(ErrorCode::kInvalidArgument, "heat kernel: need 0 < min_time <= max_time, both finite");
  if (o.times == 1 && o.max_time != o.min_time)
    fail(ErrorCode::kInvalidArgument, "heat kernel: one time needs max_time == min_time");
  if (o.spectrum >= o.eigenpairs)
    fail(ErrorCode::kInvalidArgument, "heat kernel: spectrum must be below eigenpairs (lambda_0 is not kept)");
}

void check_heat_distance_options(const HeatDistanceOptions& o) {
  if (!(o.spectrum_weight >= 0) || !std::isfinite(o.spectrum_weight))
    fail(ErrorCode::kInvalidArgument, "heat kernel distance: spectrum_weight must be finite and non-negative");
}

HeatSignature heat_kernel_signature(const SurfaceMesh& mesh, const HeatKernelOptions& options) {
  const std::vector<double> times = heat_kernel_times(options);
  LaplaceSpectrumOptions so;
  so.count = options.eigenpairs;
  // Ritz residuals of 1e-4 leave the eigenvalues within about 1e-9 (relative) and log HKS within
  // about 1e-6 of the 1e-6 solve's, a few float roundings of the saved quantiles, in fewer steps.
  so.tolerance = kHeatSpectrumTolerance;
  const LaplaceSpectrum spectrum = laplace_spectrum(mesh, so);
  const Eigen::Index n = spectrum.vectors.rows(), k = spectrum.vectors.cols();

  // The quantiles are over the vertices with mass, weighted by it; vertices in no triangle take no part.
  std::vector<uint32_t> used;
  for (Eigen::Index v = 0; v < n; ++v)
    if (spectrum.mass[v] > 0) used.push_back(static_cast<uint32_t>(v));
  const Eigen::MatrixXd squares = spectrum.vectors.cwiseAbs2();

  HeatSignature s;
  s.times = times;
  s.quantiles.reserve(static_cast<size_t>(options.times) * options.quantiles);
  std::vector<double> value(used.size());
  std::vector<uint32_t> order(used.size());
  Eigen::VectorXd decay(k);
  for (double t : times) {
    for (Eigen::Index i = 0; i < k; ++i) decay[i] = std::exp(-spectrum.values[i] * t);
    for (size_t j = 0; j < used.size(); ++j) value[j] = squares.row(used[j]).dot(decay);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return value[a] < value[b]; });
    // Quantile q of the mass distribution: linear between the sorted values placed at their
    // cumulative masses (numpy.interp over the cumulative sum, as the measurement used).
    double cumulative = 0;  // mass of order[0 .. j)
    size_t j = 0;
    for (uint32_t qi = 0; qi < options.quantiles; ++qi) {
      const double q = (qi + 0.5) / options.quantiles;
      while (j < order.size() && cumulative + spectrum.mass[used[order[j]]] < q) {
        cumulative += spectrum.mass[used[order[j]]];
        ++j;
      }
      double x;
      if (j == 0) {
        x = value[order[0]];
      } else if (j == order.size()) {
        x = value[order.back()];
      } else {
        const double after = cumulative + spectrum.mass[used[order[j]]];
        const double f = (q - cumulative) / (after - cumulative);  // as numpy.interp computes it
        x = value[order[j - 1]] + f * (value[order[j]] - value[order[j - 1]]);
      }
      // HKS >= phi_0^2 > 0 (the constant mode of each component); the log, rounded to float as saved.
      s.quantiles.push_back(static_cast<double>(static_cast<float>(std::log(std::max(x, 1e-300)))));
    }
  }
  // lambda_1 .. lambda_n; a mesh with fewer pairs repeats its largest (k >= 1: a mesh with area has a vertex).
  s.spectrum.resize(options.spectrum);
  for (uint32_t i = 0; i < options.spectrum; ++i)
    s.spectrum[i] = spectrum.values[std::min<size_t>(i + 1, spectrum.values.size() - 1)];
  return s;
}

double heat_kernel_distance(const HeatSignature& a, const HeatSignature& b, const HeatDistanceOptions& options) {
  check_heat_distance_options(options);
  if (a.times.empty() || a.quantiles.empty() || a.quantiles.size() % a.times.size() != 0)
    fail(ErrorCode::kInvalidArgument, "heat kernel distance: a signature has no descriptor");
  if (a.times != b.times || a.quantiles.size() != b.quantiles.size())
    fail(ErrorCode::kInvalidArgument, "heat kernel distance: the signatures have different times or quantile counts");
  for (size_t i = 0; i < a.quantiles.size(); ++i)
    if (!std::isfinite(std::abs(a.quantiles[i] - b.quantiles[i])))
      fail(ErrorCode::kInvalidArgument, "heat kernel distance: a value is not finite");
  if (a.spectrum.size() != b.spectrum.size())
    fail(ErrorCode::kInvalidArgument,
         a.spectrum.empty() || b.spectrum.empty()
             ? "heat kernel distance: one descriptor has a spectrum and one has none (saved before format version 3): "
               "describe the older mesh again"
             : "heat kernel distance: the signatures have spectra of different sizes");
  for (size_t i = 0; i < a.spectrum.size(); ++i)
    if (!std::isfinite((a.spectrum[i] - b.spectrum[i]) / static_cast<double>(i + 1)))
      fail(ErrorCode::kInvalidArgument, "heat kernel distance: an eigenvalue is not finite");
  return heat_kernel_distance_values(a.quantiles.data(), b.quantiles.data(), a.quantiles.size(), a.spectrum.data(),
                                     b.spectrum.data(), a.spectrum.size(), options.spectrum_weight);
}

uint64_t heat_kernel_memory_estimate(uint64_t n, const HeatKernelOptions& options) {
  LaplaceSpectrumOptions so;
  so.count = std::max<uint32_t>(1, options.eigenpairs);
  // the spectrum, the squared eigenvectors, and the per-vertex values and order
  return laplace_spectrum_memory_estimate(n, so) + 8 * n * so.count + 16 * n;
}

}  // namespace topomatch
