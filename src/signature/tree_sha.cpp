#include "signature/tree_sha.h"

#include "core/error.h"
#include "geometry/laplace_spectrum.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace topomatch {
namespace {

// Eigenvalues below this (unit-area mesh, where lambda_1 is tens) are the zero modes.
constexpr double kZeroEigenvalue = 1e-8;
// Consecutive eigenvalues within this relative gap are one cluster (one eigenspace, split by the mesh).
constexpr double kClusterGap = 0.01;

struct UnionFind {
  std::vector<uint32_t> up;
  explicit UnionFind(size_t n) : up(n) { std::iota(up.begin(), up.end(), 0u); }
  uint32_t find(uint32_t v) {
    while (up[v] != v) v = up[v] = up[up[v]];
    return v;
  }
};

[[noreturn]] void bad_tree(size_t node, const std::string& what) {
  fail(ErrorCode::kInvalidArgument, "TreeSha signature node " + std::to_string(node) + ": " + what);
}

}  // namespace

void check_tree_sha_options(const TreeShaOptions& o) {
  if (o.eigenpairs < 2 || o.eigenpairs > kMaxTreeShaEigenpairs)
    fail(ErrorCode::kInvalidArgument,
         "TreeSha: eigenpairs must be in [2, " + std::to_string(kMaxTreeShaEigenpairs) + "]");
  if (o.times < 2 || o.times > kMaxTreeShaTimes)
    fail(ErrorCode::kInvalidArgument, "TreeSha: times must be in [2, " + std::to_string(kMaxTreeShaTimes) + "]");
  if (!(std::isfinite(o.min_time_factor) && std::isfinite(o.max_time_factor) && o.min_time_factor > 0 &&
        o.max_time_factor > o.min_time_factor))
    fail(ErrorCode::kInvalidArgument, "TreeSha: need 0 < min_time_factor < max_time_factor, both finite");
  if (!(o.persistence >= 0 && o.persistence <= 1))
    fail(ErrorCode::kInvalidArgument, "TreeSha: persistence must be in [0, 1]");
}

AdfMaxima adf_maxima(const SurfaceMesh& mesh, const std::vector<double>& f, const std::vector<double>& mass,
                     double threshold) {
  const uint32_t n = mesh.n_vertices();
  std::vector<uint32_t> order;
  order.reserve(n);
  for (uint32_t v = 0; v < n; ++v)
    if (mass[v] > 0) order.push_back(v);
  // Highest first; ties by the lower vertex index, so "higher" is a strict total order.
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return f[a] > f[b] || (f[a] == f[b] && a < b); });
  std::vector<uint32_t> rank(n, kTreeShaNone);
  for (uint32_t i = 0; i < order.size(); ++i) rank[order[i]] = i;

  // `cluster`: the clustering of [SOCG10] (basins); `elder`: plain 0-dimensional persistence, which
  // always merges (the younger maximum dies), for the persistence of the maxima that survive.
  UnionFind cluster(n), elder(n);
  std::vector<double> death(n, NAN);
  std::vector<double> lowest(n, HUGE_VAL);  // per elder root: the lowest value of its component
  const std::vector<uint32_t>& offsets = mesh.adjacency_offsets();
  const std::vector<uint32_t>& targets = mesh.adjacency_targets();
  for (const uint32_t v : order) {
    uint32_t up = kTreeShaNone;  // the highest neighbour already swept (steepest ascent)
    for (uint32_t k = offsets[v]; k < offsets[v + 1]; ++k) {
      const uint32_t u = targets[k];
      if (rank[u] < rank[v] && (up == kTreeShaNone || rank[u] < rank[up])) up = u;
    }
    if (up == kTreeShaNone) {
      lowest[v] = f[v];
      continue;  // a local maximum: a new cluster
    }
    cluster.up[v] = cluster.find(up);
    const uint32_t e = elder.find(up);
    elder.up[v] = e;
    lowest[e] = f[v];  // v is the lowest swept so far
    for (uint32_t k = offsets[v]; k < offsets[v + 1]; ++k) {
      const uint32_t u = targets[k];
      if (rank[u] > rank[v]) continue;
      uint32_t a = elder.find(u), b = elder.find(v);
      if (a != b) {
        if (rank[a] > rank[b]) std::swap(a, b);  // a the elder (higher) maximum
        death[b] = f[v];
        elder.up[b] = a;
        lowest[a] = f[v];
      }
      a = cluster.find(u), b = cluster.find(v);
      if (a == b) continue;
      if (rank[a] > rank[b]) std::swap(a, b);
      if (f[b] - f[v] <= threshold) cluster.up[b] = a;  // the lower one does not persist: it joins
    }
  }

  AdfMaxima out;
  out.basin.assign(n, kTreeShaNone);
  std::vector<uint32_t> index_of(n, kTreeShaNone);
  for (const uint32_t v : order)
    if (cluster.find(v) == v) {
      index_of[v] = static_cast<uint32_t>(out.vertex.size());
      out.vertex.push_back(v);
      // A component's highest never dies: its persistence reaches the component's lowest value.
      out.persistence.push_back(std::isnan(death[v]) ? f[v] - lowest[elder.find(v)] : f[v] - death[v]);
    }
  out.area.assign(out.vertex.size(), 0.0);
  for (const uint32_t v : order) {
    const uint32_t i = index_of[cluster.find(v)];
    out.basin[v] = i;
    out.area[i] += mass[v];
  }
  return out;
}

