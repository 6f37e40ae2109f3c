// TreeSha's graph kernel (seed 004, Sec. 3.3): Eq. 3-5 against a direct transcription, the
// normalised kernel's distance (zero on equal trees, symmetric to the bit, the triangle inequality
// on thousands of triples of generated trees and of real TOSCA and SHREC 2007 trees, a Gram matrix
// without negative eigenvalues), invariance on a creature, bad options, and its time.
#include "core/error.h"
#include "io/mesh_io.h"
#include "match/graph_kernel.h"
#include "mesh/repair.h"
#include "signature/tree_sha.h"
#include "support/error_code.h"
#include "support/mesh_variants.h"
#include "support/missing.h"
#include "support/shared_data.h"
#include "synth/articulated.h"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace topomatch {
namespace {

using testing::code_of;

// xorshift, for reproducible generated trees.
struct Draw {
  uint64_t x;
  uint64_t next() {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    return x;
  }
  double unit() { return static_cast<double>(next() >> 11) / 9007199254740992.0; }
  uint32_t below(uint32_t n) { return static_cast<uint32_t>(next() % n); }
};

// A random tree of the layout TreeShaNode describes: 1..3 maxima at the top time, then per lower
// time a few, each under a random node of a higher level.
TreeShaSignature random_tree(uint64_t seed) {
  Draw d{seed * 0x9E3779B97F4A7C15ull + 7};
  TreeShaSignature t;
  for (int j = 0; j < 10; ++j) t.times.push_back(0.001 * std::pow(2.0, j));
  TreeShaNode root;
  root.level = 10;
  root.area = 1;
  t.nodes.push_back(root);
  for (int level = 9; level >= 0; --level) {
    const uint32_t count = level == 9 ? 1 + d.below(3) : d.below(4);
    const uint32_t higher = static_cast<uint32_t>(t.nodes.size());
    for (uint32_t k = 0; k < count; ++k) {
      TreeShaNode n;
      n.level = static_cast<uint32_t>(level);
      n.parent = level == 9 ? 0 : 1 + d.below(higher - 1);
      n.vertex = d.below(1000);
      n.area = d.unit() * 0.5;
      n.persistence = d.unit();
      t.nodes.push_back(n);
    }
  }
  return t;
}

// Eq. 3-5 and 7, 8, 11 written out: every root-to-leaf path, pairs of equal length only, the
// product of the kernels of every node and edge in step, to the power 1 / l.
double kernel_by_definition(const TreeShaSignature& a, const TreeShaSignature& b, const GraphKernelOptions& o) {
  const auto paths = [](const TreeShaSignature& t) {
    std::vector<uint32_t> degree(t.nodes.size(), 0);
    for (size_t i = 1; i < t.nodes.size(); ++i) ++degree[t.nodes[i].parent];
    std::vector<std::vector<uint32_t>> out;
    for (uint32_t i = 1; i < t.nodes.size(); ++i) {
      if (degree[i] != 0) continue;
      std::vector<uint32_t> p;
      for (uint32_t v = i; v != kTreeShaNone; v = t.nodes[v].parent) p.insert(p.begin(), v);
      out.push_back(p);
    }
    return std::make_pair(out, degree);
  };
  const auto [pa, da] = paths(a);
  const auto [pb, db] = paths(b);
  const auto g = [](double x, double y, double sigma) { return std::exp(-(x - y) * (x - y) / (2 * sigma)); };
  double k = 0;
  for (const auto& p : pa)
    for (const auto& q : pb) {
      if (p.size() != q.size()) continue;  // Eq. 5
      const size_t l = p.size() - 1;
      double prod = 1;
      for (size_t i = 0; i <= l; ++i) {
        const TreeShaNode &u = a.nodes[p[i]], &v = b.nodes[q[i]];
        prod *= g(da[p[i]], db[q[i]], o.sigma_degree) * g(u.area, v.area, o.sigma_area);  // Eq. 6-8
        if (i < l) {
          const double wu = a.nodes[p[i]].level - a.nodes[p[i + 1]].level;
          const double wv = b.nodes[q[i]].level - b.nodes[q[i + 1]].level;
          prod *= g(wu, wv, o.sigma_edge);  // Eq. 11
        }
      }
      k += std::pow(prod, 1.0 / static_cast<double>(l));  // Eq. 4
    }
  return k;
}

struct TriangleCount {
  size_t triples = 0, violations = 0;
  double worst = 0;  // largest d(i, j) - d(i, k) - d(k, j)
};

// Every ordered triple of the distance matrix.
TriangleCount triangle_inequality(const std::vector<std::vector<double>>& d) {
  TriangleCount c;
  const size_t n = d.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j)
      for (size_t k = 0; k < n; ++k) {
        ++c.triples;
        const double excess = d[i][j] - d[i][k] - d[k][j];
        c.worst = std::max(c.worst, excess);
        c.violations += excess > 1e-12;
      }
  return c;
}

