// TreeSha's graph kernel (seed 004, Sec. 3.3): the root-to-leaves shortest-path kernel of two
// trees (after Borgwardt & Kriegel 2005's shortest-path kernel),
//   K(T1, T2) = sum_{p in P_T1} sum_{q in P_T2} k_path(p, q)                       (Eq. 3)
// over the paths from the root to every leaf, where two paths of different lengths score 0 (Eq. 5)
// and two of l edges the geometric mean of their node and edge kernels, taken in step from the root
// (Eq. 4), with Gaussian kernels on the node's degree (Eq. 7) and basin area (Eq. 8) and on the
// edge's weight (Eq. 11), each exp(-(x - y)^2 / (2 sigma)) as the paper writes them (sigma a
// variance; the paper's exponents have lost their minus sign). Reading of Eq. 4: its product runs
// over nodes 1..l and edges 1..l-1 of paths of l + 1 nodes; here every node (the root to the leaf,
// l + 1 of them) and every edge (l) is in it, the 1/l power as written.
//
// Positive definite: for paths of l edges, k_path = exp(-|x_p - x_q|^2 / l) with x_p the path's
// degrees, areas and weights scaled by 1 / sqrt(2 sigma) (3 l + 2 numbers), a Gaussian kernel on
// R^(3l+2); paths of different lengths are orthogonal, so k_path is positive definite on all
// paths and K, a sum of it over the pairs (an R-convolution kernel), is too. So is the normalised
// kernel K(a, b) / sqrt(K(a, a) K(b, b)), and the distance it induces,
//   d(a, b) = sqrt(2 - 2 K(a, b) / sqrt(K(a, a) K(b, b)))
// (the brief's sqrt(k(a,a) + k(b,b) - 2 k(a,b)) on the normalised k, whose k(a,a) is 1), is the
// distance between the unit vectors of the two trees in the kernel's feature space: a metric
// (two different trees with proportional feature vectors would be at 0, a pseudometric).
#pragma once

#include "signature/tree_sha.h"

#include <cstddef>
#include <vector>

namespace topomatch {

// The kernels' sigmas (Sec. 4 of the paper: sigma_d = 3, sigma_a = 256, sigma_e = 3). The paper's
// sigma_a = 256 reads as for areas in percent (on shares in [0, 1] it would make every area alike),
// so on the shares kept here it is 256 / 100^2.
struct GraphKernelOptions {
  double sigma_degree = 3.0;   // Eq. 7, finite, > 0
  double sigma_area = 0.0256;  // Eq. 8, finite, > 0 (area shares)
  double sigma_edge = 3.0;     // Eq. 11, finite, > 0 (edge weights in time steps)
};

// Throws Error(kInvalidArgument) for a sigma that is not finite and positive.
void check_graph_kernel_options(const GraphKernelOptions& options);

// A tree's root-to-leaf paths as the kernel reads them: per path length l (edges), the paths'
// scaled features, 3 l + 2 numbers each (root's degree and area, then per step the edge's weight
// and the next node's degree and area). Built once per tree and options; kernel_of reuses it.
struct TreeShaPaths {
  std::vector<std::vector<double>> by_length;  // [l]: the paths of l edges, back to back
  double self = 0;                             // K(T, T)
};

// Throws check_tree_sha_tree's and check_graph_kernel_options' errors.
TreeShaPaths tree_sha_paths(const TreeShaSignature& tree, const GraphKernelOptions& options = {});

// Eq. 3 on two trees' paths (built with the same options).
double tree_sha_kernel(const TreeShaPaths& a, const TreeShaPaths& b);
double tree_sha_kernel(const TreeShaSignature& a, const TreeShaSignature& b, const GraphKernelOptions& options = {});

// The distance of the normalised kernel above, in [0, sqrt 2]; symmetric to the bit (the pair is
// taken in a fixed order whichever comes first) and 0 for equal trees. Throws Error(kInvalidArgument)
// for trees with different numbers of times (the times themselves follow each shape's spectrum),
// and tree_sha_paths' errors.
double tree_sha_distance(const TreeShaSignature& a, const TreeShaSignature& b, const GraphKernelOptions& options = {});
double tree_sha_distance(const TreeShaPaths& a, const TreeShaPaths& b);

}  // namespace topomatch
