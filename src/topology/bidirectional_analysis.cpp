#include "topology/bidirectional_analysis.h"

#include "core/error.h"
#include "geodesic/dijkstra.h"
#include "geodesic/heat_method.h"
#include "geometry/measures.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <queue>
#include <string>
#include <utility>

namespace topomatch {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Edge Dijkstra with a stop test after each settled vertex: the clusters, the geodesic limits and
// the region growths each need only a small ball, so they must not pay for whole-mesh sweeps.
class BallSearch {
 public:
  explicit BallSearch(const SurfaceMesh& mesh) : n_(mesh.n_vertices()) {
    offsets_ = mesh.adjacency_offsets();
    const auto& tgt = mesh.adjacency_targets();
    if (offsets_.size() != static_cast<size_t>(n_) + 1) offsets_.assign(n_ + 1, 0);
    arcs_.resize(tgt.size());
    for (uint32_t v = 0; v < n_; ++v)
      for (uint32_t k = offsets_[v]; k < offsets_[v + 1]; ++k)
        arcs_[k] = {tgt[k], (mesh.position(Vertex(tgt[k])) - mesh.position(Vertex(v))).norm()};
    dist_.assign(n_, kInfiniteDistance);
    pred_.assign(n_, kInvalidIndex);
  }

  // Sources are entered regardless of allowed; other vertices need allowed[v] != 0 (when set).
  // stop(v, d) is asked after v is settled at distance d; true ends the search.
  template <class Stop>
  void run(const std::vector<uint32_t>& sources, const uint8_t* allowed, double max_distance, Stop&& stop) {
    reset();
    const auto later = std::greater<std::pair<double, uint32_t>>();
    for (uint32_t s : sources) {
      if (dist_[s] == 0.0) continue;
      dist_[s] = 0.0;
      touched_.push_back(s);
      heap_.emplace_back(0.0, s);
    }
    std::make_heap(heap_.begin(), heap_.end(), later);
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), later);
      const auto [d, v] = heap_.back();
      heap_.pop_back();
      if (d > dist_[v]) continue;
      settled_.push_back(v);
      if (stop(v, d)) return;
      for (uint32_t k = offsets_[v]; k < offsets_[v + 1]; ++k) {
        const Arc& a = arcs_[k];
        const double nd = d + a.length;
        if (nd >= dist_[a.to] || nd > max_distance) continue;
        if (allowed && !allowed[a.to]) continue;
        if (dist_[a.to] == kInfiniteDistance) touched_.push_back(a.to);
        dist_[a.to] = nd;
        pred_[a.to] = v;
        heap_.emplace_back(nd, a.to);
        std::push_heap(heap_.begin(), heap_.end(), later);
      }
    }
  }
  template <class Stop>
  void run(uint32_t source, const uint8_t* allowed, double max_distance, Stop&& stop) {
    run(std::vector<uint32_t>{source}, allowed, max_distance, stop);
  }

  // Exact distances from the sources over the whole component, by a label-correcting sweep over
  // a circular bucket queue (Dial's buckets of half the mean edge length): a vertex improved after
  // it was scanned is scanned again, so the result equals Dijkstra's at a fraction of the heap cost.
  // Returns sum over reached v of weight[v] * distance(v).
  double weighted_distance_sum(const std::vector<uint32_t>& sources, const std::vector<double>& weight) {
    reset();
    if (buckets_.empty()) setup_buckets();
    const size_t nb = buckets_.size();
    size_t pending = 0;
    for (uint32_t s : sources) {
      if (dist_[s] == 0.0) continue;
      dist_[s] = 0.0;
      touched_.push_back(s);
      buckets_[0].emplace_back(0.0, s);
      ++pending;
    }
    for (size_t cur = 0; pending > 0; cur = (cur + 1) % nb) {
      std::vector<std::pair<double, uint32_t>>& bucket = buckets_[cur];
      for (size_t i = 0; i < bucket.size(); ++i) {  // the bucket may grow while it is scanned
        const auto [d, v] = bucket[i];
        --pending;
        if (d > dist_[v]) continue;
        for (uint32_t k = offsets_[v]; k < offsets_[v + 1]; ++k) {
          const Arc& a = arcs_[k];
          const double nd = d + a.length;
          if (nd >= dist_[a.to]) continue;
          if (dist_[a.to] == kInfiniteDistance) touched_.push_back(a.to);
          dist_[a.to] = nd;
          buckets_[static_cast<size_t>(nd / bucket_width_) % nb].emplace_back(nd, a.to);
          ++pending;
        }
      }
      bucket.clear();
    }
    double sum = 0.0;
    for (uint32_t v : touched_) sum += weight[v] * dist_[v];
    return sum;
  }

  double distance(uint32_t v) const { return dist_[v]; }
  const std::vector<uint32_t>& offsets() const { return offsets_; }  // CSR, n + 1 entries
  // The distance field of the last run over all vertices (+inf where not reached).
  const std::vector<double>& distances_of_settled() const { return dist_; }
  uint32_t predecessor(uint32_t v) const { return pred_[v]; }
  const std::vector<uint32_t>& settled() const { return settled_; }

 private:
  void reset() {
    for (uint32_t v : touched_) {
      dist_[v] = kInfiniteDistance;
      pred_[v] = kInvalidIndex;
    }
    touched_.clear();
    settled_.clear();
    heap_.clear();
  }

  // A bucket spans half the mean edge; the circle must cover the longest edge so that no
  // relaxation wraps onto a bucket still to be scanned in this round.
  void setup_buckets() {
    double total = 0.0, longest = 0.0;
    for (const Arc& a : arcs_) {
      total += a.length;
      longest = std::max(longest, a.length);
    }
    const double mean = arcs_.empty() ? 1.0 : total / static_cast<double>(arcs_.size());
    bucket_width_ = mean > 0.0 ? 0.5 * mean : 1.0;
    // Very long edges (rare) would need many buckets; widen the buckets instead (still exact).
    const double count = std::min(longest / bucket_width_ + 2.0, 4096.0);
    bucket_width_ = std::max(bucket_width_, longest / (count - 2.0));
    buckets_.assign(static_cast<size_t>(count), {});
  }

  struct Arc {
    uint32_t to;
    double length;
  };
  uint32_t n_;
  double bucket_width_ = 1.0;
  std::vector<std::vector<std::pair<double, uint32_t>>> buckets_;
  std::vector<uint32_t> offsets_;
  std::vector<Arc> arcs_;
  std::vector<double> dist_;
  std::vector<uint32_t> pred_;
  std::vector<uint32_t> touched_;
  std::vector<uint32_t> settled_;
  std::vector<std::pair<double, uint32_t>> heap_;
};

