#include "signature/d2_distribution.h"

#include "core/error.h"
#include "core/random.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace topomatch {
namespace {

// xoshiro256** (Blackman & Vigna 2018) seeded by SplitMix64: fixed, portable output, unlike the
// distributions of <random>, whose results differ between standard libraries.
class Xoshiro256 {
 public:
  explicit Xoshiro256(uint64_t seed) {
    for (uint64_t& s : s_) s = splitmix64_next(seed);
  }
  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

}  // namespace

void check_d2_options(const D2Options& o, const char* prefix) {
  const std::string p = prefix;
  if (o.sample_pairs < 1 || o.sample_pairs > kMaxD2Pairs)
    fail(ErrorCode::kInvalidArgument, p + "sample_pairs must be in [1, " + std::to_string(kMaxD2Pairs) + "]");
  if (o.bins < 1 || o.bins > kMaxD2Bins)
    fail(ErrorCode::kInvalidArgument, p + "bins must be in [1, " + std::to_string(kMaxD2Bins) + "]");
  if (!std::isfinite(o.max_ratio) || !(o.max_ratio > 0))
    fail(ErrorCode::kInvalidArgument, p + "max_ratio must be finite and positive");
}

std::vector<double> d2_histogram(const SurfaceMesh& mesh, const D2Options& options) {
  check_d2_options(options);
  const uint32_t nf = mesh.n_faces();
  if (nf == 0) fail(ErrorCode::kEmptyMesh, "D2: the mesh has no faces");
  // Cumulative face areas, summed in face order so the table (and the samples) are deterministic.
  std::vector<double> cumulative(nf);
  double total = 0;
  for (uint32_t f = 0; f < nf; ++f) {
    const auto v = mesh.face_vertices(Face(f));
    const Vec3& a = mesh.position(v[0]);
    total += 0.5 * (mesh.position(v[1]) - a).cross(mesh.position(v[2]) - a).norm();
    cumulative[f] = total;
  }
  if (!(total > 0) || !std::isfinite(total)) fail(ErrorCode::kEmptyMesh, "D2: the mesh has no area");

  Xoshiro256 rng(options.seed);
  auto sample = [&]() -> Vec3 {
    const double target = rng.uniform() * total;
    uint32_t f =
        static_cast<uint32_t>(std::upper_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin());
    f = std::min(f, nf - 1);
    // Osada's Eq. (1): P = (1 - sqrt(r1)) A + sqrt(r1) (1 - r2) B + sqrt(r1) r2 C.
    const double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
    const auto v = mesh.face_vertices(Face(f));
    return (1 - r1) * mesh.position(v[0]) + r1 * (1 - r2) * mesh.position(v[1]) + r1 * r2 * mesh.position(v[2]);
  };
  std::vector<double> d(options.sample_pairs);
  double sum = 0;
  for (double& x : d) {
    const Vec3 p = sample();
    x = (p - sample()).norm();
    sum += x;
  }
  const double mean = sum / d.size();
  if (!(mean > 0) || !std::isfinite(mean)) fail(ErrorCode::kInvalidMesh, "D2: every sampled distance is 0");

  std::vector<double> hist(options.bins, 0.0);
  const double scale = options.bins / (options.max_ratio * mean);
  uint64_t kept = 0;
  for (double x : d) {
    const double at = x * scale;
    if (!(at < options.bins)) continue;  // beyond max_ratio * mean
    hist[static_cast<uint32_t>(at)] += 1;
    ++kept;
  }
  // kept > 0: the mean is positive, so some distance is at most the mean, which is in range.
  for (double& h : hist) h /= static_cast<double>(kept);
  return hist;
}

D2Signature d2_signature(const SurfaceMesh& mesh, const D2Options& options) {
  D2Signature s;
  s.histogram = d2_histogram(mesh, options);
  return s;
}

double d2_distance(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || b.empty()) fail(ErrorCode::kInvalidArgument, "D2 distance: a histogram is empty");
  if (a.size() != b.size())
    fail(ErrorCode::kInvalidArgument,
         "D2 distance: histograms have " + std::to_string(a.size()) + " and " + std::to_string(b.size()) + " bins");
  for (size_t i = 0; i < a.size(); ++i)
    if (!std::isfinite(a[i]) || !std::isfinite(b[i])) fail(ErrorCode::kInvalidArgument, "D2 distance: non-finite bin");
  return d2_distance_values(a.data(), b.data(), a.size());
}

}  // namespace topomatch
