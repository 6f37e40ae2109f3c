#include "index/vp_tree.h"

#include "core/error.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <queue>
#include <random>
#include <string>
#include <thread>

namespace topomatch {
namespace {

constexpr float kFloatInf = std::numeric_limits<float>::infinity();

float round_down(double d) {
  float f = static_cast<float>(d);
  if (static_cast<double>(f) > d) f = std::nextafter(f, -kFloatInf);
  return f;
}
float round_up(double d) {
  float f = static_cast<float>(d);
  if (static_cast<double>(f) < d) f = std::nextafter(f, kFloatInf);
  return f;
}
// Slack for a bound made of two distances: float storage of a leaf's parent distance (2^-24 relative)
// and the EMD solver's rounding, so that no entry within the radius is ever pruned.
double tolerance(double a, double b) {
  return 1e-6 * (std::abs(a) + std::abs(b)) + 1e-12;
}

struct Item {
  uint32_t slot;
  double d;  // distance to the vantage point of the node being split
};

}  // namespace

struct VpTree::Builder {
  const Distance& distance;
  const VpTreeOptions& options;
  uint32_t thread;
  std::atomic<size_t>& placed;
  std::atomic<bool>& cancelled;
  std::mt19937_64 rng;
  std::vector<VpNode> nodes;
  std::vector<std::vector<VpLeafEntry>> leaves;
  // A build on the calling thread reports from here (no polling thread); null otherwise.
  const Progress* progress = nullptr;
  size_t total = 0;
  std::chrono::steady_clock::time_point last_report;

  Builder(const Distance& d, const VpTreeOptions& o, uint32_t t, std::atomic<size_t>& p, std::atomic<bool>& c,
          uint64_t seed)
      : distance(d), options(o), thread(t), placed(p), cancelled(c), rng(seed) {}

  uint32_t make_leaf(const std::vector<Item>& items, bool has_parent) {
    std::vector<VpLeafEntry> leaf;
    leaf.reserve(items.size());
    for (const Item& it : items)
      leaf.push_back({it.slot, has_parent ? static_cast<float>(it.d) : std::numeric_limits<float>::quiet_NaN()});
    VpNode node;
    node.child[0] = static_cast<uint32_t>(leaves.size());
    leaves.push_back(std::move(leaf));
    nodes.push_back(node);
    placed += items.size();
    return static_cast<uint32_t>(nodes.size() - 1);
  }

  size_t choose_vantage(const std::vector<Item>& items) {
    const size_t n = items.size();
    std::uniform_int_distribution<size_t> pick(0, n - 1);
    if (n < 4 * static_cast<size_t>(options.leaf_size) || options.candidates <= 1) return pick(rng);
    size_t best = 0;
    double best_spread = -1;
    std::vector<double> d;
    for (uint32_t c = 0; c < options.candidates; ++c) {
      const size_t cand = pick(rng);
      d.clear();
      for (uint32_t s = 0; s < options.sample; ++s) {
        const size_t other = pick(rng);
        if (other != cand) d.push_back(distance(items[cand].slot, items[other].slot, thread));
      }
      if (d.empty()) continue;
      std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
      const double median = d[d.size() / 2];
      double spread = 0;
      for (double x : d) spread += (x - median) * (x - median);
      spread /= d.size();
      if (spread > best_spread) best_spread = spread, best = cand;
    }
    return best;
  }

  // Splits `items` at a vantage point: returns the node (children not yet built) and the halves.
  VpNode split(std::vector<Item>& items, std::vector<Item>& inner, std::vector<Item>& outer) {
    const size_t vi = choose_vantage(items);
    const uint32_t vantage = items[vi].slot;
    items[vi] = items.back();
    items.pop_back();
    for (Item& it : items) it.d = distance(vantage, it.slot, thread);
    const size_t half = (items.size() + 1) / 2;
    std::nth_element(items.begin(), items.begin() + (half - 1), items.end(),
                     [](const Item& a, const Item& b) { return a.d != b.d ? a.d < b.d : a.slot < b.slot; });
    inner.assign(items.begin(), items.begin() + half);
    outer.assign(items.begin() + half, items.end());
    VpNode node;
    node.vantage = vantage;
    for (int c = 0; c < 2; ++c) {
      const std::vector<Item>& part = c == 0 ? inner : outer;
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const Item& it : part) lo = std::min(lo, it.d), hi = std::max(hi, it.d);
      node.lo[c] = part.empty() ? 0.0f : round_down(lo);
      node.hi[c] = part.empty() ? 0.0f : round_up(hi);
    }
    ++placed;
    return node;
  }