const auto never_stop = [](uint32_t, double) { return false; };

// A maximum (or source) of one LSD tree: the thesis's M_i.
struct Extremum {
  uint32_t tree;
  uint32_t node;
  uint32_t vertex;
};

// A tree node reference; node == kInvalidIndex means "undefined" (the parent of a source).
struct Anchor {
  uint32_t tree = 0;
  uint32_t node = kInvalidIndex;
};

struct Cluster {
  uint32_t a, b;               // Extremum indices, a == b when unpaired
  std::vector<uint32_t> path;  // path(m, f(m)), m first
};

class Analysis {
 public:
  Analysis(const SurfaceMesh& mesh, const BdlaOptions& options)
      : mesh_(mesh), options_(options), n_(mesh.n_vertices()), search_(mesh) {}

  BdlaResult run() {
    select_component();
    select_seeds_and_diagrams();
    cluster_maxima();
    areas_ = vertex_areas(mesh_);
    normals_ = vertex_normals(mesh_);
    region_of_.assign(n_, kInvalidIndex);
    for (const Cluster& c : clusters_) extract_protrusion(c);
    extract_segments();
    finish();
    return std::move(result_);
  }

 private:
  // The largest component by area (ties: the lowest vertex); free_ marks its vertices not yet in
  // a region.
  void select_component() {
    const VertexComponents comps = vertex_components(mesh_);
    const std::vector<double> area = vertex_areas(mesh_);
    std::vector<double> comp_area(comps.count, 0.0);
    std::vector<uint32_t> comp_first(comps.count, kInvalidIndex);
    for (uint32_t v = 0; v < n_; ++v) {
      comp_area[comps.label[v]] += area[v];
      if (comp_first[comps.label[v]] == kInvalidIndex) comp_first[comps.label[v]] = v;
    }
    uint32_t best = 0;
    for (uint32_t c = 1; c < comps.count; ++c)
      if (comp_area[c] > comp_area[best]) best = c;
    start_ = comp_first[best];
    free_.assign(n_, 0);
    for (uint32_t v = 0; v < n_; ++v)
      if (comps.label[v] == best) {
        free_[v] = 1;
        ++remaining_;
      }
    component_area_ = free_area_ = comp_area[best];
  }

