// The ground distance between two topological features (thesis Eq. 5.18):
//   d(U1, U2) = W1 |G1 - G2| + W2 L(K1, K2) + W3 L(A1, A2) + W4 L(H1, H2) [+ Wk |kind1 - kind2|]
// with L the L1 distance of two 20-band histograms divided by its largest possible value (20 for
// K and H, whose bands lie in [0, 1]; 2 for A, which sums to 1), so each term lies in [0, 1],
// and W1 + W2 + W3 + W4 = 1.
//
// It is a weighted L1 NORM OF THE DIFFERENCE of the feature vectors [G | K | A | H | kind]:
// d(x, y) = ||D (x - y)||_1 with D diagonal and non-negative. So it is a metric (a pseudometric
// when a weight is 0) and the EMD over it is a metric for signatures of equal total weight; and
// because it is a norm, ||c1 - c2|| of the weighted centroids c1, c2 (weighted_centroid) is a
// lower bound of the EMD of every feasible transport between two signatures of total weight 1
// (Rubner, Tomasi, Guibas 2000, Sec. 4.3.1), which the index uses to prune.
#pragma once

#include "signature/bdla_features.h"

#include <array>
#include <cstddef>
#include <vector>

namespace topomatch {

struct GroundDistanceOptions {
  // Defaults chosen by bench/tune_weights over W1..W4 in steps of 0.1 on tosca5k and the 11
  // articulated SHREC 2007 classes (best summed NN + FT + ST + DCG; the whole plateau W1 = 0,
  // W3 = 0.1, W2 + W4 = 0.9 scores within 1%; the same optimum with 2 and with 4 LSD seeds).
  // The thesis's equal weights rank lower: the
  // normalised geodesic sum moves with pose more than it separates classes on these sets.
  double w_geodesic = 0.0;   // W1: normalised geodesic sum
  double w_curvature = 0.4;  // W2: K histogram
  double w_area = 0.1;       // W3: A histogram
  double w_distance = 0.5;   // W4: H histogram
  // Extra coordinate 0 (point) / 1 (ring), weighted apart from W1..W4 (not in their sum of 1):
  // > 0 penalises matching a point with a ring and keeps the distance a norm. 0 = the thesis.
  double kind_penalty = 0.0;
};

// [G_norm | K(20) | A(20) | H(20) | kind], unscaled (the feature's own values; kind 0 or 1).
constexpr int kFeatureVectorSize = 1 + 3 * kHistogramBands + 1;
using FeatureVector = std::array<double, kFeatureVectorSize>;

// Throws Error(kInvalidArgument) for a negative or non-finite weight, W1..W4 not summing to 1
// (within 1e-9), or a negative or non-finite kind_penalty.
void check_ground_distance_options(const GroundDistanceOptions& options);

// Throws Error(kInvalidArgument) if a value is not finite.
FeatureVector feature_vector(const BdlaFeature& feature);

// Eq. 5.18 on two feature vectors (any points of the vector space, e.g. centroids).
double ground_distance(const FeatureVector& a, const FeatureVector& b, const GroundDistanceOptions& options = {});
double ground_distance(const BdlaFeature& a, const BdlaFeature& b, const GroundDistanceOptions& options = {});

// The a.features.size() x b.features.size() cost matrix for the EMD, row-major:
// cost[i * m + j] = d(a.features[i], b.features[j]). Throws Error(kInvalidArgument) on bad
// options, a signature that is not of kind kBdla or kFused, or a non-finite feature value.
std::vector<double> ground_distance_matrix(const BdlaSignature& a, const BdlaSignature& b,
                                           const GroundDistanceOptions& options = {});

// The same matrix from feature vectors (the index keeps its signatures packed and unpacks them into
// vectors): cost[i * m + j] = d(a[i], b[j]), bit for bit what the Signature overload gives. Options are
// not checked here (callers check them once).
void ground_distance_matrix(const FeatureVector* a, size_t n, const FeatureVector* b, size_t m,
                            const GroundDistanceOptions& options, double* cost);


// sum_i weight_i x_i / sum_i weight_i over the features' vectors (Rubner 2000's centroid);
// all zeros for a signature without weight. Throws Error(kInvalidArgument) on a non-finite or
// negative weight or value.
FeatureVector weighted_centroid(const BdlaSignature& signature);

}  // namespace topomatch
