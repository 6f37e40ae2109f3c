// The vantage-point tree on its own, over points of R^6 under L1 (a metric), against brute force.
#include "core/error.h"
#include "index/vp_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <thread>
#include <vector>

namespace topomatch {
namespace {

struct Points {
  explicit Points(size_t n, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    for (size_t i = 0; i < n; ++i) {
      std::array<double, 6> p{};
      const double cluster = static_cast<double>(i % 7);
      for (double& x : p) x = cluster + 0.3 * g(rng);
      xs.push_back(p);
    }
  }
  double distance(const std::array<double, 6>& a, const std::array<double, 6>& b) const {
    double s = 0;
    for (int d = 0; d < 6; ++d) s += std::abs(a[d] - b[d]);
    return s;
  }
  std::vector<std::array<double, 6>> xs;
};

// k nearest by (distance, slot) through the tree's visitor interface.
struct Knn : VpSearchVisitor {
  Knn(const Points& p, std::array<double, 6> q, size_t k) : pts(p), query(q), k(k) {}
  double distance(uint32_t s) override {
    ++evaluations;
    return pts.distance(query, pts.xs[s]);
  }
  double lower_bound(uint32_t) override { return 0; }
  void offer(uint32_t s, double d) override {
    best.push_back({d, s});
    std::sort(best.begin(), best.end());
    if (best.size() > k) best.pop_back();
  }
  double radius() const override {
    return best.size() < k ? std::numeric_limits<double>::infinity() : best.back().first;
  }
  const Points& pts;
  std::array<double, 6> query;
  size_t k;
  size_t evaluations = 0;
  std::vector<std::pair<double, uint32_t>> best;
};

std::vector<std::pair<double, uint32_t>> brute(const Points& p, const std::array<double, 6>& q, size_t k) {
  std::vector<std::pair<double, uint32_t>> all;
  for (uint32_t s = 0; s < p.xs.size(); ++s) all.push_back({p.distance(q, p.xs[s]), s});
  std::sort(all.begin(), all.end());
  all.resize(std::min(k, all.size()));
  return all;
}

VpTree::Distance metric(const Points& p) {
  return [&p](uint32_t a, uint32_t b, uint32_t) { return p.distance(p.xs[a], p.xs[b]); };
}

TEST(VpTree, knn_matches_brute_force_and_prunes) {
  const Points pts(4000, 7);
  std::vector<uint32_t> slots(pts.xs.size());
  for (uint32_t i = 0; i < slots.size(); ++i) slots[i] = i;
  VpTree tree;
  ASSERT_TRUE(tree.build(slots, metric(pts), {}));
  EXPECT_EQ(tree.entry_count(), pts.xs.size());
  const Points queries(100, 99);
  size_t evaluations = 0;
  for (const auto& q : queries.xs) {
    Knn knn(pts, q, 10);
    tree.search(knn);
    EXPECT_EQ(knn.best, brute(pts, q, 10));
    evaluations += knn.evaluations;
  }
  // Seven well separated clusters: far fewer evaluations than a scan.
  EXPECT_LT(evaluations, queries.xs.size() * pts.xs.size() / 3);
}

TEST(VpTree, threaded_build_answers_the_same) {
  const Points pts(3000, 3);
  std::vector<uint32_t> slots(pts.xs.size());
  for (uint32_t i = 0; i < slots.size(); ++i) slots[i] = i;
  VpTreeOptions o;
  o.num_threads = 4;
  VpTree tree;
  ASSERT_TRUE(tree.build(slots, metric(pts), o));
  EXPECT_EQ(tree.entry_count(), pts.xs.size());
  const Points queries(50, 5);
  for (const auto& q : queries.xs) {
    Knn knn(pts, q, 5);
    tree.search(knn);
    EXPECT_EQ(knn.best, brute(pts, q, 5));
  }
}

TEST(VpTree, inserts_into_a_built_tree_stay_exact) {
  const Points pts(2500, 11);
  std::vector<uint32_t> first;
  for (uint32_t i = 0; i < 500; ++i) first.push_back(i);
  VpTree tree;
  ASSERT_TRUE(tree.build(first, metric(pts), {}));
  for (uint32_t s = 500; s < pts.xs.size(); ++s)
    tree.insert(
        s, [&](uint32_t v) { return pts.distance(pts.xs[s], pts.xs[v]); }, metric(pts));
  EXPECT_EQ(tree.entry_count(), pts.xs.size());
  const Points queries(60, 13);
  for (const auto& q : queries.xs) {
    Knn knn(pts, q, 8);
    tree.search(knn);
    EXPECT_EQ(knn.best, brute(pts, q, 8));
  }
}

TEST(VpTree, progress_can_cancel_a_build) {
  const Points pts(3000, 1);
  std::vector<uint32_t> slots(pts.xs.size());
  for (uint32_t i = 0; i < slots.size(); ++i) slots[i] = i;
  VpTree tree;
  // The first report cancels: while the build runs, or, if it finished before the first report,
  // at the final one (a finished build is discarded too), so the outcome does not depend on timing.
  size_t calls = 0;
  EXPECT_FALSE(tree.build(slots, metric(pts), {}, [&](size_t, size_t) {
    ++calls;
    return false;
  }));
  EXPECT_GE(calls, 1u);
  EXPECT_EQ(tree.entry_count(), 0u);
  EXPECT_TRUE(tree.nodes().empty());
}

// A single-threaded build starts no thread: progress comes from inside the build, on the calling
// thread, with the entries placed so far, and a false return stops it there.
TEST(VpTree, single_threaded_build_reports_and_cancels_on_the_calling_thread) {
  const Points pts(3000, 2);
  std::vector<uint32_t> slots(pts.xs.size());
  for (uint32_t i = 0; i < slots.size(); ++i) slots[i] = i;
  const std::thread::id caller = std::this_thread::get_id();
  for (uint32_t threads : {0u, 1u}) {
    SCOPED_TRACE(threads);
    VpTreeOptions o;
    o.num_threads = threads;
    o.progress_interval = 0;  // every node, so the counts below do not depend on timing
    std::vector<size_t> done;
    std::vector<std::thread::id> ids;
    VpTree tree;
    ASSERT_TRUE(tree.build(slots, metric(pts), o, [&](size_t d, size_t total) {
      EXPECT_EQ(total, slots.size());
      done.push_back(d);
      ids.push_back(std::this_thread::get_id());
      return true;
    }));
    EXPECT_EQ(tree.entry_count(), slots.size());
    ASSERT_GT(done.size(), 10u);  // in between, not only at 0 and at the end
    EXPECT_EQ(done.front(), 0u);
    EXPECT_EQ(done.back(), slots.size());
    EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
    for (const std::thread::id& id : ids) EXPECT_EQ(id, caller);
    // The same tree as without progress.
    VpTree plain;
    ASSERT_TRUE(plain.build(slots, metric(pts), o));
    EXPECT_EQ(plain.nodes().size(), tree.nodes().size());

    // Cancelled at the tenth report, in the middle of the build: nothing is kept, and no report
    // comes after the one that cancelled.
    size_t calls = 0, placed_at_cancel = 0;
    EXPECT_FALSE(tree.build(slots, metric(pts), o, [&](size_t d, size_t) {
      EXPECT_EQ(std::this_thread::get_id(), caller);
      if (++calls < 10) return true;
      placed_at_cancel = d;
      return false;
    }));
    EXPECT_EQ(calls, 10u);
    EXPECT_GT(placed_at_cancel, 0u);
    EXPECT_LT(placed_at_cancel, slots.size());
    EXPECT_EQ(tree.entry_count(), 0u);
    EXPECT_TRUE(tree.nodes().empty());
    // Cancelled at the first report, before any distance.
    size_t distances = 0;
    calls = 0;
    EXPECT_FALSE(tree.build(
        slots, [&](uint32_t, uint32_t, uint32_t) { return static_cast<double>(++distances); }, o,
        [&](size_t, size_t) {
          ++calls;
          return false;
        }));
    EXPECT_EQ(calls, 1u);
    EXPECT_EQ(distances, 0u);
  }
}

TEST(VpTree, verify_accepts_built_trees_and_finds_altered_distances) {
  const Points pts(1500, 5);
  std::vector<uint32_t> first;
  for (uint32_t i = 0; i < 1000; ++i) first.push_back(i);
  VpTree tree;
  ASSERT_TRUE(tree.build(first, metric(pts), {}));
  for (uint32_t s = 1000; s < pts.xs.size(); ++s)
    tree.insert(
        s, [&](uint32_t v) { return pts.distance(pts.xs[s], pts.xs[v]); }, metric(pts));
  EXPECT_EQ(tree.verify(metric(pts)), "");
  EXPECT_EQ(tree.verify(metric(pts), 3), "");

  // A range narrowed to exclude its own entries, as a forged file would carry: adopt() takes it
  // (the shape is fine), verify() does not.
  auto nodes = tree.nodes();
  size_t internal = 0;
  while (nodes[internal].vantage == kVpNone) ++internal;
  nodes[internal].hi[0] = nodes[internal].lo[0];
  VpTree forged;
  forged.adopt(nodes, tree.leaves(), tree.options(), 1500);
  const std::string problem = forged.verify(metric(pts), 2);
  EXPECT_NE(problem.find("outside the stored range"), std::string::npos) << problem;

  // A leaf entry's parent distance changed.
  auto leaves = tree.leaves();
  size_t leaf = 0;
  while (leaves[leaf].empty()) ++leaf;
  leaves[leaf][0].parent_distance += 1.0f;
  VpTree forged_leaf;
  forged_leaf.adopt(tree.nodes(), leaves, tree.options(), 1500);
  EXPECT_NE(forged_leaf.verify(metric(pts)).find("parent distance"), std::string::npos);

  // The pruning those trees would do is what verify guards against: the narrowed range loses answers.
  size_t wrong = 0;
  const Points queries(40, 17);
  for (const auto& q : queries.xs) {
    Knn knn(pts, q, 8);
    forged.search(knn);
    wrong += knn.best != brute(pts, q, 8);
  }
  EXPECT_GT(wrong, 0u);
}

TEST(VpTree, adopt_rejects_malformed_trees) {
  const Points pts(200, 2);
  std::vector<uint32_t> slots(pts.xs.size());
  for (uint32_t i = 0; i < slots.size(); ++i) slots[i] = i;
  VpTree tree;
  ASSERT_TRUE(tree.build(slots, metric(pts), {}));
  VpTree copy;
  copy.adopt(tree.nodes(), tree.leaves(), tree.options(), 200);
  EXPECT_EQ(copy.entry_count(), 200u);
  auto expect_corrupt = [&](std::vector<VpNode> nodes, std::vector<std::vector<VpLeafEntry>> leaves, uint32_t n) {
    VpTree t;
    try {
      t.adopt(std::move(nodes), std::move(leaves), tree.options(), n);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kCorruptData);
    }
  };
  expect_corrupt(tree.nodes(), tree.leaves(), 150);  // a slot beyond the count
  auto cyclic = tree.nodes();
  cyclic[0].child[1] = 0;
  expect_corrupt(cyclic, tree.leaves(), 200);
  auto repeated = tree.leaves();
  repeated[1].push_back(repeated[0][0]);
  expect_corrupt(tree.nodes(), repeated, 200);
  auto bad_range = tree.nodes();
  bad_range[0].lo[0] = std::numeric_limits<float>::quiet_NaN();
  expect_corrupt(bad_range, tree.leaves(), 200);
}

}  // namespace
}  // namespace topomatch