  // The thesis's two-sweep diameter heuristic (Sec. 4.2.1.2): the vertex farthest from the
  // component's first vertex is s1, the vertex farthest from s1 (read off s1's own LSD field) is s2.
  // Further sources by farthest-point sampling (Sec. 6.2.1 / 7.2: more slicing directions).
  void select_seeds_and_diagrams() {
    search_.run(start_, nullptr, kInfiniteDistance, never_stop);
    result_.seeds.push_back(farthest(search_.distances_of_settled()));
    add_diagram();
    std::vector<double> nearest_seed = result_.diagrams[0].distance;
    while (result_.seeds.size() < options_.seed_count) {
      const uint32_t far = farthest(nearest_seed);
      if (far == kInvalidIndex) break;
      result_.seeds.push_back(far);
      add_diagram();
      const std::vector<double>& d = result_.diagrams.back().distance;
      for (uint32_t v = 0; v < n_; ++v) nearest_seed[v] = std::min(nearest_seed[v], d[v]);
    }
  }

  void add_diagram() {
    if (options_.check) options_.check();
    const Vertex seed(result_.seeds.back());
    if (!options_.heat_method_lsd) {
      result_.diagrams.push_back(modified_level_set_diagram(mesh_, seed, options_.lsd));
      return;
    }
    if (!heat_) heat_ = std::make_unique<HeatMethodSolver>(mesh_, options_.heat);
    const std::vector<double> field = heat_->compute({seed});
    MlsdOptions lsd = options_.lsd;
    lsd.distance_field = &field;
    result_.diagrams.push_back(modified_level_set_diagram(mesh_, seed, lsd));
  }

  // The free vertex with the largest finite positive value (ties: the lowest index).
  uint32_t farthest(const std::vector<double>& field) const {
    uint32_t far = kInvalidIndex;
    double far_d = 0.0;
    for (uint32_t v = 0; v < n_; ++v)
      if (free_[v] && std::isfinite(field[v]) && field[v] > far_d) {
        far_d = field[v];
        far = v;
      }
    if (far == kInvalidIndex && result_.seeds.empty()) far = start_;  // a single vertex
    return far;
  }

  const CriticalNode& node(uint32_t tree, uint32_t i) const { return result_.diagrams[tree].nodes[i]; }
  uint32_t parent_of(const Extremum& e) const { return node(e.tree, e.node).parent; }

