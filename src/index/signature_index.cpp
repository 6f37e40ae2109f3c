#include "index/signature_index.h"

#include "core/error.h"
#include "core/random.h"
#include "index/centroid_prefilter.h"
#include "kinds/kind_table.h"
#include "kinds/signature_io.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <unordered_set>

namespace topomatch {
namespace {

// Bucket of an id in a table of cap buckets (Lemire's multiply-shift: any cap, no modulo).
__extension__ typedef unsigned __int128 Uint128;
size_t bucket(uint64_t id, size_t cap) {
  return static_cast<size_t>((static_cast<Uint128>(splitmix64_mix(id)) * cap) >> 64);
}

bool hit_less(const IndexHit& a, const IndexHit& b) {
  return a.distance != b.distance ? a.distance < b.distance : a.id < b.id;
}

// The slots of a tree's entries depth first (a vantage point, then its inner subtree, then its
// outer), so that the entries of a leaf, which a search reads one after the other, lie together.
std::vector<uint32_t> depth_first_slots(const VpTree& tree) {
  std::vector<uint32_t> order;
  order.reserve(tree.entry_count());
  const std::vector<VpNode>& nodes = tree.nodes();
  if (nodes.empty()) return order;
  std::vector<uint32_t> stack{0};
  while (!stack.empty()) {
    const VpNode& node = nodes[stack.back()];
    stack.pop_back();
    if (node.vantage == kVpNone) {
      for (const VpLeafEntry& e : tree.leaves()[node.child[0]]) order.push_back(e.slot);
      continue;
    }
    order.push_back(node.vantage);
    if (node.child[1] != kVpNone) stack.push_back(node.child[1]);
    if (node.child[0] != kVpNone) stack.push_back(node.child[0]);
  }
  return order;
}

// The same tree over entries renumbered by new_slot (old slot -> new), of which there are `count`.
VpTree renumbered(const VpTree& tree, const std::vector<uint32_t>& new_slot, uint32_t count) {
  std::vector<VpNode> nodes = tree.nodes();
  for (VpNode& n : nodes)
    if (n.vantage != kVpNone) n.vantage = new_slot[n.vantage];
  std::vector<std::vector<VpLeafEntry>> leaves = tree.leaves();
  for (std::vector<VpLeafEntry>& leaf : leaves)
    for (VpLeafEntry& e : leaf) e.slot = new_slot[e.slot];
  VpTree out;
  out.adopt(std::move(nodes), std::move(leaves), tree.options(), count);
  return out;
}

// "a, b or c" of the labels of the kinds whose entry stores them as `pick` says, in the table's order.
template <class Pick>
std::string kind_labels(const Pick& pick) {
  size_t count = 0;
  const KindEntry* const* kinds = kind_entries(&count);
  std::vector<const char*> labels;
  for (size_t i = 0; i < count; ++i)
    if (pick(kinds[i]->index)) labels.push_back(kinds[i]->label);
  std::string out;
  for (size_t i = 0; i < labels.size(); ++i)
    out += (i == 0 ? "" : i + 1 == labels.size() ? " or " : ", ") + std::string(labels[i]);
  return out;
}

}  // namespace

bool index_kind_supported(SignatureKind kind, std::string* why) {
  const KindEntry* k = find_kind(kind);
  if (k && k->index != IndexStorage::kNone) return true;
  if (!why) return false;
  if (!k) {
    *why = "signature kind " + std::to_string(static_cast<uint32_t>(kind)) + " is unknown";
    return false;
  }
  const std::string exact =
      kind_labels([](IndexStorage s) { return s != IndexStorage::kNone && s != IndexStorage::kRefine; });
  const std::string refine = kind_labels([](IndexStorage s) { return s == IndexStorage::kRefine; });
  *why = std::string(k->label) + " signatures cannot be indexed: " +
         (k->metric ? std::string("no index store holds them")
                    : std::string("their distance is not a metric (it breaks the triangle inequality), so the "
                                  "tree's pruning would lose answers")) +
         "; index the " + exact + " kind" + (refine.empty() ? "" : " (or " + refine + ", served by filter-and-refine)");
  return false;
}

// One query's state: the unpacked query and its centroid code (BDLA), its packed values (vector
// kinds) or the query itself (whole signatures), the k best so far (a max-heap by (distance, id))
// and the evaluations already made.
struct SignatureIndex::Searcher : VpSearchVisitor {
  const SignatureIndex& index;
  UnpackedSignature query;
  std::vector<uint16_t> code;
  VectorQuery vquery;
  const Signature* whole = nullptr;  // kSignatures: the caller's query, which outlives the search
  DistanceScratch scratch;
  size_t k = 0;             // 0: range query
  double range_radius = 0;  // range query radius
  std::vector<IndexHit> hits;
  // The tree holds every entry once, so only the entries evaluated before the walk (BDLA's
  // prefilter seeds) can come up again: their distances, sorted by slot, and whether the walk has
  // started (from then on they are not offered a second time).
  std::vector<std::pair<uint32_t, double>> seeded;
  bool walking = false;
  IndexQueryStats stats;

