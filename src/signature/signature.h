// What a described model stores: a weighted set of features (the EMD "signature" of Rubner
// 2000), total weight 1. For the thesis's BDLA kind each feature is a topological point (a
// protrusion tip) or a topological ring (a region boundary) with its effective area as weight
// and a feature vector: the normalised geodesic sum and the K, A, H 20-band histograms
// (Sec. 5.3). The other kinds keep their own payload beside it: D2 a histogram (Osada 2001),
// MLSD a list of topological points (thesis chapter 4), strings the topological strings of Hong &
// Kim (seed 001), MRG a multiresolution Reeb graph (Hilaga 2001), heat the quantiles of the heat
// kernel signature (signature/heat_kernel.h); `features` stays empty for them.
// The fused kind holds a BDLA feature set (`features`), topological strings (`strings`) and a heat
// kernel descriptor (`heat`, absent in files of format version 1) of the same mesh, compared as
// kinds/signature_distance.h's FusedDistanceOptions says.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "topology/reeb_graph.h"

namespace topomatch {

enum class SignatureKind : uint32_t {
  kBdla = 1,  // thesis chapter 5: Bi-Directional LSD Analysis + EMD
  kD2 = 2,    // Osada et al. 2001: D2 shape distribution, L1 between histograms
  kMlsd = 3,  // thesis chapter 4: Modified LSD points + maximum-weight bipartite matching
  kStrings = 4,  // Hong & Kim (seed 001): topological strings of SDF values + Hungarian matching
  kReeb = 5,  // Hilaga et al. 2001: multiresolution Reeb graph + coarse-to-fine topology matching
  kFused = 6,  // kBdla's features, kStrings' strings and kHeat's descriptor of one mesh: (EMD + w S) H^b
  kHeat = 7,   // Sun et al. 2009 / TreeSha (seed 004): quantiles of the heat kernel signature, L1
};

enum class FeatureKind : uint8_t {
  kPoint = 0,  // topological point: tip z of a protrusion region
  kRing = 1,   // topological ring: boundary R of a protrusion or segment region
};

constexpr int kHistogramBands = 20;  // thesis Sec. 5.3.2.2: 20 bands for K, A and H

struct BdlaFeature {
  FeatureKind kind = FeatureKind::kPoint;
  uint32_t vertex = 0;                 // tip vertex, or the ring vertex closest to the ring centroid
  std::array<double, 3> position{};    // for visualisation (tip, or ring centroid), mesh coordinates
  uint32_t region = 0;                 // index of the bounded region it belongs to
  double weight = 0;                   // effective area, normalised so all weights sum to 1
  double geodesic_sum = 0;             // G_norm, Eq. 5.11, in [0, 1]
  std::array<double, kHistogramBands> k{};  // normalised curvature per band (Eq. 5.12), in [0, 1]
  std::array<double, kHistogramBands> a{};  // area fraction per band (sums to 1)
  std::array<double, kHistogramBands> h{};  // normalised average distance to component centre per band, in [0, 1]
};

// Thesis Sec. 4.2.1.2: maxima and the minimum are grouped as local maximum points.
enum class MlsdPointType : uint8_t {
  kMaximum = 0,  // local maximum point: the LSD's source (minimum) or a maximum
  kSaddle = 1,   // split or merge saddle
};

struct MlsdPoint {
  MlsdPointType type = MlsdPointType::kMaximum;
  uint32_t vertex = 0;
  std::array<double, 3> position{};  // mesh coordinates, for visualisation
  double geodesic_sum = 0;           // G_norm (Eq. 4.1-4.2), in [0, 1]
  std::array<double, kHistogramBands> curvature{};  // V(t), Eq. 4.3-4.6 (see mlsd_features.h), sums to 1
};

// Hong & Kim Sec. 3.1-3.2: the nodes of one topological path, from its protrusion tip to the
// surface centre, each with its normalised Shape Diameter Function value (Eq. 2).
struct TopologicalString {
  uint32_t tip = 0;                  // tip vertex
  std::array<double, 3> position{};  // tip position, mesh coordinates, for visualisation
  double geodesic_sum = 0;           // the tip's integral geodesic normalised as Eq. 5.11, in [0, 1]
  std::vector<double> sdf;           // nsdf per node (Eq. 2), tip first; never empty
};

struct Signature {
  SignatureKind kind = SignatureKind::kBdla;
  std::vector<BdlaFeature> features;  // kBdla and kFused
  std::vector<double> histogram;      // kD2 only: probability per distance bin, sums to 1
  std::vector<MlsdPoint> points;      // kMlsd only: maxima first, then saddles, each in LSD order
  std::vector<TopologicalString> strings;  // kStrings and kFused: by decreasing integral geodesic of the tip
  ReebGraph reeb;                     // kReeb only: levels 0..R
  std::vector<double> heat_times;     // kHeat and kFused: the diffusion times, ascending (unit-area mesh)
  std::vector<double> heat;           // kHeat and kFused: log HKS quantiles, heat_times.size() x quantiles, time-major
  std::vector<double> heat_spectrum;  // kHeat and kFused: lambda_1 .. lambda_n of the unit-area mesh (format version 3; empty before)
};

}  // namespace topomatch