  // Eq. 5.1: f(m) is the nearest extremum n of another tree with g_v(n, m) <= g_v(P(m), m), found
  // by a search from m that stops at the first such n or at P(m). Sources have no P and stay
  // alone (case 1); they are taken last so that another tree's maximum can pair with them first.
  void cluster_maxima() {
    std::vector<Extremum> ext;
    for (uint32_t t = 0; t < result_.diagrams.size(); ++t)
      for (uint32_t i = 0; i < result_.diagrams[t].nodes.size(); ++i)
        if (node(t, i).kind == CriticalKind::kMaximum) ext.push_back({t, i, node(t, i).vertex});
    for (uint32_t t = 0; t < result_.diagrams.size(); ++t) ext.push_back({t, 0, node(t, 0).vertex});
    std::vector<uint32_t> first_at(n_, kInvalidIndex), next_at(ext.size(), kInvalidIndex);
    for (uint32_t e = static_cast<uint32_t>(ext.size()); e-- > 0;) {
      next_at[e] = first_at[ext[e].vertex];
      first_at[ext[e].vertex] = e;
    }
    std::vector<uint8_t> in_u(ext.size(), 1);
    for (uint32_t e = 0; e < ext.size(); ++e) {
      if (!in_u[e]) continue;
      in_u[e] = 0;
      Cluster c{e, e, {ext[e].vertex}};
      const uint32_t p = parent_of(ext[e]);
      if (p != kInvalidIndex) {
        const uint32_t pv = node(ext[e].tree, p).vertex;
        uint32_t partner = kInvalidIndex;
        search_.run(ext[e].vertex, nullptr, kInfiniteDistance, [&](uint32_t v, double) {
          for (uint32_t k = first_at[v]; k != kInvalidIndex; k = next_at[k])
            if (in_u[k] && ext[k].tree != ext[e].tree) {
              partner = k;
              return true;
            }
          return v == pv;
        });
        if (partner != kInvalidIndex) {
          in_u[partner] = 0;
          c.b = partner;
          c.path.clear();
          for (uint32_t v = ext[partner].vertex; v != kInvalidIndex; v = search_.predecessor(v)) c.path.push_back(v);
          std::reverse(c.path.begin(), c.path.end());
        }
      }
      result_.clusters.push_back({ext[c.a].vertex, ext[c.b].vertex});
      clusters_.push_back(std::move(c));
    }
    extrema_ = std::move(ext);
  }

  bool is_source(const Anchor& a) const {
    return a.node != kInvalidIndex && node(a.tree, a.node).kind == CriticalKind::kSource;
  }
  uint32_t vertex_of(const Anchor& a) const { return node(a.tree, a.node).vertex; }

  // Geodesic distance of each target from source (whole component), by a search that stops when
  // the last target is settled.
  std::vector<double> distances_to(uint32_t source, const std::vector<uint32_t>& targets) {
    std::vector<uint8_t>& want = scratch_mask_;
    want.assign(n_, 0);
    uint32_t left = 0;
    for (uint32_t t : targets)
      if (!want[t]) {
        want[t] = 1;
        ++left;
      }
    search_.run(source, nullptr, kInfiniteDistance, [&](uint32_t v, double) {
      if (want[v]) {
        want[v] = 0;
        --left;
      }
      return left == 0;
    });
    std::vector<double> d;
    for (uint32_t t : targets) d.push_back(search_.distance(t));
    return d;
  }

  // Eq. 5.2: the segment ratio of the point closest to z on the line v1 v2, clamped to the segment.
  double segment_ratio(const Vec3& z, const Vec3& v1, const Vec3& v2) const {
    const double len2 = (v2 - v1).squaredNorm();
    if (!(len2 > 0.0)) return 0.0;
    return std::clamp((z - v1).dot(v2 - v1) / len2, 0.0, 1.0);
  }

  // Eq. 5.3 (reading: the geodesic distance interpolated at the foot point k), with the source
  // cap for a parent that is an LSD source.
  double geodesic_limit(double g1, double g2, bool src1, bool src2, double mu) const {
    if (src1) g1 *= options_.source_parent_fraction;
    if (src2) g2 *= options_.source_parent_fraction;
    return g1 + mu * (g2 - g1);  // l = g_v(v1, z) + mu (g_v(v2, z) - g_v(v1, z))
  }

