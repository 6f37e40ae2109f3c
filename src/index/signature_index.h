// An exact metric index over signatures of one metric kind (thesis Sec. 7.2): BDLA's EMD between
// signatures of total mass 1 under the Eq. 5.18 norm, the heat kind's L1 + ShapeDNA distance,
// D2's L1 and TreeSha's graph-kernel distance are metrics, so a vantage-point tree prunes whole
// subtrees by the triangle inequality. Where the kind's store has one, a per-kind lower bound
// skips most of the rest without evaluating the distance: BDLA's weighted-centroid bound
// (centroid_bound.h), the heat and D2 kinds' group sums (vector_store.h); the kinds kept as whole
// signatures (IndexStorage::kSignatures, signature_list.h: TreeSha) have the tree's pruning alone.
// k-nearest and range queries return exactly what a brute-force scan returns (same ids, same
// distances, ties broken by id). Kinds whose distance is not a metric (MLSD, strings, MRG) are
// refused: the tree's pruning would lose answers.
//
// Filter-and-refine (the fused kind, IndexStorage::kRefine in kinds/kind_table.h): its distance is
// not a metric, but each fused signature holds a heat signature, so the index keeps an exact heat
// index of those (filter()) and the fused signatures beside it. A k-nearest query takes the
// refine_factor x k heat-nearest entries and returns the k of them nearest by the fused distance.
// That is not exact: an entry near by the fused distance but beyond the candidates is missed
// (exact() is false; bench/bench_index --refine measures the recall against brute_force_knn, which
// stays exact). Range queries are refused for such kinds.
//
// A BDLA query first takes the k entries with the smallest centroid bound (from the centroid
// prefilter: FLANN's kd-tree when the library is built with it, else a scan of the packed codes)
// and evaluates them, so the search radius starts small; then a best-first walk of the tree
// evaluates only entries whose tree bound and lower bound are both within the radius.
//
// Thread safety: const queries from many threads at once; add, remove and rebuild take a writer lock.
#pragma once

#include "index/centroid_bound.h"
#include "index/signature_list.h"
#include "index/signature_store.h"
#include "index/vector_store.h"
#include "index/vp_tree.h"
#include "kinds/signature_distance.h"
#include "signature/signature.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <shared_mutex>
#include <string>
#include <unordered_map>
#include <vector>

namespace topomatch {

struct IndexOptions {
  SignatureKind kind = SignatureKind::kBdla;  // what every entry and query is; a metric kind (index_kind_supported)
  DistanceOptions distance;                   // the field of `kind` is fixed for the index's life; queries use it
  uint32_t leaf_size = 16;
  uint32_t bands_per_group = 5;  // centroid bound resolution (centroid_bound.h)
  uint64_t seed = 1;
  uint32_t num_threads = 0;  // bulk build threads; 0: the calling thread only
  // Rebuild when tombstones exceed this fraction of the entries, or when the entries added since the
  // last build exceed the number built (the tree's balance has degraded).
  double max_dead_fraction = 0.25;
  bool use_flann = true;  // ignored when built without FLANN
  // Filter-and-refine kinds (fused): candidates taken from the filter index per neighbour asked
  // for, in [1, 1000]; ignored for the exact kinds.
  uint32_t refine_factor = 10;
};

struct IndexHit {
  uint64_t id = 0;
  double distance = 0;
};

struct IndexQueryStats {
  uint64_t entries = 0;            // live entries searched
  uint64_t exact_evaluations = 0;  // distances evaluated (EMDs solved for BDLA)
  uint64_t lower_bounds = 0;       // lower bounds computed
  uint64_t nodes_visited = 0;
  uint64_t pruned_by_tree = 0;
  uint64_t pruned_by_lower_bound = 0;
  uint64_t refined = 0;  // filter-and-refine: candidates re-ranked by the kind's own distance
};

struct IndexMemory {
  size_t signature_bytes = 0;  // packed features or values; whole signatures as their saved forms' bytes
  size_t index_bytes = 0;      // everything else: ids, codes or bound sums, tree, id table, labels, prefilter
  size_t entries = 0;
};

class CentroidPrefilter;

// Whether an index can hold signatures of `kind` (its entry names a store: every kind whose distance
// is a metric, exactly, and fused by filter-and-refine). When it cannot, `why` (if given) says so in
// a sentence that names the kinds it can hold.
bool index_kind_supported(SignatureKind kind, std::string* why = nullptr);

class SignatureIndex {
 public:
  // Throws Error(kInvalidArgument) for a kind the index cannot hold (index_kind_supported) or bad options.
  explicit SignatureIndex(const IndexOptions& options = {});
  ~SignatureIndex();
  SignatureIndex(SignatureIndex&&) noexcept;
  SignatureIndex& operator=(SignatureIndex&&) noexcept;

  const IndexOptions& options() const { return options_; }
  size_t size() const;