  // The query is validated and packed once; its vectors and its centroid code both come from that.
  Searcher(const SignatureIndex& ix, const Signature& q) : index(ix) {
    if (q.kind() != ix.options_.kind)
      fail(ErrorCode::kInvalidArgument, std::string("index holds ") + signature_kind_name(ix.options_.kind) +
                                            " signatures; the query is " + signature_kind_name(q.kind()) +
                                            ": describe it with the index's kind");
    if (ix.vectors_) {
      vquery = ix.vectors_->pack(q);
    } else if (ix.list_) {
      whole = &q;
    } else {
      SignatureStore one;
      one.add(q);
      one.unpack(0, query);
      code.resize(ix.bound_->dims());
      ix.bound_->encode(one.features(0), one.feature_count(0), code.data());
    }
    stats.entries = ix.live_count_;
  }

  double evaluate(uint32_t slot) {
    ++stats.exact_evaluations;
    if (index.vectors_) return index.vectors_->distance(vquery, slot);
    if (index.list_) return index.list_->distance(*whole, slot, scratch.solver);
    return index.store_.distance(query, slot, index.options_.distance.bdla, scratch);
  }
  const std::pair<uint32_t, double>* find_seeded(uint32_t slot) const {
    if (seeded.empty()) return nullptr;
    auto it = std::lower_bound(seeded.begin(), seeded.end(), std::make_pair(slot, -1.0));
    return it != seeded.end() && it->first == slot ? &*it : nullptr;
  }
  // Evaluates and offers the walk's starting entries, before the walk.
  void seed(const std::vector<uint32_t>& slots) {
    std::vector<uint32_t> unique(slots);
    std::sort(unique.begin(), unique.end());
    unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
    for (uint32_t slot : unique) seeded.emplace_back(slot, evaluate(slot));
    for (const auto& [slot, d] : seeded) offer(slot, d);
  }
  double distance(uint32_t slot) override {
    if (const auto* s = find_seeded(slot)) return s->second;
    return evaluate(slot);
  }
  double lower_bound(uint32_t slot) override {
    if (!index.live_[slot] || find_seeded(slot)) return std::numeric_limits<double>::infinity();
    if (index.list_) return 0;  // no bound but the tree's
    ++stats.lower_bounds;
    if (index.vectors_) return index.vectors_->lower_bound(vquery, slot);
    return index.bound_->lower_bound(code.data(), index.codes_.data() + static_cast<size_t>(slot) * code.size());
  }
  void offer(uint32_t slot, double d) override {
    if (!index.live_[slot] || (walking && find_seeded(slot))) return;
    const IndexHit hit{index.ids_[slot], d};
    if (k == 0) {
      if (d <= range_radius) hits.push_back(hit);
      return;
    }
    if (hits.size() < k) {
      hits.push_back(hit);
      std::push_heap(hits.begin(), hits.end(), hit_less);
    } else if (hit_less(hit, hits.front())) {
      std::pop_heap(hits.begin(), hits.end(), hit_less);
      hits.back() = hit;
      std::push_heap(hits.begin(), hits.end(), hit_less);
    }
  }
  // Walks the tree, then returns the hits sorted by (distance, id), filling stats when given.
  std::vector<IndexHit> search_tree(IndexQueryStats* out) {
    VpSearchCounters c;
    walking = true;
    index.tree_.search(*this, &c);
    stats.nodes_visited = c.nodes_visited;
    stats.pruned_by_tree = c.pruned_by_tree;
    stats.pruned_by_lower_bound = c.pruned_by_lower_bound;
    return finish(out);
  }
  std::vector<IndexHit> finish(IndexQueryStats* out) {
    std::sort(hits.begin(), hits.end(), hit_less);
    if (out) *out = stats;
    return std::move(hits);
  }
  double radius() const override {
    if (k == 0) return range_radius;
    return hits.size() < k ? std::numeric_limits<double>::infinity() : hits.front().distance;
  }
};

SignatureIndex::SignatureIndex(const IndexOptions& options) : options_(options) {
  std::string why;
  if (!index_kind_supported(options.kind, &why)) fail(ErrorCode::kInvalidArgument, "index: " + why);
  check_distance_options(options.distance);
  if (options.leaf_size == 0 || options.leaf_size > 4096)
    fail(ErrorCode::kInvalidArgument, "index: leaf_size must be in [1, 4096]");
  if (!(options.max_dead_fraction > 0 && options.max_dead_fraction <= 1))
    fail(ErrorCode::kInvalidArgument, "index: max_dead_fraction must be in (0, 1]");
  if (options.num_threads > 256) fail(ErrorCode::kInvalidArgument, "index: num_threads must be at most 256");
  if (options.refine_factor == 0 || options.refine_factor > 1000)
    fail(ErrorCode::kInvalidArgument, "index: refine_factor must be in [1, 1000]");
  const KindEntry& entry = *find_kind(options.kind);
  if (entry.index == IndexStorage::kRefine) {
    IndexOptions filter = options;
    filter.kind = entry.filter_kind;
    filter_ = std::make_unique<SignatureIndex>(filter);
  } else if (entry.index == IndexStorage::kFeatures) {
    bound_ = std::make_unique<CentroidBound>(options.distance.bdla, options.bands_per_group);
    prefilter_ = std::make_unique<CentroidPrefilter>(*bound_, options.use_flann);
  } else if (entry.index == IndexStorage::kSignatures) {
    list_ = std::make_unique<SignatureList>(options.kind, options.distance);
  } else {
    vectors_ = std::make_unique<VectorStore>(options.kind, options.distance);
  }
}

SignatureIndex::~SignatureIndex() = default;

// Every member that others point into (the bound, the prefilter, the arrays) lives on the heap, so
// a move only hands the pointers over and allocates nothing.
SignatureIndex::SignatureIndex(SignatureIndex&& o) noexcept
    : options_(o.options_),
      bound_(std::move(o.bound_)),
      store_(std::move(o.store_)),
      vectors_(std::move(o.vectors_)),
      list_(std::move(o.list_)),
      ids_(std::move(o.ids_)),
      live_(std::move(o.live_)),
      codes_(std::move(o.codes_)),
      table_(std::move(o.table_)),
      labels_(std::move(o.labels_)),
      tree_(std::move(o.tree_)),
      live_count_(o.live_count_),
      built_count_(o.built_count_),
      prefilter_(std::move(o.prefilter_)),
      filter_(std::move(o.filter_)),
      refined_(std::move(o.refined_)) {}

SignatureIndex& SignatureIndex::operator=(SignatureIndex&& o) noexcept {
  if (this != &o) {
    options_ = o.options_;
    bound_ = std::move(o.bound_);
    store_ = std::move(o.store_);
    vectors_ = std::move(o.vectors_);
    list_ = std::move(o.list_);
    ids_ = std::move(o.ids_);
    live_ = std::move(o.live_);
    codes_ = std::move(o.codes_);
    table_ = std::move(o.table_);
    labels_ = std::move(o.labels_);
    tree_ = std::move(o.tree_);
    live_count_ = o.live_count_;
    built_count_ = o.built_count_;
    prefilter_ = std::move(o.prefilter_);
    filter_ = std::move(o.filter_);
    refined_ = std::move(o.refined_);
  }
  return *this;
}

size_t SignatureIndex::size() const {
  if (filter_) return filter_->size();
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return live_count_;
}

uint32_t SignatureIndex::find_slot(uint64_t id) const {
  if (table_.empty()) return kVpNone;
  const size_t cap = table_.size();
  for (size_t i = bucket(id, cap);; i = i + 1 == cap ? 0 : i + 1) {
    const uint32_t s = table_[i];
    if (s == kVpNone) return kVpNone;
    if (ids_[s] == id) return live_[s] ? s : kVpNone;
  }
}

// Sized for a load factor of 1 / headroom: 4/3 after a build or a load (about 5.3 bytes an
// entry), 2 when adds outgrow it (so growing stays amortised O(1)); grown past 3/4.
std::vector<uint32_t> SignatureIndex::id_table_for(const std::vector<uint64_t>& ids, const std::vector<uint8_t>& live,
                                                   double headroom) {
  const size_t cap =
      std::max<size_t>(16, static_cast<size_t>(std::ceil(static_cast<double>(ids.size() + 1) * headroom)));
  std::vector<uint32_t> table(cap, kVpNone);
  for (uint32_t s = 0; s < ids.size(); ++s)
    if (live[s]) {
      size_t i = bucket(ids[s], cap);
      while (table[i] != kVpNone && ids[table[i]] != ids[s]) i = i + 1 == cap ? 0 : i + 1;
      table[i] = s;  // a tombstoned slot with the same id is replaced
    }
  return table;
}

void SignatureIndex::id_table_grow(double headroom) {
  table_ = id_table_for(ids_, live_, headroom);
}

void SignatureIndex::id_table_insert(uint32_t slot) {
  const size_t cap = table_.size();
  size_t i = bucket(ids_[slot], cap);
  while (table_[i] != kVpNone && ids_[table_[i]] != ids_[slot]) i = i + 1 == cap ? 0 : i + 1;
  table_[i] = slot;  // a tombstoned slot with the same id is replaced
}

VpTree::Distance SignatureIndex::slot_distance(std::vector<DistanceScratch>& scratch) const {
  // Each callback holds two pointers at most, so std::function keeps it without allocating.
  if (vectors_) return [v = vectors_.get()](uint32_t a, uint32_t b, uint32_t) { return v->distance(a, b); };
  if (list_)
    return [l = list_.get(), &scratch](uint32_t a, uint32_t b, uint32_t t) {
      return l->distance(a, b, scratch[t].solver);
    };
  return [this, &scratch](uint32_t a, uint32_t b, uint32_t t) {
    return store_.distance(a, b, options_.distance.bdla, scratch[t]);
  };
}

void SignatureIndex::append_entry(uint64_t id, uint32_t slot) {
  ids_.push_back(id);
  live_.push_back(1);
  if (bound_) {
    codes_.resize(codes_.size() + bound_->dims());
    bound_->encode(store_.features(slot), store_.feature_count(slot), codes_.data() + codes_.size() - bound_->dims());
  }
  if (4 * (ids_.size() + 1) > 3 * table_.size())
    id_table_grow(2.0);
  else
    id_table_insert(slot);
  ++live_count_;
}

bool SignatureIndex::contains(uint64_t id) const {
  if (filter_) return filter_->contains(id);
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return find_slot(id) != kVpNone;
}

void SignatureIndex::check_kind(const Signature& s, const char* what) const {
  if (s.kind() != options_.kind)
    fail(ErrorCode::kInvalidArgument, std::string("index holds ") + signature_kind_name(options_.kind) +
                                          " signatures; " + what + " " + signature_kind_name(s.kind()));
}

void SignatureIndex::add(uint64_t id, const Signature& signature) {
  std::unique_lock<std::shared_mutex> lock(mutex_);
  if (filter_) {
    check_kind(signature, "this one is");
    const Signature part = find_kind(options_.kind)->filter_part(signature);
    std::unordered_map<uint64_t, Signature> node;
    node.emplace(id, signature);
    refined_.reserve(refined_.size() + 1);
    filter_->add(id, part);  // refuses a present id
    refined_.merge(node);    // reserved above: moves the node, allocates nothing
    return;
  }
  if (find_slot(id) != kVpNone)
    fail(ErrorCode::kInvalidArgument, "index: id " + std::to_string(id) + " is already present");
  check_kind(signature, "this one is");
  const size_t slots_before = ids_.size(), live_before = live_count_;
  const bool had_layout = vectors_ && vectors_->has_layout();
  const uint32_t slot = vectors_ ? vectors_->add(signature) : list_ ? list_->add(signature) : store_.add(signature);
  try {
    append_entry(id, slot);
    if (prefilter_) prefilter_->add(slot, codes_.data() + static_cast<size_t>(slot) * bound_->dims());
    // One scratch serves both callbacks: the descent and a leaf split never overlap.
    std::vector<DistanceScratch> scratch(1);
    const VpTree::Distance distance = slot_distance(scratch);
    tree_.insert(
        slot, [&](uint32_t e) { return distance(slot, e, 0); }, distance);
  } catch (...) {
    // The tree may hold part of the insertion: rebuild it over the entries as before the call.
    drop_slots_from(slots_before, live_before);
    if (vectors_ && !had_layout) vectors_ = std::make_unique<VectorStore>(options_.kind, options_.distance);
    rebuild_locked(nullptr);
    throw;
  }
  if (needs_rebuild_locked()) rebuild_locked(nullptr);
}

// Forgets the slots from slots_before on (appended since; none is in the tree after a rebuild).
void SignatureIndex::drop_slots_from(size_t slots_before, size_t live_count_before) {
  if (vectors_)
    vectors_->truncate(slots_before);
  else if (list_)
    list_->truncate(slots_before);
  else
    store_.truncate(slots_before);
  ids_.resize(slots_before);
  live_.resize(slots_before);
  if (bound_) codes_.resize(slots_before * bound_->dims());
  live_count_ = live_count_before;
  id_table_grow(4.0 / 3.0);
  if (prefilter_) prefilter_rebuild_locked();
}

bool SignatureIndex::add_batch(const std::vector<uint64_t>& ids, const std::vector<const Signature*>& signatures,
                               const Progress& progress) {
  if (ids.size() != signatures.size()) fail(ErrorCode::kInvalidArgument, "index: ids and signatures differ in count");
  std::unique_lock<std::shared_mutex> lock(mutex_);
  if (filter_) {
    // Everything that can fail happens before the filter index changes, and nothing after it.
    const KindEntry& entry = *find_kind(options_.kind);
    std::vector<Signature> parts;
    parts.reserve(signatures.size());
    std::unordered_map<uint64_t, Signature> staged;
    staged.reserve(signatures.size());
    for (size_t i = 0; i < signatures.size(); ++i) {
      if (!signatures[i]) fail(ErrorCode::kInvalidArgument, "index: null signature");
      check_kind(*signatures[i], "one of the batch is");
      parts.push_back(entry.filter_part(*signatures[i]));
      if (!staged.emplace(ids[i], *signatures[i]).second)
        fail(ErrorCode::kInvalidArgument, "index: id " + std::to_string(ids[i]) + " is repeated or already present");
    }
    std::vector<const Signature*> part_list(parts.size());
    for (size_t i = 0; i < parts.size(); ++i) part_list[i] = &parts[i];
    refined_.reserve(refined_.size() + staged.size());
    if (!filter_->add_batch(ids, part_list, progress)) return false;
    refined_.merge(staged);  // reserved above: moves the nodes, no rehash
    return true;
  }
  {
    std::unordered_set<uint64_t> seen;
    for (uint64_t id : ids)
      if (!seen.insert(id).second || find_slot(id) != kVpNone)
        fail(ErrorCode::kInvalidArgument, "index: id " + std::to_string(id) + " is repeated or already present");
  }
  // Validate and pack everything before touching the index, so a bad signature changes nothing.
  SignatureStore staged;
  std::unique_ptr<VectorStore> staged_vectors;
  std::unique_ptr<SignatureList> staged_list;
  if (vectors_) staged_vectors = std::make_unique<VectorStore>(vectors_->compacted({}));  // same layout, empty
  if (list_) staged_list = std::make_unique<SignatureList>(list_->compacted({}));
  for (const Signature* s : signatures) {
    if (!s) fail(ErrorCode::kInvalidArgument, "index: null signature");
    check_kind(*s, "one of the batch is");
    if (staged_vectors)
      staged_vectors->add(*s);
    else if (staged_list)
      staged_list->add(*s);
    else
      staged.add(*s);
  }
  const size_t slots_before = ids_.size();
  const size_t live_count_before = live_count_;
  const bool had_layout = vectors_ && vectors_->has_layout();
  try {
    if (staged_vectors && !had_layout && staged_vectors->has_layout()) vectors_->set_layout(staged_vectors->layout());
    const size_t count = staged_vectors ? staged_vectors->size() : staged_list ? staged_list->size() : staged.size();
    for (uint32_t i = 0; i < count; ++i) {
      const uint32_t slot = staged_vectors ? vectors_->add_packed(staged_vectors->floats(i), staged_vectors->doubles(i))
                            : staged_list  ? list_->add_staged(*staged_list, i)
                                           : store_.add_packed(staged.features(i), staged.feature_count(i));
      append_entry(ids[i], slot);
    }
    rebuild_locked(progress);
  } catch (...) {
    // rebuild_locked changes nothing before it finishes: drop the appended entries again, so the
    // index is as before the call whatever failed (cancellation, memory, a distance).
    drop_slots_from(slots_before, live_count_before);
    if (vectors_ && !had_layout) vectors_ = std::make_unique<VectorStore>(options_.kind, options_.distance);
    std::exception_ptr failure = std::current_exception();
    try {
      std::rethrow_exception(failure);
    } catch (const Error& e) {
      if (e.code() == ErrorCode::kCancelled) return false;
      throw;
    }
  }
  return true;
}

bool SignatureIndex::remove(uint64_t id) {
  std::unique_lock<std::shared_mutex> lock(mutex_);
  if (filter_) {
    if (!filter_->remove(id)) return false;
    refined_.erase(id);
    return true;
  }
  const uint32_t slot = find_slot(id);
  if (slot == kVpNone) return false;
  live_[slot] = 0;
  --live_count_;
  if (prefilter_) prefilter_->remove(slot);
  if (needs_rebuild_locked()) rebuild_locked(nullptr);
  return true;
}

bool SignatureIndex::needs_rebuild_locked() const {
  const size_t slots = ids_.size();
  const size_t dead = slots - live_count_;
  if (slots >= 64 && static_cast<double>(dead) > options_.max_dead_fraction * static_cast<double>(slots)) return true;
  return slots >= 64 && slots - built_count_ > std::max<size_t>(built_count_, 64);
}

void SignatureIndex::rebuild() {
  if (filter_) return filter_->rebuild();
  std::unique_lock<std::shared_mutex> lock(mutex_);
  rebuild_locked(nullptr);
}

void SignatureIndex::verify() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  if (filter_) {
    filter_->verify();
    // Each entry's filter part is what the filter index holds: its distance to itself there is 0.
    const KindEntry& entry = *find_kind(options_.kind);
    if (refined_.size() != filter_->size())
      fail(ErrorCode::kCorruptData, "index: the refine entries and the filter index differ in count");
    for (const auto& [id, signature] : refined_) {
      const std::vector<IndexHit> hit = filter_->knn(entry.filter_part(signature), 1);
      if (hit.empty() || hit[0].distance != 0)
        fail(ErrorCode::kCorruptData,
             "index: entry " + std::to_string(id) + "'s filter part is not in the filter index");
    }
    return;
  }
  const uint32_t threads = std::max<uint32_t>(1, options_.num_threads);
  std::vector<DistanceScratch> scratch(threads);
  const std::string problem = tree_.verify(slot_distance(scratch), threads);
  if (!problem.empty()) fail(ErrorCode::kCorruptData, "index tree does not match its signatures: " + problem);
}