  void report() {
    if (!progress || cancelled) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_report).count() < options.progress_interval) return;
    last_report = now;
    if (!(*progress)(placed.load(), total)) cancelled = true;
  }

  uint32_t build(std::vector<Item> items, bool has_parent) {
    report();
    if (cancelled) return kVpNone;
    if (items.size() <= options.leaf_size) return make_leaf(items, has_parent);
    std::vector<Item> inner, outer;
    const VpNode node = split(items, inner, outer);
    const uint32_t at = static_cast<uint32_t>(nodes.size());
    nodes.push_back(node);
    for (int c = 0; c < 2; ++c) {
      std::vector<Item>& part = c == 0 ? inner : outer;
      const uint32_t child = part.empty() ? kVpNone : build(std::move(part), true);
      nodes[at].child[c] = child;
    }
    return at;
  }

  // Appends another builder's tree; returns the index its root got.
  uint32_t splice(Builder& other) {
    const uint32_t node_offset = static_cast<uint32_t>(nodes.size());
    const uint32_t leaf_offset = static_cast<uint32_t>(leaves.size());
    for (VpNode n : other.nodes) {
      if (n.vantage == kVpNone) {
        n.child[0] += leaf_offset;
      } else {
        for (uint32_t& c : n.child)
          if (c != kVpNone) c += node_offset;
      }
      nodes.push_back(n);
    }
    for (auto& leaf : other.leaves) leaves.push_back(std::move(leaf));
    return node_offset;
  }

  // Builds with `threads` threads (this one included) by handing the inner half of large nodes to a
  // new thread with its own builder.
  uint32_t build_parallel(std::vector<Item> items, bool has_parent, uint32_t threads) {
    if (threads <= 1 || items.size() <= 8 * static_cast<size_t>(options.leaf_size))
      return build(std::move(items), has_parent);
    if (cancelled) return kVpNone;
    std::vector<Item> inner, outer;
    const VpNode node = split(items, inner, outer);
    const uint32_t at = static_cast<uint32_t>(nodes.size());
    nodes.push_back(node);
    const uint32_t inner_threads = threads / 2;
    Builder helper(distance, options, thread + (threads - inner_threads), placed, cancelled, rng());
    uint32_t inner_root = kVpNone;
    std::exception_ptr error;
    std::thread worker([&] {
      try {
        inner_root = helper.build_parallel(std::move(inner), true, inner_threads);
      } catch (...) {
        error = std::current_exception();
        cancelled = true;
      }
    });
    uint32_t outer_root = kVpNone;
    try {
      outer_root = outer.empty() ? kVpNone : build_parallel(std::move(outer), true, threads - inner_threads);
    } catch (...) {
      cancelled = true;
      worker.join();
      throw;
    }
    worker.join();
    if (error) std::rethrow_exception(error);
    nodes[at].child[1] = outer_root;
    if (inner_root != kVpNone) nodes[at].child[0] = splice(helper) + inner_root;
    return at;
  }
};