TreeShaScales tree_sha_scales(const SurfaceMesh& mesh, const TreeShaOptions& options) {
  check_tree_sha_options(options);
  LaplaceSpectrumOptions so;
  so.count = options.eigenpairs;
  const LaplaceSpectrum spectrum = laplace_spectrum(mesh, so);
  const std::vector<double>& lambda = spectrum.values;

  // The modes summed: the non-zero eigenvalues up to the last cluster, which is left out (tree_sha.h).
  size_t first = 0;
  while (first < lambda.size() && lambda[first] < kZeroEigenvalue) ++first;
  if (first == lambda.size()) fail(ErrorCode::kInvalidMesh, "TreeSha: the mesh has no non-zero Laplacian eigenvalue");
  size_t end = lambda.size();
  while (end > first + 1 && lambda[end - 1] <= (1 + kClusterGap) * lambda[end - 2]) --end;
  if (end > first + 1) --end;  // the last cluster itself, unless it is all there is
  const double t_min = options.min_time_factor * std::log(10.0) / lambda[end - 1];
  const double t_max = options.max_time_factor * std::log(10.0) / lambda[first];

  TreeShaScales s;
  s.times.resize(options.times);
  const double lo = std::log(t_min), hi = std::log(t_max);
  for (uint32_t i = 0; i < options.times; ++i) s.times[i] = std::exp(lo + (hi - lo) * i / (options.times - 1));

  const Eigen::Index n = spectrum.vectors.rows();
  const Eigen::Index k = static_cast<Eigen::Index>(end - first);
  const Eigen::MatrixXd squares = spectrum.vectors.middleCols(static_cast<Eigen::Index>(first), k).cwiseAbs2();
  Eigen::VectorXd decay(k);
  Eigen::VectorXd value(n);
  for (const double t : s.times) {
    double trace = 0;  // the mean over the unit-area surface of the modes summed: sum exp(-lambda t)
    for (Eigen::Index i = 0; i < k; ++i) trace += decay[i] = std::exp(-lambda[first + static_cast<size_t>(i)] * t);
    value.noalias() = squares * (decay / trace);
    s.adf.emplace_back(value.data(), value.data() + n);
    s.maxima.push_back(adf_maxima(mesh, s.adf.back(), spectrum.mass, options.persistence));
  }
  return s;
}

TreeShaSignature tree_sha_from_scales(const SurfaceMesh& mesh, const TreeShaScales& scales) {
  const uint32_t levels = static_cast<uint32_t>(scales.maxima.size());
  // The unpruned tree: node per (level, maximum), parent by the basin of the next level.
  struct Raw {
    uint32_t parent, level, vertex;
    double area, persistence;
  };
  std::vector<Raw> raw;
  std::vector<uint32_t> level_start(levels + 1);
  for (uint32_t j = 0; j < levels; ++j) {
    level_start[j] = static_cast<uint32_t>(raw.size());
    const AdfMaxima& m = scales.maxima[j];
    for (size_t i = 0; i < m.vertex.size(); ++i)
      raw.push_back({kTreeShaNone, j, m.vertex[i], m.area[i], m.persistence[i]});
  }
  level_start[levels] = static_cast<uint32_t>(raw.size());
  const uint32_t root = static_cast<uint32_t>(raw.size());
  raw.push_back({kTreeShaNone, levels, kTreeShaNone, 1.0, 0.0});
  if (raw.size() > kMaxTreeShaNodes)
    fail(ErrorCode::kLimitExceeded,
         "TreeSha: " + std::to_string(raw.size()) + " nodes, over the limit of " + std::to_string(kMaxTreeShaNodes));
  for (uint32_t j = 0; j + 1 < levels; ++j)
    for (uint32_t i = level_start[j]; i < level_start[j + 1]; ++i)
      raw[i].parent = level_start[j + 1] + scales.maxima[j + 1].basin[raw[i].vertex];

  // Pruning before the root goes in (Sec. 3.2, Fig. 1 e-f): top-down, a node with one child that
  // is its parent's only child goes, its child taking its parent. Removing it changes no count, so
  // one pass from the top finds every such node, the chains included.
  std::vector<uint32_t> children(raw.size(), 0);
  for (uint32_t i = 0; i < root; ++i)
    if (raw[i].parent != kTreeShaNone) ++children[raw[i].parent];
  std::vector<bool> removed(raw.size(), false);
  std::vector<uint32_t> only_child(raw.size(), kTreeShaNone);
  for (uint32_t i = 0; i < root; ++i)
    if (raw[i].parent != kTreeShaNone && children[raw[i].parent] == 1) only_child[raw[i].parent] = i;
  for (uint32_t j = levels; j-- > 0;)
    for (uint32_t i = level_start[j]; i < level_start[j + 1]; ++i) {
      const uint32_t p = raw[i].parent;
      if (p == kTreeShaNone || children[i] != 1 || children[p] != 1) continue;
      removed[i] = true;
      raw[only_child[i]].parent = p;
      only_child[p] = only_child[i];
    }
  for (uint32_t i = level_start[levels - 1]; i < root; ++i) raw[i].parent = root;

  // Root first, then by level from the top, by vertex within a level.
  std::vector<uint32_t> keep;
  for (uint32_t i = 0; i < root; ++i)
    if (!removed[i]) keep.push_back(i);
  std::sort(keep.begin(), keep.end(), [&](uint32_t a, uint32_t b) {
    return raw[a].level > raw[b].level || (raw[a].level == raw[b].level && raw[a].vertex < raw[b].vertex);
  });
  keep.insert(keep.begin(), root);
  std::vector<uint32_t> new_index(raw.size(), kTreeShaNone);
  for (uint32_t i = 0; i < keep.size(); ++i) new_index[keep[i]] = i;

  TreeShaSignature t;
  t.times = scales.times;
  t.nodes.resize(keep.size());
  for (uint32_t i = 0; i < keep.size(); ++i) {
    const Raw& r = raw[keep[i]];
    TreeShaNode& node = t.nodes[i];
    node.parent = r.parent == kTreeShaNone ? kTreeShaNone : new_index[r.parent];
    node.level = r.level;
    node.vertex = r.vertex;
    node.area = std::min(1.0, r.area);  // a sum of masses may pass 1 by a rounding
    node.persistence = r.persistence;
    if (r.vertex != kTreeShaNone) {
      const Vec3& p = mesh.position(Vertex(r.vertex));
      node.position = {p.x(), p.y(), p.z()};
    }
  }
  return t;
}