// Compacts away tombstones and builds the tree over the live entries. Throws Error(kCancelled) if
// progress cancels; whatever throws, nothing is changed (everything is made aside, then swapped in).
void SignatureIndex::rebuild_locked(const Progress& progress) {
  std::vector<uint32_t> keep;
  keep.reserve(live_count_);
  for (uint32_t s = 0; s < ids_.size(); ++s)
    if (live_[s]) keep.push_back(s);
  const uint32_t threads = std::max<uint32_t>(1, options_.num_threads);
  VpTreeOptions topt;
  topt.leaf_size = options_.leaf_size;
  topt.seed = options_.seed;
  topt.num_threads = options_.num_threads;
  // The tree is built over the live slots as they are, then the entries are stored in its depth-first
  // order and the tree renumbered to match.
  VpTree built;
  VpTree::Progress tree_progress;
  if (progress) tree_progress = [&](size_t done, size_t total) { return progress(done, total); };
  std::vector<DistanceScratch> scratch(threads);
  if (!built.build(keep, slot_distance(scratch), topt, tree_progress))
    fail(ErrorCode::kCancelled, "index build cancelled");
  keep = depth_first_slots(built);
  std::vector<uint32_t> new_slot(ids_.size(), kVpNone);
  for (uint32_t i = 0; i < keep.size(); ++i) new_slot[keep[i]] = i;
  VpTree tree = renumbered(built, new_slot, static_cast<uint32_t>(keep.size()));
  built.clear();
  SignatureStore store;
  std::unique_ptr<VectorStore> vectors;
  std::unique_ptr<SignatureList> list;
  if (vectors_)
    vectors = std::make_unique<VectorStore>(vectors_->compacted(keep));
  else if (list_)
    list = std::make_unique<SignatureList>(list_->compacted(keep));
  else
    store = store_.compacted(keep);
  const size_t dims = bound_ ? bound_->dims() : 0;
  std::vector<uint64_t> ids(keep.size());
  std::vector<uint16_t> codes(keep.size() * dims);
  std::vector<std::string> labels;
  for (uint32_t i = 0; i < keep.size(); ++i) {
    ids[i] = ids_[keep[i]];
    std::copy_n(codes_.data() + static_cast<size_t>(keep[i]) * dims, dims,
                codes.data() + static_cast<size_t>(i) * dims);
  }
  if (!labels_.empty()) {
    labels.resize(keep.size());
    for (uint32_t i = 0; i < keep.size(); ++i)
      if (keep[i] < labels_.size()) labels[i] = labels_[keep[i]];
  }
  std::vector<uint8_t> live(ids.size(), 1);
  std::vector<uint32_t> table = id_table_for(ids, live, 4.0 / 3.0);
  std::unique_ptr<CentroidPrefilter> prefilter;
  if (bound_) {
    prefilter = std::make_unique<CentroidPrefilter>(*bound_, options_.use_flann);
    prefilter->rebuild(codes.data(), live.data(), ids.size());
  }
  // Nothing below allocates.
  if (vectors)
    vectors_ = std::move(vectors);
  else if (list)
    list_ = std::move(list);
  else
    store_ = std::move(store);
  ids_ = std::move(ids);
  live_ = std::move(live);
  codes_ = std::move(codes);
  labels_ = std::move(labels);
  tree_ = std::move(tree);
  table_ = std::move(table);
  if (prefilter) prefilter_ = std::move(prefilter);
  live_count_ = ids_.size();
  built_count_ = ids_.size();
}

