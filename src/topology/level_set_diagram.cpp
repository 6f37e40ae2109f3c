#include "topology/level_set_diagram.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>

namespace topomatch {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

enum State : uint8_t { kUnreached = 0, kQueued = 1, kSettled = 2 };

// The sweep's state. The waterfront is the set of queued vertices (the thesis: "waterfront
// corresponds to the priority queue"); every queued vertex carries the branch (front lineage) it
// was reached from, and branches are merged with a union-find when their fronts meet.
class Sweep {
 public:
  Sweep(const SurfaceMesh& mesh, const MlsdOptions& options) : mesh_(mesh), options_(options), n_(mesh.n_vertices()) {
    state_.assign(n_, kUnreached);
    dist_.assign(n_, kInf);
    branch_.assign(n_, 0);
    barred_.assign(n_, 0);
    node_at_.assign(n_, kInvalidIndex);
    mark_epoch_.assign(n_, 0);
    mark_seed_.assign(n_, 0);
    unvisited_epoch_.assign(n_, 0);
    unvisited_owner_.assign(n_, 0);
  }

  LevelSetDiagram run(uint32_t source) {
    const std::vector<double>* field = options_.distance_field;
    add_node(source, CriticalKind::kSource, kInvalidIndex, 0.0);
    branch_uf_.push_back(0);
    branch_node_.push_back(0);
    dist_[source] = field ? (*field)[source] : 0.0;
    state_[source] = kQueued;
    heap_.emplace(dist_[source], source);
    const auto& pos = mesh_.positions();
    while (!heap_.empty()) {
      // Named copies, not a structured binding: lambdas may capture those only from C++20 (clang).
      const double d = heap_.top().first;
      const uint32_t v = heap_.top().second;
      heap_.pop();
      if (state_[v] == kSettled || d > dist_[v]) continue;  // stale entry (lazy decrease-key)
      state_[v] = kSettled;
      const uint32_t b = find(branch_[v]);
      mesh_.for_each_neighbor(Vertex(v), [&](Vertex wv) {
        const uint32_t w = wv.idx;
        if (state_[w] == kSettled) return;
        double nd;
        if (field) {
          if (state_[w] == kQueued) return;
          nd = (*field)[w];
          if (!std::isfinite(nd)) return;
        } else {
          nd = d + (pos[w] - pos[v]).norm();
        }
        if (state_[w] == kUnreached) {
          state_[w] = kQueued;
          branch_[w] = b;
          barred_[w] = barred_[v];  // a dead front's successors stay dead
        } else if (nd >= dist_[w]) {
          return;
        }
        dist_[w] = nd;
        heap_.emplace(nd, w);
      });
      if (barred_[v] || v == source) continue;  // barred: "disallow ... to become saddles or maxima"
      detect_merge(v, b);
      const uint32_t arcs = collect_arcs(v);
      if (arcs == 0) {
        register_node(v, CriticalKind::kMaximum, branch_node_[find(branch_[v])]);  // front closed
      } else if (arcs >= 2) {
        classify_split(v);
      }
    }
    return finish(source);
  }

 private:
  uint32_t find(uint32_t b) {
    while (branch_uf_[b] != b) {
      branch_uf_[b] = branch_uf_[branch_uf_[b]];
      b = branch_uf_[b];
    }
    return b;
  }

  uint32_t new_branch(uint32_t node) {
    const uint32_t id = static_cast<uint32_t>(branch_uf_.size());
    branch_uf_.push_back(id);
    branch_node_.push_back(node);
    return id;
  }

  uint32_t add_node(uint32_t v, CriticalKind kind, uint32_t parent, double distance) {
    const uint32_t id = static_cast<uint32_t>(nodes_.size());
    nodes_.push_back({v, kind, parent, distance});
    alive_.push_back(1);
    node_at_[v] = id;
    return id;
  }

  // Registers a critical point unless the noise rule rejects it; returns the node or kInvalidIndex.
  uint32_t register_node(uint32_t v, CriticalKind kind, uint32_t parent) {
    if (options_.noise_filter) {
      uint32_t near = kInvalidIndex;
      auto check = [&](uint32_t w) {
        const uint32_t q = node_at_[w];
        if (near == kInvalidIndex && q != kInvalidIndex && alive_[q] && nodes_[q].kind != CriticalKind::kSource)
          near = q;
      };
      check(v);
      mesh_.for_each_neighbor(Vertex(v), [&](Vertex w) { check(w.idx); });
      if (near != kInvalidIndex) {
        const bool new_max = kind == CriticalKind::kMaximum;
        const bool old_max = nodes_[near].kind == CriticalKind::kMaximum;
        if (new_max != old_max) alive_[near] = 0;  // saddle + maximum one vertex apart: a bump
        return kInvalidIndex;
      }
    }
    return add_node(v, kind, parent, dist_[v]);
  }