  uint32_t add_region(RegionKind kind, std::vector<uint32_t> vertices, uint32_t tip, Anchor a0, Anchor a1) {
    const uint32_t r = static_cast<uint32_t>(result_.regions.size());
    BoundedRegion region;
    region.kind = kind;
    region.tip = tip;
    for (uint32_t v : vertices) {
      region_of_[v] = r;
      free_[v] = 0;
      region.area += areas_[v];
    }
    remaining_ -= static_cast<uint32_t>(vertices.size());
    free_area_ -= region.area;
    // Eq. 5.5 / 5.8: the ring is the region's vertices with a neighbour outside every region so far.
    const auto& off = search_.offsets();
    const auto& tgt = mesh_.adjacency_targets();
    for (uint32_t v : vertices)
      for (uint32_t k = off[v]; k < off[v + 1]; ++k)
        if (free_[tgt[k]]) {
          region.ring.push_back(v);
          break;
        }
    std::sort(vertices.begin(), vertices.end());
    std::sort(region.ring.begin(), region.ring.end());
    region.vertices = std::move(vertices);
    result_.regions.push_back(std::move(region));
    anchors_.push_back({a0, a1});
    return r;
  }

  // Eq. 5.6 (reading: the mean over t in PR of the angle between the normals at z and at t).
  double average_normal_angle_deg(uint32_t z, const std::vector<uint32_t>& region) const {
    double sum = 0.0;
    const Vec3& nz = normals_[z];
    for (uint32_t t : region) sum += std::atan2(nz.cross(normals_[t]).norm(), nz.dot(normals_[t]));
    return region.empty() ? 0.0 : sum / static_cast<double>(region.size()) * 180.0 / kPi;
  }

  void extract_protrusion(const Cluster& c) {
    const Extremum& m = extrema_[c.a];
    const Extremum& fm = extrema_[c.b];
    Anchor p1{m.tree, parent_of(m)}, p2{fm.tree, parent_of(fm)};
    if (c.a == c.b) p2 = p1;
    if (p1.node == kInvalidIndex) p1 = p2;
    if (p2.node == kInvalidIndex) p2 = p1;
    if (p1.node == kInvalidIndex) return;  // two sources: nothing bounds the region
    const uint32_t v1 = vertex_of(p1), v2 = vertex_of(p2);
    // z = argmax over x on path(m, f(m)) of g_v(x, v1) + g_v(x, v2), with g_v(x, v_i) read as
    // d_i(x) - d_i(v_i) on the LSD field of v_i's tree (v_i lies between that tree's source and x).
    const std::vector<double>& d1 = result_.diagrams[p1.tree].distance;
    const std::vector<double>& d2 = result_.diagrams[p2.tree].distance;
    size_t best = 0;
    for (size_t i = 1; i < c.path.size(); ++i)
      if (d1[c.path[i]] + d2[c.path[i]] > d1[c.path[best]] + d2[c.path[best]]) best = i;
    const uint32_t z = c.path[best];
    if (!free_[z]) return;                                    // another cluster's region already holds this tip
    const std::vector<double> g = distances_to(z, {v1, v2});  // exact g_v(v1, z), g_v(v2, z)
    if (!std::isfinite(g[0]) || !std::isfinite(g[1])) return;
    const double mu = segment_ratio(mesh_.position(Vertex(z)), mesh_.position(Vertex(v1)), mesh_.position(Vertex(v2)));
    const double l = geodesic_limit(g[0], g[1], is_source(p1), is_source(p2), mu);
    // Eq. 5.4: PR = {t not yet in a region : g_v(t, z) <= l}, grown inside the free vertices.
    search_.run(z, free_.data(), l, never_stop);
    std::vector<uint32_t> pr = search_.settled();
    if (pr.size() >= remaining_) return;                                                 // would leave no body
    if (average_normal_angle_deg(z, pr) <= options_.normal_angle_threshold_deg) return;  // Eq. 5.6
    add_region(RegionKind::kProtrusion, std::move(pr), z, {m.tree, m.node}, {fm.tree, fm.node});
  }