void SignatureIndex::prefilter_rebuild_locked() {
  if (prefilter_) prefilter_->rebuild(codes_.data(), live_.data(), ids_.size());
}

void SignatureIndex::set_label(uint64_t id, const std::string& label) {
  if (filter_) return filter_->set_label(id, label);
  std::unique_lock<std::shared_mutex> lock(mutex_);
  const uint32_t slot = find_slot(id);
  if (slot == kVpNone) fail(ErrorCode::kInvalidArgument, "index: id " + std::to_string(id) + " is not present");
  if (label.size() > 65535) fail(ErrorCode::kLimitExceeded, "index: label longer than 65535 bytes");
  if (labels_.size() < ids_.size()) labels_.resize(ids_.size());
  labels_[slot] = label;
}

std::string SignatureIndex::label(uint64_t id) const {
  if (filter_) return filter_->label(id);
  std::shared_lock<std::shared_mutex> lock(mutex_);
  const uint32_t slot = find_slot(id);
  if (slot == kVpNone) fail(ErrorCode::kInvalidArgument, "index: id " + std::to_string(id) + " is not present");
  return slot < labels_.size() ? labels_[slot] : std::string();
}

std::vector<IndexHit> SignatureIndex::knn(const Signature& query, size_t k, IndexQueryStats* stats) const {
  if (filter_) return refine_knn(query, k, stats);
  std::shared_lock<std::shared_mutex> lock(mutex_);
  Searcher s(*this, query);
  s.k = k;
  if (k == 0 || live_count_ == 0) return s.finish(stats);
  // BDLA: seed the radius with the k entries whose centroids are nearest.
  if (prefilter_) s.seed(prefilter_->nearest(s.code.data(), k, codes_.data(), live_.data(), ids_.size()));
  return s.search_tree(stats);
}