  // Fronts of two different branches touching at v: a merge saddle (genus or a boundary hole).
  void detect_merge(uint32_t v, uint32_t b) {
    uint32_t merged_node = kInvalidIndex;
    bool registered = false;
    mesh_.for_each_neighbor(Vertex(v), [&](Vertex wv) {
      const uint32_t w = wv.idx;
      if (state_[w] != kQueued || barred_[w]) return;
      const uint32_t bw = find(branch_[w]);
      const uint32_t bv = find(b);
      if (bw == bv) return;
      if (!registered) {
        registered = true;
        merged_node = register_node(v, CriticalKind::kMergeSaddle, branch_node_[bv]);
      }
      branch_uf_[bw] = bv;
      if (merged_node != kInvalidIndex) branch_node_[bv] = merged_node;
    });
  }

  // The unsettled neighbours of v split into arcs of the link (consecutive around v through a
  // face); returns their number and keeps one vertex of each arc in arc_seeds_.
  uint32_t collect_arcs(uint32_t v) {
    link_.clear();
    mesh_.for_each_outgoing(Vertex(v), [&](Halfedge h) {
      link_.push_back({mesh_.to_vertex(h).idx, !mesh_.is_boundary(h)});
    });
    arc_seeds_.clear();
    const size_t k = link_.size();
    bool any = false;
    for (size_t i = 0; i < k; ++i) {
      if (state_[link_[i].vertex] == kSettled) continue;
      any = true;
      const size_t p = (i + k - 1) % k;
      // link_[p] and link_[i] share face(h_p) when h_p is not a boundary halfedge.
      const bool continues = k > 1 && link_[p].has_face && state_[link_[p].vertex] != kSettled;
      if (!continues) arc_seeds_.push_back(link_[i].vertex);
    }
    if (any && arc_seeds_.empty()) arc_seeds_.push_back(link_[0].vertex);  // the whole link
    return static_cast<uint32_t>(arc_seeds_.size());
  }

  uint32_t seed_find(uint32_t i) {
    while (seed_uf_[i] != i) i = seed_uf_[i] = seed_uf_[seed_uf_[i]];
    return i;
  }

  // The depth-first search on the waterfronts (Sec. 4.2.1.2), run as a breadth-first search in
  // lock step from one vertex of each arc so that the common case - the arcs are one front that
  // only looks split around v - stops as soon as the searches meet.
  void classify_split(uint32_t v) {
    const uint32_t k = static_cast<uint32_t>(arc_seeds_.size());
    ++epoch_;
    queues_.resize(k);
    heads_.assign(k, 0);
    seed_uf_.resize(k);
    unvisited_.assign(k, 0);
    for (uint32_t i = 0; i < k; ++i) {
      queues_[i].clear();
      queues_[i].push_back(arc_seeds_[i]);
      seed_uf_[i] = i;
      mark_epoch_[arc_seeds_[i]] = epoch_;
      mark_seed_[arc_seeds_[i]] = i;
    }
    uint32_t groups = k;
    const uint32_t need = std::max<uint32_t>(options_.min_unvisited, 1);
    for (;;) {
      bool progress = false;
      for (uint32_t i = 0; i < k; ++i) {
        if (heads_[i] >= queues_[i].size()) continue;
        progress = true;
        const uint32_t x = queues_[i][heads_[i]++];
        mesh_.for_each_neighbor(Vertex(x), [&](Vertex yv) {
          const uint32_t y = yv.idx;
          if (state_[y] == kQueued) {
            if (mark_epoch_[y] != epoch_) {
              mark_epoch_[y] = epoch_;
              mark_seed_[y] = i;
              queues_[i].push_back(y);
            } else {
              const uint32_t a = seed_find(i), c = seed_find(mark_seed_[y]);
              if (a != c) {
                seed_uf_[std::max(a, c)] = std::min(a, c);
                --groups;
              }
            }
          } else if (state_[y] == kUnreached) {
            if (unvisited_epoch_[y] == epoch_ && seed_find(unvisited_owner_[y]) == seed_find(i)) return;
            unvisited_epoch_[y] = epoch_;
            unvisited_owner_[y] = i;
            ++unvisited_[i];
          }
        });
        if (groups == 1) return;  // one front after all: a regular point
      }
      if (!progress) break;
      // Early stop: every group but one is complete and the open one is a real front.
      uint32_t open_root = kInvalidIndex;
      bool several_open = false;
      for (uint32_t i = 0; i < k && !several_open; ++i) {
        if (heads_[i] >= queues_[i].size()) continue;
        const uint32_t r = seed_find(i);
        if (open_root == kInvalidIndex)
          open_root = r;
        else if (r != open_root)
          several_open = true;
      }
      if (!several_open && open_root != kInvalidIndex && group_unvisited(open_root) >= need) break;
    }

    // Summarise the groups in seed order.
    group_roots_.clear();
    for (uint32_t i = 0; i < k; ++i)
      if (seed_find(i) == i) group_roots_.push_back(i);
    uint32_t significant = 0;
    for (uint32_t r : group_roots_)
      if (group_unvisited(r) >= need) ++significant;

    const uint32_t b = find(branch_[v]);
    if (significant >= 2) {  // case A: a good saddle
      const uint32_t s = register_node(v, CriticalKind::kSaddle, branch_node_[b]);
      // The group still open (or else the first) keeps branch b; the others get branches of their own.
      uint32_t keeper = group_roots_.front();
      for (uint32_t r : group_roots_)
        if (group_open(r)) keeper = r;
      for (uint32_t r : group_roots_) {
        if (group_unvisited(r) < need) {
          bar_group(r);
        } else if (r != keeper && s != kInvalidIndex) {
          const uint32_t nb = new_branch(s);
          for (uint32_t i = 0; i < k; ++i)
            if (seed_find(i) == r)
              for (uint32_t x : queues_[i]) branch_[x] = nb;
        }
      }
      if (s != kInvalidIndex) branch_node_[b] = s;
    } else if (significant == 1) {  // case C: a bad saddle, not registered; its dead fronts are noise
      for (uint32_t r : group_roots_)
        if (group_unvisited(r) < need) bar_group(r);
    } else {  // case B: a bad saddle with a good maximum
      register_node(v, CriticalKind::kMaximum, branch_node_[b]);
      for (uint32_t r : group_roots_) bar_group(r);
    }
  }

