// What a described model stores: its kind and that kind's own payload, a struct of the kind's
// stage (signature/ for the describe algorithms, kinds/ for composites) with the kind's number as
// its kKind, e.g. BdlaSignature (the thesis's weighted topological points and rings, the EMD
// "signature" of Rubner 2000), D2Signature, MlsdSignature, StringsSignature, MrgSignature,
// HeatSignature and FusedSignature. A Signature is a value: copying it copies its payload. Beside
// it live the feature types two or more payloads share.
#pragma once

#include <any>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace topomatch {

enum class SignatureKind : uint32_t {
  kBdla = 1,  // thesis chapter 5: Bi-Directional LSD Analysis + EMD
  kD2 = 2,    // Osada et al. 2001: D2 shape distribution, L1 between histograms
  kMlsd = 3,  // thesis chapter 4: Modified LSD points + maximum-weight bipartite matching
  kStrings = 4,  // Hong & Kim (seed 001): topological strings of SDF values + Hungarian matching
  kReeb = 5,  // Hilaga et al. 2001: multiresolution Reeb graph + coarse-to-fine topology matching
  kFused = 6,  // kBdla's features, kStrings' strings and kHeat's descriptor of one mesh: (EMD + w S) H^b
  kHeat = 7,   // Sun et al. 2009 / TreeSha (seed 004): quantiles of the heat kernel signature, L1
  kTreeSha = 8,  // TreeSha (seed 004): the tree of autodiffusion maxima across scales, graph kernel distance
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

class Signature {
 public:
  // An empty BDLA signature (a BdlaSignature without features).
  Signature();
  // A signature holding `payload`, of the kind P::kKind.
  template <class P, class = decltype(P::kKind)>
  explicit Signature(P payload) : kind_(P::kKind), payload_(std::move(payload)) {}

  SignatureKind kind() const { return kind_; }

  // The payload; Error(kInvalidArgument) "a signature of kind 7 where one of kind 1 is needed" when
  // the signature is of another kind.
  template <class P>
  const P& as() const {
    const P* p = std::any_cast<P>(&payload_);
    if (!p) wrong_kind(P::kKind);
    return *p;
  }
  template <class P>
  P& as() {
    P* p = std::any_cast<P>(&payload_);
    if (!p) wrong_kind(P::kKind);
    return *p;
  }
  // The payload, or nullptr when the signature is of another kind.
  template <class P>
  const P* find() const {
    return std::any_cast<P>(&payload_);
  }
  template <class P>
  P* find() {
    return std::any_cast<P>(&payload_);
  }

 private:
  [[noreturn]] void wrong_kind(SignatureKind wanted) const;

  SignatureKind kind_;
  std::any payload_;
};

}  // namespace topomatch
