// The thesis's chapter-4 similarity (Sec. 4.3) between two MLSD signatures.
//   Eq. 4.7   Dist_tp(t1, t2) = W_t |G1 - G2| + (1 - W_t) L(V1, V2),  Sim_tp = 1 - Dist_tp,
//             with L the L2 distance of the two curvature distributions divided by its largest
//             value sqrt(2) (both sum to 1), so Dist_tp lies in [0, 1] and is a metric.
//   Eq. 4.8-4.9  c(M) of the maximum-weight maximum-cardinality bipartite matching between the
//             two point sets with Sim_tp as edge weight (solved by match/hungarian.h): |M| = n1 =
//             min(n1, n2) and c(M) <= n1.
//   Eq. 4.10  Sim_set = c(M) / n2 with n2 = max(n1, n2) (the larger set, so that unmatched points
//             lower the similarity; Eq. 4.9 bounds it by 1). Two empty sets: 1; one empty: 0.
//   Eq. 4.11  Sim_model = W_s Sim_set(saddles) + (1 - W_s) Sim_set(local maximum points).
// The distance returned is 1 - Sim_model, in [0, 1]: 0 for identical signatures, symmetric. It is
// the cost of an optimal matching in which each unmatched point costs 1, divided by n2; because
// n2 changes from pair to pair the triangle inequality is not guaranteed.
#pragma once

#include "signature/mlsd_features.h"

#include <cstdint>
#include <vector>

namespace topomatch {

struct MlsdDistanceOptions {
  double w_t = 0.5;  // Eq. 4.7 weight of the geodesic sum (the thesis's experiments: 0.5)
  double w_s = 0.5;  // Eq. 4.11 weight of the saddles (the thesis's experiments: 0.5)
};

struct MlsdPointPair {
  uint32_t a = 0;       // index into a.points
  uint32_t b = 0;       // index into b.points
  double distance = 0;  // Dist_tp
  double share = 0;     // its part of the final distance's "1 - Sim": W / n2 per matched pair
};

struct MlsdMatch {
  double distance = 0;               // 1 - Sim_model
  double similarity_maxima = 1;      // Eq. 4.10 for the local maximum points
  double similarity_saddles = 1;     // Eq. 4.10 for the saddles
  std::vector<MlsdPointPair> pairs;  // maxima pairs, then saddle pairs, by index in a
};

// Throws Error(kInvalidArgument) for w_t or w_s outside [0, 1] or not finite.
void check_mlsd_distance_options(const MlsdDistanceOptions& options);

// Eq. 4.7's Dist_tp. Throws Error(kInvalidArgument) for a non-finite value.
double mlsd_point_distance(const MlsdPoint& a, const MlsdPoint& b, double w_t);

// Throws Error(kInvalidArgument) when a signature is not of kind kMlsd, has no points, or holds
// a non-finite value, or for bad options.
MlsdMatch mlsd_match(const MlsdSignature& a, const MlsdSignature& b, const MlsdDistanceOptions& options = {});
double mlsd_distance(const MlsdSignature& a, const MlsdSignature& b, const MlsdDistanceOptions& options = {});

}  // namespace topomatch