TreeShaSignature tree_sha_signature(const SurfaceMesh& mesh, const TreeShaOptions& options) {
  return tree_sha_from_scales(mesh, tree_sha_scales(mesh, options));
}

void check_tree_sha_tree(const TreeShaSignature& t) {
  const size_t levels = t.times.size();
  if (levels < 2 || levels > kMaxTreeShaTimes)
    fail(ErrorCode::kInvalidArgument, "TreeSha signature has " + std::to_string(levels) + " times, not in [2, " +
                                          std::to_string(kMaxTreeShaTimes) + "]");
  for (size_t i = 0; i < levels; ++i)
    if (!std::isfinite(t.times[i]) || !(t.times[i] > 0) || (i > 0 && !(t.times[i] > t.times[i - 1])))
      fail(ErrorCode::kInvalidArgument, "TreeSha signature's times must be finite, positive, ascending");
  if (t.nodes.size() < 2 || t.nodes.size() > kMaxTreeShaNodes)
    fail(ErrorCode::kInvalidArgument, "TreeSha signature has " + std::to_string(t.nodes.size()) +
                                          " nodes, not in [2, " + std::to_string(kMaxTreeShaNodes) + "]");
  for (size_t i = 0; i < t.nodes.size(); ++i) {
    const TreeShaNode& n = t.nodes[i];
    if (i == 0) {
      if (n.parent != kTreeShaNone || n.level != levels || n.vertex != kTreeShaNone)
        bad_tree(i, "the root must come first, without parent or vertex, at level times.size()");
    } else {
      if (n.parent >= i) bad_tree(i, "its parent must come before it");
      if (n.level >= t.nodes[n.parent].level) bad_tree(i, "its level must be below its parent's");
      if (n.vertex == kTreeShaNone) bad_tree(i, "only the root has no vertex");
    }
    if (!(n.area >= 0 && n.area <= 1)) bad_tree(i, "its area must be in [0, 1]");
    if (!(n.persistence >= 0) || !std::isfinite(n.persistence)) bad_tree(i, "its persistence must be finite, >= 0");
    for (const double x : n.position)
      if (!std::isfinite(x)) bad_tree(i, "its position must be finite");
  }
}

std::vector<uint32_t> tree_sha_degrees(const TreeShaSignature& t) {
  check_tree_sha_tree(t);
  std::vector<uint32_t> degree(t.nodes.size(), 0);
  for (size_t i = 1; i < t.nodes.size(); ++i) ++degree[t.nodes[i].parent];
  return degree;
}

uint64_t tree_sha_memory_estimate(uint64_t n, const TreeShaOptions& options) {
  LaplaceSpectrumOptions so;
  so.count = std::max<uint32_t>(1, options.eigenpairs);
  // the spectrum, the squared eigenvectors, the ADF of every time, and per time the sort and the
  // two union-finds (rank, two parents, death, lowest, basin, index: 36 bytes a vertex)
  return laplace_spectrum_memory_estimate(n, so) + 8 * n * so.count + 8 * n * options.times + 40 * n;
}

}  // namespace topomatch