bool VpTree::build(const std::vector<uint32_t>& slots, const Distance& distance, const VpTreeOptions& options,
                   const Progress& progress) {
  if (options.leaf_size == 0) fail(ErrorCode::kInvalidArgument, "vp-tree: leaf_size must be at least 1");
  clear();
  options_ = options;
  if (slots.empty()) return true;
  std::atomic<size_t> placed{0};
  std::atomic<bool> cancelled{false};
  Builder builder(distance, options_, 0, placed, cancelled, options.seed);
  std::vector<Item> items;
  items.reserve(slots.size());
  for (uint32_t s : slots) items.push_back({s, 0.0});
  const uint32_t threads = std::max<uint32_t>(1, options.num_threads);
  uint32_t root = kVpNone;
  if (!progress) {
    root = builder.build_parallel(std::move(items), false, threads);
  } else if (threads <= 1) {
    // No thread unless asked: the single-threaded build reports, and stops, on this thread.
    if (progress(0, slots.size())) {
      builder.progress = &progress;
      builder.total = slots.size();
      builder.last_report = std::chrono::steady_clock::now();
      root = builder.build(std::move(items), false);
      if (!cancelled && !progress(slots.size(), slots.size())) cancelled = true;
    } else {
      cancelled = true;
    }
  } else {
    // Report from this thread while the build runs on a worker; cancelling stops every builder.
    std::exception_ptr error;
    std::atomic<bool> done{false};
    std::thread worker([&] {
      try {
        root = builder.build_parallel(std::move(items), false, threads);
      } catch (...) {
        error = std::current_exception();
      }
      done = true;
    });
    while (!done) {
      if (!progress(placed.load(), slots.size())) cancelled = true;
      for (int i = 0; i < 50 && !done; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    worker.join();
    if (error) std::rethrow_exception(error);
    if (!cancelled && !progress(slots.size(), slots.size())) cancelled = true;
  }
  if (cancelled) {
    clear();
    return false;
  }
  // The root must be node 0 for the search; build() puts it there (it is pushed first).
  if (root != 0) fail(ErrorCode::kInternal, "vp-tree: root is not node 0");
  nodes_ = std::move(builder.nodes);
  leaves_ = std::move(builder.leaves);
  entries_ = slots.size();
  return true;
}

void VpTree::clear() {
  nodes_.clear();
  leaves_.clear();
  entries_ = 0;
}

void VpTree::insert(uint32_t slot, const std::function<double(uint32_t)>& distance_to, const Distance& distance) {
  if (nodes_.empty()) {
    VpNode root;
    root.child[0] = 0;
    nodes_.push_back(root);
    leaves_.emplace_back();
  }
  uint32_t at = 0;
  double parent_distance = std::numeric_limits<double>::quiet_NaN();
  for (;;) {
    VpNode& node = nodes_[at];
    if (node.vantage == kVpNone) break;
    const double d = distance_to(node.vantage);
    int c;
    if (node.child[0] == kVpNone && node.child[1] == kVpNone)
      c = 0;
    else if (node.child[1] == kVpNone)
      c = 0;
    else if (node.child[0] == kVpNone)
      c = 1;
    else if (d <= node.hi[0])
      c = 0;
    else if (d >= node.lo[1])
      c = 1;
    else
      c = (d - node.hi[0] <= node.lo[1] - d) ? 0 : 1;
    if (node.child[c] == kVpNone) {
      VpNode leaf;
      leaf.child[0] = static_cast<uint32_t>(leaves_.size());
      leaves_.emplace_back();
      nodes_.push_back(leaf);
      nodes_[at].child[c] = static_cast<uint32_t>(nodes_.size() - 1);
      nodes_[at].lo[c] = round_down(d);
      nodes_[at].hi[c] = round_up(d);
    } else {
      node.lo[c] = std::min(node.lo[c], round_down(d));
      node.hi[c] = std::max(node.hi[c], round_up(d));
    }
    parent_distance = d;
    at = nodes_[at].child[c];
  }
  const uint32_t leaf_index = nodes_[at].child[0];
  leaves_[leaf_index].push_back({slot, static_cast<float>(parent_distance)});
  ++entries_;
  if (leaves_[leaf_index].size() <= 2 * static_cast<size_t>(options_.leaf_size)) return;
  // Rebuild the overfull leaf as a subtree in its place: the parent's ranges cover the same entries.
  std::vector<Item> items;
  for (const VpLeafEntry& e : leaves_[leaf_index]) items.push_back({e.slot, e.parent_distance});
  const bool has_parent = at != 0;
  std::atomic<size_t> placed{0};
  std::atomic<bool> cancelled{false};
  Builder sub(distance, options_, 0, placed, cancelled, options_.seed ^ (static_cast<uint64_t>(entries_) << 20));
  sub.build(std::move(items), has_parent);
  leaves_[leaf_index].clear();
  leaves_[leaf_index].shrink_to_fit();
  VpNode root = sub.nodes[0];
  sub.nodes.erase(sub.nodes.begin());
  // Re-index the sub-builder's nodes (shifted by one since its root moved into `at`) and leaves.
  const uint32_t node_offset = static_cast<uint32_t>(nodes_.size());
  const uint32_t leaf_offset = static_cast<uint32_t>(leaves_.size());
  auto remap = [&](VpNode n) {
    if (n.vantage == kVpNone) {
      n.child[0] += leaf_offset;
    } else {
      for (uint32_t& c : n.child)
        if (c != kVpNone) c = c - 1 + node_offset;
    }
    return n;
  };
  for (const VpNode& n : sub.nodes) nodes_.push_back(remap(n));
  for (auto& leaf : sub.leaves) leaves_.push_back(std::move(leaf));
  nodes_[at] = remap(root);
}

void VpTree::search(VpSearchVisitor& visitor, VpSearchCounters* counters) const {
  if (nodes_.empty()) return;
  struct Pending {
    double lb;
    uint32_t node;
    double parent_distance;
    bool operator>(const Pending& o) const { return lb > o.lb; }
  };
  std::priority_queue<Pending, std::vector<Pending>, std::greater<Pending>> queue;
  queue.push({0.0, 0, std::numeric_limits<double>::quiet_NaN()});
  VpSearchCounters local;
  while (!queue.empty()) {
    const Pending p = queue.top();
    queue.pop();
    if (p.lb > visitor.radius()) break;
    ++local.nodes_visited;
    const VpNode& node = nodes_[p.node];
    if (node.vantage == kVpNone) {
      const bool has_parent = !std::isnan(p.parent_distance);
      for (const VpLeafEntry& e : leaves_[node.child[0]]) {
        const double r = visitor.radius();
        if (has_parent &&
            std::abs(p.parent_distance - e.parent_distance) - tolerance(p.parent_distance, e.parent_distance) > r) {
          ++local.pruned_by_tree;
          continue;
        }
        if (visitor.lower_bound(e.slot) > r) {
          ++local.pruned_by_lower_bound;
          continue;
        }
        visitor.offer(e.slot, visitor.distance(e.slot));
      }
      continue;
    }
    const double d = visitor.distance(node.vantage);
    visitor.offer(node.vantage, d);
    for (int c = 0; c < 2; ++c) {
      if (node.child[c] == kVpNone) continue;
      const double lb = std::max({p.lb, node.lo[c] - d, d - node.hi[c]}) - tolerance(d, node.hi[c]);
      if (lb <= visitor.radius()) queue.push({std::max(0.0, lb), node.child[c], d});
    }
  }
  if (counters) {
    counters->nodes_visited += local.nodes_visited;
    counters->pruned_by_tree += local.pruned_by_tree;
    counters->pruned_by_lower_bound += local.pruned_by_lower_bound;
  }
}

size_t VpTree::depth() const {
  if (nodes_.empty()) return 0;
  size_t best = 0;
  std::vector<std::pair<uint32_t, size_t>> stack{{0, 1}};
  while (!stack.empty()) {
    auto [n, d] = stack.back();
    stack.pop_back();
    best = std::max(best, d);
    if (nodes_[n].vantage != kVpNone)
      for (uint32_t c : nodes_[n].child)
        if (c != kVpNone) stack.push_back({c, d + 1});
  }
  return best;
}

size_t VpTree::memory_bytes() const {
  size_t bytes = nodes_.capacity() * sizeof(VpNode) + leaves_.capacity() * sizeof(std::vector<VpLeafEntry>);
  for (const auto& leaf : leaves_) bytes += leaf.capacity() * sizeof(VpLeafEntry);
  return bytes;
}

void VpTree::adopt(std::vector<VpNode> nodes, std::vector<std::vector<VpLeafEntry>> leaves,
                   const VpTreeOptions& options, uint32_t slot_count) {
  auto corrupt = [](const char* what) { fail(ErrorCode::kCorruptData, std::string("index tree: ") + what); };
  if (options.leaf_size == 0) corrupt("leaf size 0");
  std::vector<uint8_t> node_seen(nodes.size(), 0), leaf_seen(leaves.size(), 0), slot_seen(slot_count, 0);
  size_t entries = 0;
  auto take_slot = [&](uint32_t s) {
    if (s >= slot_count || slot_seen[s]) corrupt("entry out of range or repeated");
    slot_seen[s] = 1;
    ++entries;
  };
  if (!nodes.empty()) {
    std::vector<uint32_t> stack{0};
    while (!stack.empty()) {
      const uint32_t n = stack.back();
      stack.pop_back();
      if (n >= nodes.size() || node_seen[n]) corrupt("node out of range or reached twice");
      node_seen[n] = 1;
      const VpNode& node = nodes[n];
      if (node.vantage == kVpNone) {
        const uint32_t l = node.child[0];
        if (l >= leaves.size() || leaf_seen[l]) corrupt("leaf out of range or shared");
        leaf_seen[l] = 1;
        for (const VpLeafEntry& e : leaves[l]) {
          take_slot(e.slot);
          if (n == 0 ? !std::isnan(e.parent_distance) : !(std::isfinite(e.parent_distance) && e.parent_distance >= 0))
            corrupt("bad parent distance");
        }
        continue;
      }
      take_slot(node.vantage);
      for (int c = 0; c < 2; ++c) {
        if (!(std::isfinite(node.lo[c]) && std::isfinite(node.hi[c]) && node.lo[c] >= 0 && node.lo[c] <= node.hi[c]))
          corrupt("bad distance range");
        if (node.child[c] != kVpNone) stack.push_back(node.child[c]);
      }
    }
    for (uint8_t s : node_seen)
      if (!s) corrupt("unreachable node");
  }
  // Leaves emptied by a split are unreferenced; they must stay empty.
  for (size_t l = 0; l < leaves.size(); ++l)
    if (!leaf_seen[l] && !leaves[l].empty()) corrupt("unreferenced leaf with entries");
  options_ = options;
  nodes_ = std::move(nodes);
  leaves_ = std::move(leaves);
  entries_ = entries;
}

std::string VpTree::verify(const Distance& distance, uint32_t num_threads) const {
  std::vector<uint32_t> internal;
  for (uint32_t k = 0; k < nodes_.size(); ++k)
    if (nodes_[k].vantage != kVpNone) internal.push_back(k);
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex first_mutex;
  std::string first;
  const auto report = [&](std::string what) {
    std::lock_guard<std::mutex> lock(first_mutex);
    if (first.empty()) first = std::move(what);
    failed = true;
  };
  const auto work = [&](uint32_t thread) {
    std::vector<uint32_t> stack, slots;
    for (size_t item = next++; item < internal.size() && !failed; item = next++) {
      const uint32_t k = internal[item];
      const VpNode& node = nodes_[k];
      for (int c = 0; c < 2 && !failed; ++c) {
        if (node.child[c] == kVpNone) continue;
        // Every entry of the child's subtree: vantage points of internal nodes and leaf entries.
        slots.clear();
        stack.assign(1, node.child[c]);
        while (!stack.empty()) {
          const VpNode& m = nodes_[stack.back()];
          stack.pop_back();
          if (m.vantage == kVpNone) {
            for (const VpLeafEntry& e : leaves_[m.child[0]]) slots.push_back(e.slot);
          } else {
            slots.push_back(m.vantage);
            for (uint32_t child : m.child)
              if (child != kVpNone) stack.push_back(child);
          }
        }
        for (uint32_t slot : slots) {
          const double d = distance(node.vantage, slot, thread);
          const double tol = tolerance(d, node.hi[c]);
          if (!(d >= node.lo[c] - tol && d <= node.hi[c] + tol)) {
            report("node " + std::to_string(k) + ": entry " + std::to_string(slot) + " is at " + std::to_string(d) +
                   " from the vantage point, outside the stored range [" + std::to_string(node.lo[c]) + ", " +
                   std::to_string(node.hi[c]) + "]");
            break;
          }
        }
        const VpNode& child = nodes_[node.child[c]];
        if (child.vantage != kVpNone || failed) continue;
        for (const VpLeafEntry& e : leaves_[child.child[0]]) {
          const double d = distance(node.vantage, e.slot, thread);
          if (!(std::abs(d - e.parent_distance) <= tolerance(d, e.parent_distance))) {
            report("leaf of node " + std::to_string(node.child[c]) + ": entry " + std::to_string(e.slot) +
                   " stores parent distance " + std::to_string(e.parent_distance) + ", the signatures give " +
                   std::to_string(d));
            break;
          }
        }
      }
    }
  };
  const uint32_t threads = std::max<uint32_t>(1, num_threads);
  std::vector<std::thread> pool;
  for (uint32_t t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& t : pool) t.join();
  return first;
}

}  // namespace topomatch