  uint32_t group_unvisited(uint32_t root) {
    uint32_t total = 0;
    for (uint32_t i = 0; i < unvisited_.size(); ++i)
      if (seed_find(i) == root) total += unvisited_[i];
    return total;
  }

  bool group_open(uint32_t root) {
    for (uint32_t i = 0; i < heads_.size(); ++i)
      if (seed_find(i) == root && heads_[i] < queues_[i].size()) return true;
    return false;
  }

  void bar_group(uint32_t root) {
    for (uint32_t i = 0; i < queues_.size(); ++i)
      if (seed_find(i) == root)
        for (uint32_t x : queues_[i]) barred_[x] = 1;
  }

  // Drops the nodes the noise rule killed; a survivor's parent becomes its nearest live ancestor.
  LevelSetDiagram finish(uint32_t source) {
    LevelSetDiagram out;
    out.source = source;
    std::vector<uint32_t> remap(nodes_.size(), kInvalidIndex);
    for (uint32_t i = 0; i < nodes_.size(); ++i) {
      if (!alive_[i]) continue;
      uint32_t p = nodes_[i].parent;
      while (p != kInvalidIndex && !alive_[p]) p = nodes_[p].parent;
      CriticalNode node = nodes_[i];
      node.parent = p == kInvalidIndex ? kInvalidIndex : remap[p];
      remap[i] = static_cast<uint32_t>(out.nodes.size());
      out.nodes.push_back(node);
    }
    for (uint32_t v = 0; v < n_; ++v)
      if (state_[v] != kSettled) dist_[v] = kInf;
    out.distance = std::move(dist_);
    return out;
  }

  struct LinkEntry {
    uint32_t vertex;
    bool has_face;  // the halfedge to vertex has a face, shared with the next link entry
  };

  const SurfaceMesh& mesh_;
  const MlsdOptions& options_;
  const uint32_t n_;
  std::vector<uint8_t> state_;
  std::vector<double> dist_;
  std::vector<uint32_t> branch_;
  std::vector<uint8_t> barred_;
  std::vector<uint32_t> branch_uf_;
  std::vector<uint32_t> branch_node_;
  std::vector<CriticalNode> nodes_;
  std::vector<uint8_t> alive_;
  std::vector<uint32_t> node_at_;
  std::priority_queue<std::pair<double, uint32_t>, std::vector<std::pair<double, uint32_t>>,
                      std::greater<std::pair<double, uint32_t>>>
      heap_;
  // Front search scratch.
  std::vector<LinkEntry> link_;
  std::vector<uint32_t> arc_seeds_;
  std::vector<std::vector<uint32_t>> queues_;
  std::vector<size_t> heads_;
  std::vector<uint32_t> seed_uf_;
  std::vector<uint32_t> unvisited_;
  std::vector<uint32_t> group_roots_;
  std::vector<uint32_t> mark_epoch_;
  std::vector<uint32_t> mark_seed_;
  std::vector<uint32_t> unvisited_epoch_;
  std::vector<uint32_t> unvisited_owner_;
  uint32_t epoch_ = 0;
};

}  // namespace

LevelSetDiagram modified_level_set_diagram(const SurfaceMesh& mesh, Vertex source, const MlsdOptions& options) {
  if (source.idx >= mesh.n_vertices())
    fail(ErrorCode::kInvalidArgument, "level set diagram: source " + std::to_string(source.idx) + " out of range");
  if (options.distance_field) {
    if (options.distance_field->size() != mesh.n_vertices())
      fail(ErrorCode::kInvalidArgument, "level set diagram: distance field has the wrong size");
    if (!std::isfinite((*options.distance_field)[source.idx]))
      fail(ErrorCode::kInvalidArgument, "level set diagram: distance field not finite at the source");
  }
  Sweep sweep(mesh, options);
  return sweep.run(source.idx);
}

}  // namespace topomatch
