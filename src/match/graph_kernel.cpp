#include "match/graph_kernel.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>

namespace topomatch {
namespace {

// Eq. 3 restricted to the paths of l edges: sum over pairs of exp(-|x - y|^2 / l) (Eq. 4 with the
// Gaussians of Eq. 7, 8 and 11 multiplied out).
double same_length_sum(const std::vector<double>& a, const std::vector<double>& b, size_t l) {
  const size_t dim = 3 * l + 2;
  const double inv_l = 1.0 / static_cast<double>(l);
  double sum = 0;
  for (size_t i = 0; i < a.size(); i += dim)
    for (size_t j = 0; j < b.size(); j += dim) {
      double s = 0;
      for (size_t k = 0; k < dim; ++k) {
        const double d = a[i + k] - b[j + k];
        s += d * d;
      }
      sum += std::exp(-s * inv_l);
    }
  return sum;
}

}  // namespace

void check_graph_kernel_options(const GraphKernelOptions& o) {
  for (const double s : {o.sigma_degree, o.sigma_area, o.sigma_edge})
    if (!(s > 0) || !std::isfinite(s))
      fail(ErrorCode::kInvalidArgument,
           "TreeSha graph kernel: sigma_degree, sigma_area and sigma_edge must be finite and positive");
}

TreeShaPaths tree_sha_paths(const TreeShaSignature& tree, const GraphKernelOptions& options) {
  check_graph_kernel_options(options);
  const std::vector<uint32_t> degree = tree_sha_degrees(tree);
  const double kd = 1 / std::sqrt(2 * options.sigma_degree), ka = 1 / std::sqrt(2 * options.sigma_area),
               ke = 1 / std::sqrt(2 * options.sigma_edge);
  const std::vector<TreeShaNode>& nodes = tree.nodes;
  TreeShaPaths p;
  std::vector<uint32_t> path;
  for (size_t leaf = 1; leaf < nodes.size(); ++leaf) {
    if (degree[leaf] != 0) continue;
    path.clear();
    for (uint32_t v = static_cast<uint32_t>(leaf); v != kTreeShaNone; v = nodes[v].parent) path.push_back(v);
    std::reverse(path.begin(), path.end());  // root first
    const size_t l = path.size() - 1;
    if (p.by_length.size() <= l) p.by_length.resize(l + 1);
    std::vector<double>& out = p.by_length[l];
    out.push_back(kd * degree[path[0]]);
    out.push_back(ka * nodes[path[0]].area);
    for (size_t k = 1; k <= l; ++k) {
      out.push_back(ke * static_cast<double>(nodes[path[k - 1]].level - nodes[path[k]].level));
      out.push_back(kd * degree[path[k]]);
      out.push_back(ka * nodes[path[k]].area);
    }
  }
  p.self = tree_sha_kernel(p, p);
  return p;
}

double tree_sha_kernel(const TreeShaPaths& a, const TreeShaPaths& b) {
  double k = 0;
  for (size_t l = 1; l < std::min(a.by_length.size(), b.by_length.size()); ++l)
    if (!a.by_length[l].empty() && !b.by_length[l].empty()) k += same_length_sum(a.by_length[l], b.by_length[l], l);
  return k;
}

double tree_sha_kernel(const TreeShaSignature& a, const TreeShaSignature& b, const GraphKernelOptions& options) {
  return tree_sha_kernel(tree_sha_paths(a, options), tree_sha_paths(b, options));
}

double tree_sha_distance(const TreeShaPaths& a, const TreeShaPaths& b) {
  // A fixed order of the pair, so that d(a, b) and d(b, a) sum the same terms in the same order.
  const bool swap = a.self != b.self ? a.self > b.self : b.by_length < a.by_length;
  const TreeShaPaths& x = swap ? b : a;
  const TreeShaPaths& y = swap ? a : b;
  // K(T, T) >= the number of leaves >= 1 (each path against itself scores 1), so never 0.
  const double cosine = tree_sha_kernel(x, y) / std::sqrt(x.self * y.self);
  return std::sqrt(std::max(0.0, 2 - 2 * cosine));
}

double tree_sha_distance(const TreeShaSignature& a, const TreeShaSignature& b, const GraphKernelOptions& options) {
  // The times follow each shape's spectrum; their number fixes what the levels and weights mean.
  if (a.times.size() != b.times.size())
    fail(ErrorCode::kInvalidArgument,
         "TreeSha distance: the signatures have different numbers of times (described with different options)");
  return tree_sha_distance(tree_sha_paths(a, options), tree_sha_paths(b, options));
}

}  // namespace topomatch