  // Adds one entry into the built tree. Throws kInvalidArgument on a repeated id, a signature of
  // another kind, or one the store refuses (signature_store.h, vector_store.h, signature_list.h);
  // the index is then as before the call, as it is when anything else throws (a failing distance).
  void add(uint64_t id, const Signature& signature);
  // Adds many and rebuilds the tree once (threads and progress as in the options / callback).
  // Returns false when progress cancelled; the index is then as before the call, as it is when
  // anything throws (a bad signature, an allocation failure, a failing distance).
  using Progress = std::function<bool(size_t done, size_t total)>;
  bool add_batch(const std::vector<uint64_t>& ids, const std::vector<const Signature*>& signatures,
                 const Progress& progress = nullptr);
  // Tombstones an entry; false if the id is not present.
  bool remove(uint64_t id);
  bool contains(uint64_t id) const;
  // Rebuilds the tree over the live entries, dropping tombstones.
  void rebuild();

  void set_label(uint64_t id, const std::string& label);  // kInvalidArgument for an absent id
  std::string label(uint64_t id) const;

  // A query of another kind than the index's: Error(kInvalidArgument).
  std::vector<IndexHit> knn(const Signature& query, size_t k, IndexQueryStats* stats = nullptr) const;
  std::vector<IndexHit> range(const Signature& query, double radius, IndexQueryStats* stats = nullptr) const;
  // The same answers by evaluating every live entry (tests and benchmarks compare against it).
  std::vector<IndexHit> brute_force_knn(const Signature& query, size_t k, IndexQueryStats* stats = nullptr) const;
  std::vector<IndexHit> brute_force_range(const Signature& query, double radius) const;

  // Recomputes every distance the tree stores from the signatures (VpTree::verify) and throws
  // Error(kCorruptData) naming the first that disagrees. For indexes from untrusted sources: the
  // saved form's checksum catches corruption, not a file rewritten with a fresh checksum. Costs about
  // entries x depth EMDs, on options().num_threads threads.
  void verify() const;

  IndexMemory memory() const;
  SignatureKind kind() const { return options_.kind; }
  // False for a filter-and-refine kind: knn may miss entries brute_force_knn finds.
  bool exact() const { return !filter_; }
  // The filter-and-refine kinds' exact index of the filter kind (heat for fused); null otherwise.
  const SignatureIndex* filter() const { return filter_.get(); }
  // The vector kinds' layout (heat times, value counts); set by the first entry. Null for BDLA.
  const VectorStore* vectors() const { return vectors_.get(); }
  // The kinds kept as whole signatures (IndexStorage::kSignatures); null for the others.
  const SignatureList* signature_list() const { return list_.get(); }
  size_t tree_depth() const;
  bool uses_flann() const;
  std::vector<uint64_t> ids() const;  // live ids, ascending

  // Saved form (index_io.h documents the layout).
  std::string serialize() const;
  static SignatureIndex deserialize(const uint8_t* data, size_t size);

 private:
  friend struct IndexCodec;
  struct Searcher;
  std::vector<IndexHit> brute_force(const Signature& query, size_t k, double radius, IndexQueryStats* stats) const;
  void check_kind(const Signature& s, const char* what) const;
  std::vector<IndexHit> refine_knn(const Signature& query, size_t k, IndexQueryStats* stats) const;
  std::vector<IndexHit> refine_brute_force(const Signature& query, size_t k, double radius) const;
  // The distance between two slots by whichever store the index has, on per-thread scratch
  // (scratch[thread]; it must outlive the callback): the tree's build, insert and verify.
  VpTree::Distance slot_distance(std::vector<DistanceScratch>& scratch) const;
  void append_entry(uint64_t id, uint32_t slot);
  void drop_slots_from(size_t slots_before, size_t live_count_before);
  void rebuild_locked(const Progress& progress);
  void prefilter_rebuild_locked();
  bool needs_rebuild_locked() const;
  uint32_t find_slot(uint64_t id) const;  // kVpNone if absent or removed
  void id_table_insert(uint32_t slot);
  void id_table_grow(double headroom);
  static std::vector<uint32_t> id_table_for(const std::vector<uint64_t>& ids, const std::vector<uint8_t>& live,
                                            double headroom);

  IndexOptions options_;
  std::unique_ptr<CentroidBound> bound_;  // kBdla
  SignatureStore store_;                  // kBdla
  std::unique_ptr<VectorStore> vectors_;  // kHeat, kD2
  std::unique_ptr<SignatureList> list_;   // IndexStorage::kSignatures (kTreeSha)
  std::vector<uint64_t> ids_;             // per slot
  std::vector<uint8_t> live_;             // per slot: 0 = tombstone
  std::vector<uint16_t> codes_;           // kBdla, per slot: bound_.dims() centroid codes
  std::vector<uint32_t> table_;           // open addressing id -> slot (kVpNone = empty)
  std::vector<std::string> labels_;       // per slot, empty unless set (sized lazily)
  VpTree tree_;
  size_t live_count_ = 0;
  size_t built_count_ = 0;                           // entries in the tree at the last full build
  std::unique_ptr<CentroidPrefilter> prefilter_;     // kBdla
  std::unique_ptr<SignatureIndex> filter_;           // kRefine: the filter kind's index, by the same ids
  std::unordered_map<uint64_t, Signature> refined_;  // kRefine: each entry's own signature
  mutable std::shared_mutex mutex_;
};

}  // namespace topomatch
