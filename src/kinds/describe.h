// Describing a mesh: the one function that turns a SurfaceMesh into its signature, with one
// options struct covering every stage (topology, then features), and the exact quantisation the
// saved form uses applied last, so the result is byte-identical however it is stored.
#pragma once

#include <cstdint>
#include <functional>

#include "mesh/surface_mesh.h"
#include "signature/bdla_features.h"
#include "signature/d2_distribution.h"
#include "signature/heat_kernel.h"
#include "signature/mlsd_features.h"
#include "signature/mrg_features.h"
#include "signature/signature.h"
#include "signature/topological_strings.h"
#include "topology/bidirectional_analysis.h"

namespace topomatch {

// Four Modified LSD seeds (the farthest pair plus two by farthest-point sampling, the thesis's
// own remedy for the slicing direction, Sec. 7.2) by measurement with topomatch eval --seeds:
// NN/FT/ST/E/DCG on tosca5k .778/.642/.880/.434/.855 with 2 seeds, .852/.678/.891/.446/.877
// with 3, .864/.679/.895/.450/.877 with 4, .864/.674/.888/.446/.878 with 6; on the 11
// articulated SHREC classes .959/.686/.777/.565/.896 (2), .959/.688/.789/.571/.904 (4).
// The final region (the body) keeps at least 30% of the area (BdlaOptions' own default is 0.1), by
// measurement with bench/tune_weights --min-final F at W = (0, .4, .1, .5), NN + FT + ST + DCG summed
// over tosca5k and the 11 articulated classes: 6.654 at 0.1, 6.718 / 6.715 / 6.713 / 6.740 / 6.719 at
// 0.15 / 0.2 / 0.25 / 0.3 / 0.4 (a plateau: tosca5k .864/.679/.895/.450/.877 -> .901/.702/.901/.445/.890
// at 0.3, the articulated classes .959/.688/.789/.571/.904 -> .955/.695/.792/.575/.904). Our reading,
// not measured: fewer segment rings are cut from the torso, where their places move with the pose.
// The full W grid at 0.3 peaks at (0, .5, .1, .4), 6.748, within 0.1% of the default W.
inline BdlaOptions default_describe_topology() {
  BdlaOptions o;
  o.seed_count = 4;
  o.min_final_fraction = 0.3;
  return o;
}

struct DescribeOptions {
  BdlaOptions topology = default_describe_topology();  // Sec. 5.2: seeds, noise filter
  BdlaFeatureOptions features;  // Sec. 5.3: distances, histograms
  SignatureKind kind = SignatureKind::kBdla;  // which method; the other kinds' options below
  D2Options d2;                 // kD2: Osada 2001
  MlsdFeatureOptions mlsd;      // kMlsd: thesis chapter 4
  TopologicalStringOptions strings;  // kStrings: Hong & Kim (seed 001); strings.check is describe's
  MrgFeatureOptions mrg;        // kReeb: Hilaga 2001
  HeatKernelOptions heat;       // kHeat: Sun et al. 2009 heat kernel signature
  // Resource limits, checked before anything is computed (kLimitExceeded); 0 means none.
  // max_memory_bytes bounds the estimated peak, describe_memory_estimate().
  uint64_t max_vertices = 0;
  uint64_t max_faces = 0;
  uint64_t max_memory_bytes = 0;
  // Called with the fraction done and the stage about to run ("topology", "features", ...) at
  // every stage of describe_mesh; returning false stops it with Error(kCancelled). Unset: never.
  std::function<bool(double fraction, const char* stage)> progress;
};

// Peak bytes describe_mesh adds per mesh vertex: measured 447 with the default four seeds and
// 542 with 16 on a 43k-vertex creature; the estimate keeps a third in hand (tests/test_limits.cpp,
// describe_memory_estimate_covers_the_measured_peak).
constexpr uint64_t kDescribeBytesPerVertex = 640;
constexpr uint64_t kDescribeBytesPerVertexPerSeed = 16;
// kStrings: measured 1162 B per vertex with the default 128 bases on the same creature, of which
// the sampled integral geodesic's float fields are 4 B per vertex and base (none when exact).
constexpr uint64_t kDescribeBytesPerVertexStrings = 1024;
constexpr uint64_t kDescribeBytesPerVertexPerBase = 4;
uint64_t describe_memory_estimate(const SurfaceMesh& mesh, const DescribeOptions& options);

// kBdla (thesis chapter 5): Bi-Directional LSD Analysis, then per-point and per-ring features.
// When regions_out is given it receives the partition the features came from (for
// visualisation); for the other kinds it is reset to an empty BdlaResult. kD2: d2_signature;
// kMlsd: mlsd_signature; kStrings: strings_signature; kReeb: mrg_signature; kHeat: heat_kernel_signature; kFused: the kBdla
// signature (regions_out as for kBdla) with the kStrings signature's strings and the kHeat
// signature's descriptor, each part equal to what its own kind gives. Throws Error(kInvalidArgument) for an unknown kind.
Signature describe_mesh(const SurfaceMesh& mesh, const DescribeOptions& options = {}, BdlaResult* regions_out = nullptr);

}  // namespace topomatch