std::vector<IndexHit> SignatureIndex::range(const Signature& query, double radius, IndexQueryStats* stats) const {
  if (!(radius >= 0) || !std::isfinite(radius))
    fail(ErrorCode::kInvalidArgument, "index: range radius must be finite and non-negative");
  if (filter_)
    fail(ErrorCode::kInvalidArgument, std::string("index: a ") + signature_kind_name(options_.kind) +
                                          " index is served by filter-and-refine and answers k-nearest queries only");
  std::shared_lock<std::shared_mutex> lock(mutex_);
  Searcher s(*this, query);
  s.k = 0;
  s.range_radius = radius;
  return s.search_tree(stats);
}

// Every live entry evaluated: k > 0 keeps the k nearest, k == 0 those within radius.
std::vector<IndexHit> SignatureIndex::brute_force(const Signature& query, size_t k, double radius,
                                                  IndexQueryStats* stats) const {
  if (filter_) return refine_brute_force(query, k, radius);
  std::shared_lock<std::shared_mutex> lock(mutex_);
  Searcher s(*this, query);
  s.k = k;
  s.range_radius = radius;
  for (uint32_t slot = 0; slot < ids_.size(); ++slot)
    if (live_[slot]) s.offer(slot, s.distance(slot));
  return s.finish(stats);
}