std::vector<std::vector<double>> distances(const std::vector<TreeShaSignature>& trees) {
  std::vector<TreeShaPaths> paths;
  for (const auto& t : trees) paths.push_back(tree_sha_paths(t));
  std::vector<std::vector<double>> d(trees.size(), std::vector<double>(trees.size()));
  for (size_t i = 0; i < trees.size(); ++i)
    for (size_t j = 0; j < trees.size(); ++j) d[i][j] = tree_sha_distance(paths[i], paths[j]);
  return d;
}

// The smallest eigenvalue of the normalised kernel's Gram matrix (>= 0 up to rounding when the
// kernel is positive definite).
double smallest_gram_eigenvalue(const std::vector<TreeShaSignature>& trees) {
  std::vector<TreeShaPaths> paths;
  for (const auto& t : trees) paths.push_back(tree_sha_paths(t));
  const Eigen::Index n = static_cast<Eigen::Index>(trees.size());
  Eigen::MatrixXd g(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      g(i, j) = tree_sha_kernel(paths[i], paths[j]) / std::sqrt(paths[i].self * paths[j].self);
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(g, Eigen::EigenvaluesOnly).eigenvalues()[0];
}

TEST(GraphKernel, kernel_is_eq_3_to_5_written_out) {
  for (const GraphKernelOptions& o : {GraphKernelOptions{}, GraphKernelOptions{1.0, 0.5, 0.7}}) {
    for (uint64_t seed = 1; seed <= 40; ++seed) {
      const TreeShaSignature a = random_tree(seed), b = random_tree(seed + 100);
      const double want = kernel_by_definition(a, b, o);
      EXPECT_NEAR(tree_sha_kernel(a, b, o), want, 1e-12 * want) << seed;
      EXPECT_NEAR(tree_sha_paths(a, o).self, kernel_by_definition(a, a, o), 1e-12 * want) << seed;
    }
  }
  // Two one-path trees root - top - leaf: one pair of length 2.
  TreeShaSignature a;
  a.times = {1, 2};
  a.nodes.resize(3);
  a.nodes[0].level = 2;
  a.nodes[0].area = 1;
  a.nodes[1] = {0, 1, 5, {}, 0.6, 0.1};
  a.nodes[2] = {1, 0, 7, {}, 0.2, 0.1};
  TreeShaSignature b = a;
  b.nodes[2].area = 0.3;
  const GraphKernelOptions o;
  // Degrees 1, 1, 0 and weights 1, 1 agree; only the leaf's area differs: exp(-0.1^2 / (2 sigma_a))^(1/2).
  EXPECT_NEAR(tree_sha_kernel(a, b), std::exp(-0.01 / (2 * o.sigma_area) / 2), 1e-15);
}

TEST(GraphKernel, distance_is_zero_on_equal_trees_symmetric_and_obeys_the_triangle_inequality_on_generated_trees) {
  std::vector<TreeShaSignature> trees;
  for (uint64_t seed = 1; seed <= 40; ++seed) trees.push_back(random_tree(seed));
  const auto d = distances(trees);
  for (size_t i = 0; i < trees.size(); ++i) {
    EXPECT_EQ(d[i][i], 0.0);
    EXPECT_EQ(tree_sha_distance(trees[i], TreeShaSignature(trees[i])), 0.0);
    for (size_t j = 0; j < trees.size(); ++j) {
      EXPECT_EQ(d[i][j], d[j][i]) << i << " " << j;
      EXPECT_GE(d[i][j], 0.0);
      EXPECT_LE(d[i][j], std::sqrt(2.0));
      if (i != j) {
        EXPECT_GT(d[i][j], 0.0) << i << " " << j;
      }
    }
  }
  const TriangleCount c = triangle_inequality(d);
  std::printf("  generated: %zu triples, %zu violations (> 1e-12), worst excess %.3g\n", c.triples, c.violations,
              c.worst);
  EXPECT_EQ(c.triples, 64000u);
  EXPECT_EQ(c.violations, 0u);
  const double lowest = smallest_gram_eigenvalue(trees);
  std::printf("  smallest eigenvalue of the normalised Gram matrix: %.3g\n", lowest);
  EXPECT_GT(lowest, -1e-12);
  // Other sigmas: still a metric.
  std::vector<TreeShaPaths> paths;
  for (const auto& t : trees) paths.push_back(tree_sha_paths(t, GraphKernelOptions{0.5, 0.01, 0.5}));
  std::vector<std::vector<double>> sharp(trees.size(), std::vector<double>(trees.size()));
  for (size_t i = 0; i < trees.size(); ++i)
    for (size_t j = 0; j < trees.size(); ++j) sharp[i][j] = tree_sha_distance(paths[i], paths[j]);
  EXPECT_EQ(triangle_inequality(sharp).violations, 0u);
}

// TreeSha trees of every stride-th mesh of a real set, described directly (no proxy).
std::vector<TreeShaSignature> real_trees(const std::string& set, size_t stride, std::vector<std::string>* labels) {
  std::vector<TreeShaSignature> out;
  const auto rows = testing::labelled_set(set);
  for (size_t i = 0; i < rows.size(); i += stride) {
    out.push_back(tree_sha_signature(repair_mesh(read_mesh_file(rows[i].path, MeshFormat::kAuto)).mesh));
    labels->push_back(rows[i].label);
  }
  return out;
}

TEST(GraphKernel, distance_obeys_the_triangle_inequality_on_real_tosca_and_shrec_trees) {
  std::vector<std::string> labels;
  std::vector<TreeShaSignature> trees = real_trees("tosca5k", 3, &labels);
  if (trees.empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  const size_t tosca = trees.size();
  for (TreeShaSignature& t : real_trees("shrec07-watertight", 25, &labels)) trees.push_back(std::move(t));
  size_t nodes = 0, leaves = 0;
  for (const auto& t : trees) {
    const std::vector<uint32_t> degree = tree_sha_degrees(t);
    nodes += t.nodes.size();
    leaves += static_cast<size_t>(std::count(degree.begin(), degree.end(), 0u));
  }
  std::printf("  %zu tosca5k and %zu shrec07 trees: %.1f nodes, %.1f leaves on average\n", tosca, trees.size() - tosca,
              static_cast<double>(nodes) / trees.size(), static_cast<double>(leaves) / trees.size());
  const auto d = distances(trees);
  for (size_t i = 0; i < trees.size(); ++i) {
    EXPECT_EQ(d[i][i], 0.0);
    for (size_t j = 0; j < trees.size(); ++j) EXPECT_EQ(d[i][j], d[j][i]);
  }
  const TriangleCount c = triangle_inequality(d);
  std::printf("  real: %zu triples, %zu violations (> 1e-12), worst excess %.3g\n", c.triples, c.violations, c.worst);
  EXPECT_GE(c.triples, 27000u);
  EXPECT_EQ(c.violations, 0u);
  const double lowest = smallest_gram_eigenvalue(trees);
  std::printf("  smallest eigenvalue of the normalised Gram matrix: %.3g\n", lowest);
  EXPECT_GT(lowest, -1e-9);
  // How the distance ranks tosca5k: the nearest other tree of each is of its class how often.
  size_t hits = 0;
  for (size_t i = 0; i < tosca; ++i) {
    size_t best = i == 0 ? 1 : 0;
    for (size_t j = 0; j < tosca; ++j)
      if (j != i && d[i][j] < d[i][best]) best = j;
    hits += labels[best] == labels[i];
  }
  std::printf("  tosca5k (every 3rd mesh): nearest neighbour of the same class %zu of %zu\n", hits, tosca);
}

TEST(GraphKernel, a_creature_moved_scaled_and_retessellated_stays_closer_than_other_creatures) {
  const auto soup = [](CreatureClass c, uint64_t seed) {
    CreatureOptions o;
    o.creature = c;
    o.seed = seed;
    o.resolution = 48;
    return make_creature(o);
  };
  const auto tree = [](const TriangleSoup& s) { return tree_sha_signature(repair_mesh(s).mesh); };
  for (const CreatureClass c : {CreatureClass::kBiped, CreatureClass::kQuadruped, CreatureClass::kHand}) {
    const TriangleSoup s = soup(c, 1);
    const TreeShaSignature a = tree(s);
    const double moved = tree_sha_distance(a, tree(testing::moved_and_scaled(s)));
    const double subdivided = tree_sha_distance(a, tree(testing::subdivided(s)));
    double other = HUGE_VAL;
    for (const CreatureClass o : {CreatureClass::kBiped, CreatureClass::kQuadruped, CreatureClass::kHand,
                                  CreatureClass::kOctopus, CreatureClass::kTable})
      if (o != c) other = std::min(other, tree_sha_distance(a, tree(soup(o, 1))));
    std::printf("  %-9s moved+scaled %.2g, subdivided %.4f, nearest other class %.4f\n", creature_class_name(c), moved,
                subdivided, other);
    EXPECT_LT(moved, 1e-6);
    EXPECT_LT(subdivided, 0.5 * other);
  }
}

TEST(GraphKernel, bad_options_and_mismatched_trees_are_refused) {
  const TreeShaSignature a = random_tree(1), b = random_tree(2);
  for (const double bad : {0.0, -1.0, static_cast<double>(NAN), 1e300 * 1e300}) {
    GraphKernelOptions o;
    o.sigma_degree = bad;
    EXPECT_EQ(code_of([&] { check_graph_kernel_options(o); }), ErrorCode::kInvalidArgument) << bad;
    o = GraphKernelOptions{};
    o.sigma_area = bad;
    EXPECT_EQ(code_of([&] { tree_sha_distance(a, b, o); }), ErrorCode::kInvalidArgument) << bad;
    o = GraphKernelOptions{};
    o.sigma_edge = bad;
    EXPECT_EQ(code_of([&] { tree_sha_kernel(a, b, o); }), ErrorCode::kInvalidArgument) << bad;
  }
  TreeShaSignature fewer = b;  // described with 9 times
  fewer.times.pop_back();
  EXPECT_EQ(code_of([&] { tree_sha_distance(a, fewer); }), ErrorCode::kInvalidArgument);
  TreeShaSignature broken = b;
  broken.nodes[1].parent = 5;
  EXPECT_EQ(code_of([&] { tree_sha_distance(a, broken); }), ErrorCode::kInvalidArgument);
}

TEST(GraphKernel, comparison_time_on_real_sized_trees) {
  // Not an assertion: the time of one distance (both trees' paths built, three kernel sums) on
  // trees of creatures, printed for docs/KINDS.md.
  std::vector<TreeShaSignature> trees;
  for (const CreatureClass c :
       {CreatureClass::kBiped, CreatureClass::kQuadruped, CreatureClass::kHand, CreatureClass::kOctopus}) {
    CreatureOptions o;
    o.creature = c;
    o.resolution = 48;
    trees.push_back(tree_sha_signature(repair_mesh(make_creature(o)).mesh));
  }
  size_t calls = 0;
  double sink = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int round = 0; round < 500; ++round)
    for (size_t i = 0; i < trees.size(); ++i)
      for (size_t j = 0; j < trees.size(); ++j, ++calls) sink += tree_sha_distance(trees[i], trees[j]);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() / calls;
  std::printf("  %zu distances, %.2f us each (sum %.3f)\n", calls, us, sink);
  EXPECT_GT(sink, 0.0);
}

}  // namespace
}  // namespace topomatch