  // G_vs(R) = integral over p in S of g_vs(p, R) (reading: S the whole component, lumped vertex
  // areas, so values taken at different times stay comparable in the heap).
  double ring_integral(const std::vector<uint32_t>& ring) { return search_.weighted_distance_sum(ring, areas_); }

  // P'(m): the nearest proper ancestor of the anchor's node whose vertex is in no region yet.
  Anchor free_ancestor(const Anchor& a) const {
    if (a.node == kInvalidIndex) return a;
    uint32_t p = node(a.tree, a.node).parent;
    while (p != kInvalidIndex && !free_[node(a.tree, p).vertex]) p = node(a.tree, p).parent;
    return {a.tree, p};
  }

  // The 11-step pseudocode of Sec. 5.2.2.3: rings in a heap by G_vs, outermost (largest) first.
  void extract_segments() {
    using Entry = std::pair<double, uint32_t>;
    auto lower = [](const Entry& x, const Entry& y) {
      return x.first < y.first || (x.first == y.first && x.second > y.second);
    };
    std::priority_queue<Entry, std::vector<Entry>, decltype(lower)> heap(lower);
    for (uint32_t r = 0; r < result_.regions.size(); ++r)  // step 1
      if (!result_.regions[r].ring.empty()) heap.emplace(ring_integral(result_.regions[r].ring), r);
    while (!heap.empty()) {                  // step 10; step 11 (the final region) is finish()
      const uint32_t r = heap.top().second;  // step 2
      heap.pop();
      Anchor p1 = free_ancestor(anchors_[r][0]), p2 = free_ancestor(anchors_[r][1]);  // steps 3-4
      if (p1.node == kInvalidIndex) p1 = p2;
      if (p2.node == kInvalidIndex) p2 = p1;
      if (p1.node == kInvalidIndex) continue;  // step 5
      const std::vector<uint32_t> ring = result_.regions[r].ring;
      const uint32_t v1 = vertex_of(p1), v2 = vertex_of(p2);
      Vec3 centre = Vec3::Zero();
      for (uint32_t v : ring) centre += mesh_.position(Vertex(v));
      centre /= static_cast<double>(ring.size());
      const double mu = segment_ratio(centre, mesh_.position(Vertex(v1)), mesh_.position(Vertex(v2)));
      // Eq. 5.7: SR = {t not yet in a region : g_vs(t, R) <= l}, with l from Eq. 5.3 on g_vs.
      double l = kInfiniteDistance;
      bool have_l = false;
      search_.run(ring, free_.data(), kInfiniteDistance, [&](uint32_t, double d) {
        if (!have_l && std::isfinite(search_.distance(v1)) && std::isfinite(search_.distance(v2)) &&
            d >= std::max(search_.distance(v1), search_.distance(v2))) {
          have_l = true;
          l = geodesic_limit(search_.distance(v1), search_.distance(v2), is_source(p1), is_source(p2), mu);
        }
        return have_l && d > l;
      });
      if (!have_l) {  // one of v1', v2' is cut off from the ring by earlier regions
        const double d1 = search_.distance(v1), d2 = search_.distance(v2);
        if (std::isfinite(d1))
          l = geodesic_limit(d1, d1, is_source(p1), is_source(p1), 0.0);
        else if (std::isfinite(d2))
          l = geodesic_limit(d2, d2, is_source(p2), is_source(p2), 0.0);
        else
          continue;
      }
      std::vector<uint32_t> sr;
      for (uint32_t v : search_.settled())
        if (free_[v] && search_.distance(v) <= l) sr.push_back(v);
      double sr_area = 0.0;
      for (uint32_t v : sr) sr_area += areas_[v];
      // Keep a final region ("e.g., the body of a human model"), not a crumb the last SR left over.
      if (sr.empty() || sr.size() >= remaining_ || free_area_ - sr_area < options_.min_final_fraction * component_area_)
        continue;
      const uint32_t s = add_region(RegionKind::kSegment, std::move(sr), kInvalidIndex, p1, p2);  // steps 6-8
      result_.regions[r].parent = s;
      if (!result_.regions[s].ring.empty()) heap.emplace(ring_integral(result_.regions[s].ring), s);  // step 9
    }
  }