std::vector<IndexHit> SignatureIndex::brute_force_knn(const Signature& query, size_t k, IndexQueryStats* stats) const {
  if (k == 0) return {};
  return brute_force(query, k, 0.0, stats);
}

std::vector<IndexHit> SignatureIndex::brute_force_range(const Signature& query, double radius) const {
  return brute_force(query, 0, radius, nullptr);
}

IndexMemory SignatureIndex::memory() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  if (filter_) {
    // The refine signatures counted as their saved form's bytes (what they hold, near enough).
    IndexMemory m = filter_->memory();
    for (const auto& entry : refined_) m.signature_bytes += serialized_signature_size(entry.second);
    m.index_bytes +=
        refined_.bucket_count() * sizeof(void*) + refined_.size() * (sizeof(Signature) + 2 * sizeof(void*));
    return m;
  }
  IndexMemory m;
  m.entries = live_count_;
  m.signature_bytes = vectors_ ? vectors_->value_bytes() : list_ ? list_->total_saved_bytes() : store_.feature_bytes();
  m.index_bytes = (vectors_ ? vectors_->bound_bytes()
                   : list_  ? list_->bookkeeping_bytes()
                            : store_.bookkeeping_bytes()) +
                  ids_.capacity() * sizeof(uint64_t) + live_.capacity() + codes_.capacity() * sizeof(uint16_t) +
                  table_.capacity() * sizeof(uint32_t) + labels_.capacity() * sizeof(std::string) +
                  tree_.memory_bytes() + (prefilter_ ? prefilter_->memory_bytes() : 0);
  for (const std::string& l : labels_)
    if (l.capacity() > 15) m.index_bytes += l.capacity();
  return m;
}

