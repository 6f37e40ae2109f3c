// A vantage-point tree (Yianilos 1993) over the entries of a metric space, addressed by 32-bit
// slots. An internal node holds one entry as its vantage point and two children: the entries
// nearer to it than the median ("inner") and the rest ("outer"), with the range of their distances
// to the vantage point. Leaves hold several entries, each with its distance to the leaf's parent
// vantage point. By the triangle inequality a query at distance d from a vantage point is at least
// max(lo - d, d - hi) from every entry of a child with range [lo, hi], and at least |d - d_e| from a
// leaf entry e: a best-first search visits nodes in order of that bound and stops when it exceeds
// the current search radius.
//
// The tree knows nothing of signatures: distances come from callbacks. Vantage points are chosen
// by Yianilos's spread heuristic (the candidate whose distances to a sample have the largest
// second moment about their median). Entries can be inserted into a built tree; a leaf that grows to
// twice the leaf size is rebuilt as a subtree. Removal is the caller's business (tombstones).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace topomatch {

struct VpTreeOptions {
  uint32_t leaf_size = 16;   // entries per leaf, >= 1
  uint64_t seed = 1;         // vantage-point sampling; same seed, same tree
  uint32_t num_threads = 0;  // build threads; 0 or 1: the calling thread only
  uint32_t candidates = 5;   // vantage candidates tried per node (spread heuristic)
  uint32_t sample = 24;      // entries each candidate is measured against
  // Seconds between progress reports of a build on the calling thread (num_threads 0 or 1); 0:
  // after every node.
  double progress_interval = 0.1;
};

constexpr uint32_t kVpNone = 0xFFFFFFFFu;

struct VpNode {
  uint32_t vantage = kVpNone;              // internal: the vantage entry; leaf: kVpNone
  uint32_t child[2] = {kVpNone, kVpNone};  // internal: inner, outer node; leaf: child[0] = leaf index
  float lo[2] = {0, 0}, hi[2] = {0, 0};    // distance range of each child's entries to the vantage
};

struct VpLeafEntry {
  uint32_t slot = 0;
  float parent_distance = 0;  // to the parent node's vantage point; NaN for a root leaf
};

// Called by the search: exact distance from the query to an entry; a cheap lower bound of it; and
// the entry's offer into the result, which may shrink radius().
class VpSearchVisitor {
 public:
  virtual ~VpSearchVisitor() = default;
  virtual double distance(uint32_t slot) = 0;
  virtual double lower_bound(uint32_t slot) = 0;
  virtual void offer(uint32_t slot, double distance) = 0;
  virtual double radius() const = 0;  // entries farther than this are not wanted
};

struct VpSearchCounters {
  uint64_t nodes_visited = 0;
  uint64_t pruned_by_tree = 0;         // leaf entries skipped by |d - d_e|
  uint64_t pruned_by_lower_bound = 0;  // leaf entries skipped by the visitor's lower bound
};

class VpTree {
 public:
  // Distance between two entries. For a threaded build it is called from several threads at once
  // with thread-local state chosen by `thread` (0 .. num_threads - 1).
  using Distance = std::function<double(uint32_t a, uint32_t b, uint32_t thread)>;
  // Called on the thread calling build() only, with entries placed so far; returning false cancels.
  // With num_threads 0 or 1 the build starts no thread: it reports from inside the build, at 0,
  // about every progress_interval seconds and at the end; with more, the calling thread polls about
  // every 0.1 s while the build threads work.
  using Progress = std::function<bool(size_t done, size_t total)>;

  VpTree() = default;
  // Builds over `slots`, replacing the tree. Returns false if progress cancelled (tree left empty).
  bool build(const std::vector<uint32_t>& slots, const Distance& distance, const VpTreeOptions& options,
             const Progress& progress = nullptr);
  // Adds one entry; distance_to(v) is the distance from the new entry to entry v.
  void insert(uint32_t slot, const std::function<double(uint32_t)>& distance_to, const Distance& distance);
  void clear();

  void search(VpSearchVisitor& visitor, VpSearchCounters* counters = nullptr) const;

  size_t entry_count() const { return entries_; }
  size_t depth() const;
  const VpTreeOptions& options() const { return options_; }
  const std::vector<VpNode>& nodes() const { return nodes_; }
  const std::vector<std::vector<VpLeafEntry>>& leaves() const { return leaves_; }
  size_t memory_bytes() const;

  // For the loader: adopt a stored tree after checking that it is well formed (every node reached
  // once from node 0, leaf indices in range, each of `slot_count` slots at most once, finite ranges).
  // Throws Error(kCorruptData) otherwise.
  void adopt(std::vector<VpNode> nodes, std::vector<std::vector<VpLeafEntry>> leaves, const VpTreeOptions& options,
             uint32_t slot_count);
  // Checks every distance the tree stores against `distance`: each entry below a child lies in that
  // child's range around every ancestor's vantage point, and each leaf entry's parent distance,
  // within the search's float slack. adopt() checks the shape only; a file whose checksum was
  // recomputed after its ranges were altered passes it and would prune wrongly, this does not.
  // One distance per entry per ancestor (entries x depth), on num_threads threads (0 or 1: the
  // calling one) with the thread index passed to `distance`. Returns "" when consistent, else the
  // first inconsistency found.
  std::string verify(const Distance& distance, uint32_t num_threads = 0) const;

 private:
  struct Builder;
  VpTreeOptions options_;
  std::vector<VpNode> nodes_;
  std::vector<std::vector<VpLeafEntry>> leaves_;
  size_t entries_ = 0;
};

}  // namespace topomatch