  // Step 11: the final region takes every vertex left (other components included).
  void finish() {
    std::vector<uint32_t> rest;
    for (uint32_t v = 0; v < n_; ++v)
      if (region_of_[v] == kInvalidIndex) rest.push_back(v);
    for (uint32_t v : rest) free_[v] = 0;
    const uint32_t f = add_region(RegionKind::kFinal, std::move(rest), kInvalidIndex, {}, {});
    result_.regions[f].ring.clear();
    for (uint32_t r = 0; r < result_.regions.size(); ++r)
      if (result_.regions[r].parent != kInvalidIndex) result_.regions[result_.regions[r].parent].children.push_back(r);
    result_.region_of_vertex = std::move(region_of_);
  }

  const SurfaceMesh& mesh_;
  const BdlaOptions& options_;
  const uint32_t n_;
  BallSearch search_;
  BdlaResult result_;
  uint32_t start_ = 0;
  uint32_t remaining_ = 0;  // free vertices of the analysed component
  double free_area_ = 0.0;  // and their area
  double component_area_ = 0.0;
  std::vector<uint8_t> free_;
  std::vector<uint8_t> scratch_mask_;
  std::vector<Extremum> extrema_;
  std::vector<Cluster> clusters_;
  std::vector<double> areas_;
  std::vector<Vec3> normals_;
  std::vector<uint32_t> region_of_;
  std::vector<std::array<Anchor, 2>> anchors_;
  std::unique_ptr<HeatMethodSolver> heat_;  // only with options_.heat_method_lsd
};

}  // namespace

void check_bdla_options(const BdlaOptions& o, const char* prefix) {
  const std::string p = prefix;
  if (o.seed_count < kMinBdlaSeeds || o.seed_count > kMaxBdlaSeeds)
    fail(ErrorCode::kInvalidArgument,
         p + "seed_count must be in [" + std::to_string(kMinBdlaSeeds) + ", " + std::to_string(kMaxBdlaSeeds) + "]");
  // The average angle between normals is in [0, 180]; a threshold outside would keep all or none.
  if (!(o.normal_angle_threshold_deg >= 0.0 && o.normal_angle_threshold_deg <= 180.0))
    fail(ErrorCode::kInvalidArgument, p + "normal_angle_threshold_deg must be in [0, 180]");
  if (!(o.min_final_fraction >= 0.0 && o.min_final_fraction <= 1.0))
    fail(ErrorCode::kInvalidArgument, p + "min_final_fraction must be in [0, 1]");
  if (!(o.source_parent_fraction >= 0.0 && o.source_parent_fraction <= 1.0))
    fail(ErrorCode::kInvalidArgument, p + "source_parent_fraction must be in [0, 1]");
  if (o.lsd.distance_field)
    fail(ErrorCode::kInvalidArgument, p + "lsd.distance_field must not be set (each seed has its own field)");
}

BdlaResult bidirectional_lsd_analysis(const SurfaceMesh& mesh, const BdlaOptions& options) {
  check_bdla_options(options);
  if (mesh.n_vertices() == 0) fail(ErrorCode::kEmptyMesh, "bidirectional analysis: mesh has no vertices");
  Analysis analysis(mesh, options);
  return analysis.run();
}

}  // namespace topomatch