bool SignatureIndex::uses_flann() const {
  return prefilter_ && prefilter_->uses_flann();
}

// Filter-and-refine: the refine_factor x k nearest by the filter kind, exactly, then re-ranked by
// the kind's own distance.
std::vector<IndexHit> SignatureIndex::refine_knn(const Signature& query, size_t k, IndexQueryStats* stats) const {
  check_kind(query, "the query is");
  const KindEntry& entry = *find_kind(options_.kind);
  const Signature part = entry.filter_part(query);
  std::shared_lock<std::shared_mutex> lock(mutex_);
  const size_t wanted = k > std::numeric_limits<size_t>::max() / options_.refine_factor
                            ? std::numeric_limits<size_t>::max()
                            : k * options_.refine_factor;
  std::vector<IndexHit> hits = filter_->knn(part, wanted, stats);
  EmdSolver solver;
  for (IndexHit& h : hits) h.distance = entry.distance(query, refined_.at(h.id), options_.distance, &solver);
  if (stats) {
    stats->refined = hits.size();
    stats->exact_evaluations += hits.size();
  }
  std::sort(hits.begin(), hits.end(), hit_less);
  if (hits.size() > k) hits.resize(k);
  return hits;
}

// Every entry by the kind's own distance (what refine_knn approximates): the k nearest, or when k
// is 0 those within radius.
std::vector<IndexHit> SignatureIndex::refine_brute_force(const Signature& query, size_t k, double radius) const {
  check_kind(query, "the query is");
  const KindEntry& entry = *find_kind(options_.kind);
  std::shared_lock<std::shared_mutex> lock(mutex_);
  std::vector<IndexHit> hits;
  hits.reserve(refined_.size());
  EmdSolver solver;
  for (const auto& [id, signature] : refined_) {
    const double d = entry.distance(query, signature, options_.distance, &solver);
    if (k > 0 || d <= radius) hits.push_back({id, d});
  }
  std::sort(hits.begin(), hits.end(), hit_less);
  if (k > 0 && hits.size() > k) hits.resize(k);
  return hits;
}

size_t SignatureIndex::tree_depth() const {
  if (filter_) return filter_->tree_depth();
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return tree_.depth();
}

std::vector<uint64_t> SignatureIndex::ids() const {
  if (filter_) return filter_->ids();
  std::shared_lock<std::shared_mutex> lock(mutex_);
  std::vector<uint64_t> out;
  for (uint32_t s = 0; s < ids_.size(); ++s)
    if (live_[s]) out.push_back(ids_[s]);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace topomatch
