// The D2 shape distribution (Osada, Funkhouser, Chazelle, Dobkin 2001): the distribution of the
// Euclidean distance between two random points of the surface, each drawn uniformly by area.
// Osada found D2 the best of their shape functions and compared the distributions best by the L1
// norm of the PDFs (their Sec. 5); we follow that, and the reference baseline of
// ../shared/baselines (200,000 pairs, 64 bins over [0, 3) of the distance divided by its mean).
//
// Invariant to rotation and translation (distances), to uniform scale (division by the mean, as
// Osada's "normalisation by mean"), to re-tessellation (sampling by area, not by vertex), and
// deterministic: the generator is our own SplitMix64 / xoshiro256** sequence from a fixed seed,
// so the same mesh gives a byte-identical histogram on every platform and standard library.
// Rigid: it does not tolerate articulation, which is what makes it the thesis's baseline.
#pragma once

#include "mesh/surface_mesh.h"
#include "signature/signature.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace topomatch {

constexpr uint32_t kMaxD2Bins = 4096;
constexpr uint32_t kMaxD2Pairs = 10000000;  // the distances are kept: 80 MB at most

struct D2Options {
  uint32_t sample_pairs = 200000;  // Osada: 1024^2 samples; the baseline's 200,000 land as near
  uint32_t bins = 64;              // Osada: 1024 bins then a 64-piece linear approximation
  double max_ratio = 3.0;          // histogram range [0, max_ratio) of distance / mean distance
  uint64_t seed = 0x7d2d2d2d2d2d2d2dull;
};

// Throws Error(kInvalidArgument) for an option out of range, with the message prefix + the field +
// " must be ...": sample_pairs outside [1, kMaxD2Pairs], bins outside [1, kMaxD2Bins], max_ratio
// not finite or <= 0. The C ABI checks its D2 fields with it, under their own names.
void check_d2_options(const D2Options& options, const char* prefix = "D2: ");

// Throws what check_d2_options throws, before any work, Error(kEmptyMesh) for a mesh without faces
// or with zero area, Error(kInvalidMesh) when every sampled distance is 0 (all faces on one point).
// Pairs beyond max_ratio times the mean are left out before normalising (as np.histogram's range).
std::vector<double> d2_histogram(const SurfaceMesh& mesh, const D2Options& options = {});

// The D2 kind's payload: the probability per distance bin, summing to 1.
struct D2Signature {
  static constexpr SignatureKind kKind = SignatureKind::kD2;
  std::vector<double> histogram;
};

// The D2 signature: d2_histogram.
D2Signature d2_signature(const SurfaceMesh& mesh, const D2Options& options = {});

// L1 distance between two probability histograms of the same length, in [0, 2]: a metric.
// Throws Error(kInvalidArgument) for different lengths, an empty histogram or a non-finite value.
double d2_distance(const std::vector<double>& a, const std::vector<double>& b);

// d2_distance on raw values, unchecked (the index's packed copies use it).
inline double d2_distance_values(const double* a, const double* b, size_t n) {
  double l1 = 0;
  for (size_t i = 0; i < n; ++i) l1 += std::abs(a[i] - b[i]);
  return l1;
}

}  // namespace topomatch
