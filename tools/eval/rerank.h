// Unsupervised re-ranking of a library against itself: from the n x n distance matrix of a set of
// models, new rankings that use the set's own neighbourhood structure (who is near whom) instead of
// each distance alone. Three published methods:
//
// - rl_sim: RL-Sim, ranked-list similarity (Pedronette & Torres, "Image re-ranking and rank
//   aggregation based on similarity of ranked lists", Pattern Recognition 46(8), 2013).
// - k_reciprocal: k-reciprocal encoding with local query expansion and a Jaccard distance (Zhong,
//   Zheng, Cao & Li, "Re-ranking person re-identification with k-reciprocal encoding", CVPR 2017).
// - diffusion: manifold ranking on the k-NN graph, f = (I - alpha S)^-1 y (Zhou et al. 2004, as
//   used for retrieval by Donoser & Bischof, CVPR 2013, and Iscen et al., CVPR 2017).
//
// Input: row-major n x n distances, row q from query q (need not be symmetric; diffusion uses
// (d_qj + d_jq) / 2); the diagonal is ignored. Off the diagonal the values must be finite
// (kNonFinite otherwise) and >= 0 (kInvalidArgument).
//
// Output: a rank matrix, row-major n x n: out[q n + j] is the position of j in q's re-ranked list,
// 0 for j == q (the query itself always first), then 1 .. n-1, so each row is a permutation and has
// no ties. Ranking a row by ascending value (as evaluate_retrieval does) gives the re-ranked list.
// Where a method's own score ties, the original distance decides, then the smaller index: the
// result is deterministic, and permuting the models permutes it unless original distances tie.
//
// N(q, k) below is q's k-NN list by the original distance with q itself first (so it has k entries
// counting q, or k + 1 where a method counts neighbours apart from q, as the papers do).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace topomatch {

// RL-Sim (Pedronette & Torres 2013, with their intersection measure). In each of
// `iterations` rounds t = 0, 1, ..., every q re-sorts the first `list_length` entries of its
// current ranked list tau_q by descending psi(tau_q, tau_j, k + t), where
//   psi(tau_q, tau_j, k) = sum_{d=1..k} |tau_q[1..d] intersect tau_j[1..d]| / k
// (the first d entries of both lists, the query counted in its own list); entries after
// list_length keep their order. Every round reads the lists of the round before.
// Cost: O(iterations x n x list_length x (k + iterations)) time, O(n^2) memory.
struct RlSimOptions {
  size_t k = 15;           // neighbourhood size of the first round, counting the query: 1 .. n
  size_t iterations = 3;   // rounds, each with k one larger: 1 .. 1000
  size_t list_length = 0;  // entries of each list re-sorted (L in the paper); 0 = the whole list
};

// k-reciprocal encoding (Zhong et al. 2017, section 3). With the distances of each row divided by
// the row's largest, d~:
//   R(q, k) = {g in N(q, k + 1) : q in N(g, k + 1)}, the k-reciprocal neighbours (q among them);
//   R*(q) = R(q, k1) united with every R(g, ceil(k1 / 2)), g in R(q, k1), that has at least 2/3
//     of its members in R(q, k1);
//   V_q[g] = exp(-d~(q, g)) on R*(q), 0 elsewhere, normalised to sum 1;
//   V_q replaced by the mean of V_g over g in N(q, k2), q included (local query expansion);
//   d_J(q, g) = 1 - sum_i min(V_q[i], V_g[i]) / sum_i max(V_q[i], V_g[i]) (Jaccard distance);
//   d*(q, g) = (1 - lambda) d_J(q, g) + lambda d~(q, g), compared to within 2^-40 (so that sums
//     equal but for their order tie, and the original distance orders them).
// Cost: O(n^2 log n) for the k-NN lists, O(n s^2) for the Jaccard sums with s the mean support of
// V (about k1 to k1 x k2), O(n^2) memory.
struct KReciprocalOptions {
  size_t k1 = 20;       // reciprocal neighbourhood, not counting the query: 1 .. n - 1
  size_t k2 = 6;        // query expansion over N(q, k2), counting q: 1 .. n (1 = no expansion)
  double lambda = 0.3;  // weight of the original distance: 0 .. 1
};

// Diffusion: W holds a_qj = exp(-d_qj^2 / (sigma_q sigma_j)) (sigma_q = q's distance to its k-th
// neighbour; the self-tuning scale of Zelnik-Manor & Perona 2004) for the pairs where j is among
// q's k nearest or q among j's, 0 elsewhere; S = D^-1/2 W D^-1/2 (D = diag of W's row sums); q's
// list ranks j by descending F_qj of F = (I - alpha S)^-1, solved column by column by conjugate
// gradients to a relative residual of `tolerance` (the offline form of Iscen et al. 2017).
// A sigma of 0 (k-th neighbour at distance 0) is replaced by the smallest positive sigma, or 1.
// As alpha -> 1 on a connected graph, F tends to a multiple of D^1/2 1 1^T D^1/2, the same order
// (by degree) for every query; smaller alpha keeps more of each query's own neighbourhood.
// Cost: O(n^2 log n) for the k-NN lists, O(n c n k) for the solves (c conjugate-gradient steps,
// growing like sqrt(1 / (1 - alpha)) log(1 / tolerance)), O(n^2) memory.
struct DiffusionOptions {
  size_t k = 10;            // neighbours of each node in the graph, not counting itself: 1 .. n - 1
  double alpha = 0.99;      // 0 < alpha < 1: how far the diffusion spreads
  double tolerance = 1e-9;  // conjugate-gradient relative residual: (0, 0.1]
};

// kInvalidArgument for a matrix that is not square or is empty, or an option out of its range.
std::vector<double> rerank_rl_sim(const std::vector<double>& distances, const RlSimOptions& options = {});
std::vector<double> rerank_k_reciprocal(const std::vector<double>& distances, const KReciprocalOptions& options = {});
std::vector<double> rerank_diffusion(const std::vector<double>& distances, const DiffusionOptions& options = {});

// One of the above chosen by name, for front ends (the CLI's eval --rerank).
enum class RerankMethod { kNone, kRlSim, kKReciprocal, kDiffusion };

struct RerankOptions {
  RerankMethod method = RerankMethod::kNone;  // kNone: the ranks of the distances themselves
  RlSimOptions rl_sim;
  KReciprocalOptions k_reciprocal;
  DiffusionOptions diffusion;
};

// The rank matrix of the chosen method (for kNone: of the distances, with the same rules).
std::vector<double> rerank(const std::vector<double>& distances, const RerankOptions& options);

// The option checks of rerank for n models, without a matrix (kInvalidArgument as above), so that a
// front end can refuse a setting before it computes the distances.
void check_rerank_options(const RerankOptions& options, size_t n);

// "none", "rl-sim", "k-reciprocal", "diffusion"; parse returns false for another name.
const char* rerank_method_name(RerankMethod method);
bool parse_rerank_method(const std::string& name, RerankMethod* method);

}  // namespace topomatch
