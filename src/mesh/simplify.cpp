#include "mesh/simplify.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>

namespace topomatch {
namespace {

constexpr uint32_t kNone = kInvalidIndex;

// The 3x3 system of a merged quadric counts as well conditioned when det(A) exceeds this fraction of
// (trace(A) / 3)^3, the determinant its eigenvalues would have if they were equal; about where the
// smallest eigenvalue falls below 1e-4 of the others (a nearly flat or cylindrical neighbourhood).
constexpr double kWellConditioned = 1e-5;
// An optimum farther than this many edge lengths from the edge is not used (the edge's best point is).
constexpr double kNearEdge = 0.5;
// A face after a collapse must keep twice its area above this fraction of its longest edge squared
// (0.866 for an equilateral triangle): no face becomes degenerate.
constexpr double kMinFaceShape = 1e-3;
// A face's normal may turn by less than 90 degrees in one collapse (cosine above this).
constexpr double kMinNormalCosine = 0.0;
// The queue orders collapses by Q(p) + kLengthWeight w |e|^2: among collapses of about equal error
// (below some 3% of the edge's length) the shorter edge goes first, so that the proxy's triangles
// stay near isotropic, which the cotangent Laplacian, and so the heat kernel, needs.
constexpr double kLengthWeight = 1e-3;
// Boundary constraint planes weigh this much per squared edge length (face planes weigh their area).
constexpr double kBoundaryWeight = 2.0;
// How often the check callback runs, in queue entries taken.
constexpr uint32_t kCheckInterval = 4096;
// Passes over every live edge at most (a pass after the first has found nothing on the real meshes
// tested; the bound keeps the time O(n log n) whatever the mesh).
constexpr int kMaxPasses = 4;

// Q(x) = x^T A x + 2 b^T x + c for positions x relative to the mesh's centre (Garland & Heckbert,
// Sec. 5: the sum of w (n.x + d)^2 over the planes n.x + d = 0 it was built from), and w the face
// area those planes carry.
struct Quadric {
  double a00 = 0, a01 = 0, a02 = 0, a11 = 0, a12 = 0, a22 = 0;
  double b0 = 0, b1 = 0, b2 = 0, c = 0, w = 0;

  void add_plane(const Vec3& n, double d, double weight) {
    a00 += weight * n.x() * n.x();
    a01 += weight * n.x() * n.y();
    a02 += weight * n.x() * n.z();
    a11 += weight * n.y() * n.y();
    a12 += weight * n.y() * n.z();
    a22 += weight * n.z() * n.z();
    b0 += weight * n.x() * d;
    b1 += weight * n.y() * d;
    b2 += weight * n.z() * d;
    c += weight * d * d;
  }
  Quadric& operator+=(const Quadric& q) {
    a00 += q.a00, a01 += q.a01, a02 += q.a02, a11 += q.a11, a12 += q.a12, a22 += q.a22;
    b0 += q.b0, b1 += q.b1, b2 += q.b2, c += q.c, w += q.w;
    return *this;
  }
  Vec3 times(const Vec3& x) const {  // A x
    return Vec3(a00 * x.x() + a01 * x.y() + a02 * x.z(), a01 * x.x() + a11 * x.y() + a12 * x.z(),
                a02 * x.x() + a12 * x.y() + a22 * x.z());
  }
  double eval(const Vec3& x) const {
    const double q = x.dot(times(x)) + 2 * (b0 * x.x() + b1 * x.y() + b2 * x.z()) + c;
    return q > 0 ? q : 0;  // a sum of squares; rounding may take it just below 0
  }
  // The minimiser -A^-1 b by cofactors, or false when A is not well conditioned.
  bool optimum(Vec3& x) const {
    const double c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22, c02 = a01 * a12 - a02 * a11;
    const double det = a00 * c00 + a01 * c01 + a02 * c02;
    const double mean = (a00 + a11 + a22) / 3;
    if (!(mean > 0) || !(det > kWellConditioned * mean * mean * mean)) return false;
    const double c11 = a00 * a22 - a02 * a02, c12 = a01 * a02 - a00 * a12, c22 = a00 * a11 - a01 * a01;
    x = Vec3(c00 * b0 + c01 * b1 + c02 * b2, c01 * b0 + c11 * b1 + c12 * b2, c02 * b0 + c12 * b1 + c22 * b2) / -det;
    return std::isfinite(x.x()) && std::isfinite(x.y()) && std::isfinite(x.z());
  }
};

// A candidate collapse: halfedge h from the vertex that goes to the vertex that stays, which moves to p.
struct Plan {
  uint32_t h = kNone;
  Vec3 p = Vec3::Zero();
  double cost = 0;      // Q(p) of the merged quadric
  double w = 0;         // its face area
  double priority = 0;  // the queue's order: cost + kLengthWeight w |e|^2
};

// A radix heap (Ahuja, Mehlhorn, Orlin & Tarjan 1990) of 32-bit keys with a 32-bit value each:
// bucket i > 0 holds the keys whose highest bit differing from the last key taken is bit i - 1, so
// a push is an append and a key moves only to lower buckets, in sequential passes (a binary heap
// of a million entries misses the cache at every level of every pop). Equal keys come out last
// pushed first; a key pushed below the last one taken (a collapse that became cheaper) is due at once.
class RadixHeap {
 public:
  bool empty() const { return size_ == 0; }
  void clear() {
    for (auto& b : buckets_) b.clear();
    size_ = 0;
    last_ = 0;
    nonempty_ = 0;
  }
  void push(uint32_t key, uint32_t value) {
    const unsigned b = key <= last_ ? 0 : bucket(key);
    buckets_[b].push_back(static_cast<uint64_t>(key) << 32 | value);
    nonempty_ |= 1ull << b;
    ++size_;
  }
  // (key << 32 | value) of a smallest key.
  uint64_t pop() {
    if (buckets_[0].empty()) {
      const unsigned i = static_cast<unsigned>(__builtin_ctzll(nonempty_));
      std::vector<uint64_t>& from = buckets_[i];
      uint64_t least = from[0];
      for (uint64_t x : from) least = std::min(least, x);
      last_ = static_cast<uint32_t>(least >> 32);
      for (uint64_t x : from) {
        const unsigned b = bucket(static_cast<uint32_t>(x >> 32));
        buckets_[b].push_back(x);
        nonempty_ |= 1ull << b;
      }
      from.clear();
      nonempty_ &= ~(1ull << i);
    }
    const uint64_t x = buckets_[0].back();
    buckets_[0].pop_back();
    if (buckets_[0].empty()) nonempty_ &= ~1ull;
    --size_;
    return x;
  }

 private:
  unsigned bucket(uint32_t key) const {
    return key == last_ ? 0 : 32 - static_cast<unsigned>(__builtin_clz(key ^ last_));
  }
  std::vector<uint64_t> buckets_[33];
  uint64_t nonempty_ = 0;  // bit i: bucket i holds a key
  uint32_t last_ = 0;
  size_t size_ = 0;
};

// A mutable copy of the half-edge structure with pmp's collapse (SurfaceMesh::collapse,
// remove_edge_helper, remove_loop_helper), plus the quadrics and the queue. The collapses come in
// cost order, so at random places: the records are packed so that a visit costs few cache lines.
class Simplifier {
 public:
  Simplifier(const SurfaceMesh& mesh, const SimplifyOptions& options, const Vec3& centre, double diagonal)
      : in_(mesh), options_(options), centre_(centre), diagonal_(diagonal) {
    key_scale_ = diagonal > 0 ? 1 / (diagonal * diagonal * diagonal * diagonal) : 1;
    const uint32_t nv = mesh.n_vertices(), nh = mesh.n_halfedges(), nf = mesh.n_faces();
    he_.resize(nh);
    for (uint32_t h = 0; h < nh; ++h)
      he_[h] = {mesh.to_vertex(Halfedge(h)).idx, mesh.next(Halfedge(h)).idx, mesh.prev(Halfedge(h)).idx,
                mesh.face(Halfedge(h)).idx};
    vx_.resize(nv);
    for (uint32_t v = 0; v < nv; ++v) {
      vx_[v].pos = mesh.position(Vertex(v));
      vx_[v].out = mesh.halfedge(Vertex(v)).idx;
      vx_[v].border = mesh.is_boundary(Vertex(v)) && !mesh.is_isolated(Vertex(v));
    }
    edge_.assign(nh / 2, 0);

    // Per-vertex quadrics: each face's plane weighted by its area, and along each boundary edge the
    // plane through the edge perpendicular to its face (Garland & Heckbert, Sec. 6.1).
    for (uint32_t f = 0; f < nf; ++f) {
      const auto& t = mesh.triangles()[f];
      const Vec3 a = vx_[t[0]].pos - centre_, b = vx_[t[1]].pos - centre_, c = vx_[t[2]].pos - centre_;
      const Vec3 n = (b - a).cross(c - a);
      const double len = n.norm();
      if (!(len > 0)) continue;
      const Vec3 u = n / len;
      Quadric q;
      q.add_plane(u, -u.dot(a), 0.5 * len);
      q.w = 0.5 * len;
      for (int i = 0; i < 3; ++i) vx_[t[i]].q += q;
    }
    for (uint32_t h = 0; h < nh; ++h) {
      if (he_[h].face != kNone || he_[h ^ 1u].face == kNone) continue;
      const auto& t = mesh.triangles()[he_[h ^ 1u].face];
      const Vec3 fn = (vx_[t[1]].pos - vx_[t[0]].pos).cross(vx_[t[2]].pos - vx_[t[0]].pos);
      const uint32_t va = from(h), vb = he_[h].to;
      const Vec3 a = vx_[va].pos - centre_, e = vx_[vb].pos - vx_[va].pos;
      const Vec3 n = e.cross(fn);
      const double len = n.norm();
      if (!(len > 0)) continue;
      const Vec3 u = n / len;
      Quadric q;
      q.add_plane(u, -u.dot(a), kBoundaryWeight * e.squaredNorm());
      vx_[va].q += q;
      vx_[vb].q += q;
    }
  }

  void run() {
    if (options_.check) options_.check();
    uint32_t alive = in_.n_vertices();
    const uint32_t target = options_.target_vertices;
    const double limit = options_.max_error * diagonal_;
    uint32_t taken = 0;
    // A refused collapse leaves the queue; it comes back when an endpoint's neighbourhood changes, or
    // in the next pass, which starts over from every live edge while the last one made progress.
    bool progress = true;
    for (int pass = 0; pass < kMaxPasses && alive > target && progress; ++pass) {
      fill_queue();
      progress = false;
      while (alive > target && !heap_.empty()) {
        const uint64_t top = heap_.pop();
        const uint32_t e = static_cast<uint32_t>(top), key = static_cast<uint32_t>(top >> 32);
        uint32_t& slot = edge_[e];
        if (slot == kDead) continue;
        if (++taken % kCheckInterval == 0 && options_.check) options_.check();
        // Lazy invalidation: an entry whose edge's priority has grown since (merged quadrics only
        // grow) goes back in at the new one; an edge has one entry at a time.
        if (key < (slot & kKey)) {
          heap_.push(slot & kKey, e);
          continue;
        }
        slot &= kKey;
        const Plan plan = plan_collapse(e);
        const double error = plan.w > 0 ? std::sqrt(plan.cost / plan.w) : 0;
        if (limit > 0 && error > limit) continue;
        if (!collapse_allowed(plan)) continue;
        max_error_ = std::max(max_error_, error);
        collapse(plan);
        --alive;
        progress = true;
      }
    }
  }

  SimplifyResult result() {
    SimplifyResult r;
    const uint32_t nv = in_.n_vertices();
    std::vector<uint32_t> index(nv, kNone);
    std::vector<Vec3> positions;
    for (uint32_t v = 0; v < nv; ++v) {
      if (vx_[v].parent != kNone) continue;
      index[v] = static_cast<uint32_t>(positions.size());
      positions.push_back(vx_[v].pos);
      // The merged vertex nearest to where v stands starts as v itself (exact when it has not moved).
      r.original_vertex.push_back(v);
    }
    // Each original vertex's proxy vertex: the end of its chain of merges, with path halving.
    std::vector<double> nearest(positions.size());
    for (uint32_t i = 0; i < positions.size(); ++i)
      nearest[i] = (in_.position(Vertex(r.original_vertex[i])) - positions[i]).squaredNorm();
    r.proxy_vertex.resize(nv);
    for (uint32_t u = 0; u < nv; ++u) {
      uint32_t v = u;
      while (vx_[v].parent != kNone) {
        const uint32_t up = vx_[v].parent;
        if (vx_[up].parent != kNone) vx_[v].parent = vx_[up].parent;
        v = up;
      }
      const uint32_t i = index[v];
      r.proxy_vertex[u] = i;
      const double d = (in_.position(Vertex(u)) - positions[i]).squaredNorm();
      if (d < nearest[i]) nearest[i] = d, r.original_vertex[i] = u;
    }
    std::vector<std::array<uint32_t, 3>> triangles;
    // A face lives while a live edge borders it; its triangle starts at its first such halfedge.
    std::vector<uint32_t> face_halfedge(in_.n_faces(), kNone);
    for (uint32_t h = 0; h < he_.size(); ++h) {
      const uint32_t f = he_[h].face;
      if (edge_[h >> 1] != kDead && f != kNone && face_halfedge[f] == kNone) face_halfedge[f] = h;
    }
    for (uint32_t f = 0; f < face_halfedge.size(); ++f) {
      const uint32_t h = face_halfedge[f];
      if (h == kNone) continue;
      triangles.push_back({index[from(h)], index[he_[h].to], index[he_[he_[h].next].to]});
    }
    try {
      r.mesh = SurfaceMesh::from_triangles(std::move(positions), triangles);
    } catch (const Error& e) {
      fail(ErrorCode::kInternal, std::string("simplify_mesh built an invalid mesh: ") + e.what());
    }
    r.collapses = collapses_;
    r.max_error = diagonal_ > 0 ? max_error_ / diagonal_ : 0;
    return r;
  }

 private:
  struct HalfedgeRecord {
    uint32_t to, next, prev, face;
  };
  // What a visit to a neighbour reads (position, fan) first, in one cache line; the quadric after.
  struct alignas(64) VertexRecord {
    Vec3 pos = Vec3::Zero();
    uint32_t out = kNone;     // an outgoing halfedge (the fan is circled from it)
    uint32_t parent = kNone;  // the vertex it was merged into; kNone while alive
    bool border = false;
    Quadric q;
  };
  // An edge's slot: the key of its current cost (key_of, a float's bits, sign clear) and kQueued
  // while it has an entry in the queue, or kDead.
  static constexpr uint32_t kQueued = 0x80000000u, kKey = 0x7fffffffu, kDead = 0xffffffffu;

  uint32_t from(uint32_t h) const { return he_[h ^ 1u].to; }
  bool boundary_halfedge(uint32_t h) const { return he_[h].face == kNone; }
  uint32_t ccw(uint32_t h) const { return he_[h].prev ^ 1u; }  // next outgoing halfedge around from(h)
  void link(uint32_t h, uint32_t n) {
    he_[h].next = n;
    he_[n].prev = h;
  }
  template <class Fn>
  void for_each_outgoing(uint32_t v, Fn&& fn) const {
    const uint32_t start = vx_[v].out;
    uint32_t h = start;
    do {
      fn(h);
      h = ccw(h);
    } while (h != start);
  }

  // The queue key: the priority over diagonal^4 as a float (so that any mesh's scale fits), whose
  // bits order like the value (which is >= 0), rounded down to 7 bits of mantissa: priorities within
  // 1% tie (and come out last pushed first), and a key moves through at most 15 radix buckets.
  uint32_t key_of(const Plan& plan) const {
    const float key = static_cast<float>(plan.priority * key_scale_);
    uint32_t bits;
    std::memcpy(&bits, &key, sizeof bits);
    return bits & kKey & ~0xffffu;
  }

  void fill_queue() {
    heap_.clear();
    for (uint32_t e = 0; e < edge_.size(); ++e) {
      if (edge_[e] == kDead) continue;
      const uint32_t key = key_of(plan_collapse(e));
      edge_[e] = key | kQueued;
      heap_.push(key, e);
    }
  }

  // After v moved: the new costs of its edges, while their records are at hand; an edge out of the
  // queue (refused earlier) goes back in, a queued one keeps its entry until that comes up.
  void requeue_around(uint32_t v) {
    for_each_outgoing(v, [&](uint32_t h) {
      const uint32_t e = h >> 1;
      const uint32_t key = key_of(plan_collapse(e));
      if (!(edge_[e] & kQueued)) heap_.push(key, e);
      edge_[e] = key | kQueued;
    });
  }

  // Where edge e would collapse to and at what cost.
  Plan plan_collapse(uint32_t e) const {
    const uint32_t h = 2 * e, a = from(h), b = he_[h].to;
    const VertexRecord &va = vx_[a], &vb = vx_[b];
    Quadric q = va.q;
    q += vb.q;
    Plan plan;
    plan.w = q.w;
    const Vec3 pa = va.pos - centre_, pb = vb.pos - centre_;
    if (va.border || vb.border || !options_.optimal_placement) {
      // Onto the border vertex, or the cheaper endpoint: a border keeps its own vertices.
      const double ca = q.eval(pa), cb = q.eval(pb);
      const bool keep_a = va.border != vb.border ? va.border : ca < cb;
      plan.h = keep_a ? h ^ 1u : h;
      plan.p = keep_a ? va.pos : vb.pos;
      plan.cost = keep_a ? ca : cb;
      plan.priority = plan.cost + kLengthWeight * q.w * (pb - pa).squaredNorm();
      return plan;
    }
    const Vec3 d = pb - pa;
    Vec3 best;
    double cost = -1;
    // The quadric's own optimum, where it is well defined and near the edge.
    if (q.optimum(best)) {
      const double s = std::clamp((best - pa).dot(d) / d.squaredNorm(), 0.0, 1.0);
      if ((best - (pa + s * d)).squaredNorm() <= kNearEdge * kNearEdge * d.squaredNorm()) cost = q.eval(best);
    }
    if (cost < 0) {
      // Else the best point of the segment: Q(pa + t d) = Q(pa) + 2 t (A pa + b).d + t^2 d.A d.
      const Vec3 ad = q.times(d);
      const double curvature = d.dot(ad);
      const double slope = pa.dot(ad) + q.b0 * d.x() + q.b1 * d.y() + q.b2 * d.z();
      double t = 0.5;
      if (curvature > 1e-12 * (q.a00 + q.a11 + q.a22) * d.squaredNorm()) t = std::clamp(-slope / curvature, 0.0, 1.0);
      best = t == 0 ? pa : t == 1 ? pb : Vec3(pa + t * d);
      cost = q.eval(best);
    }
    const bool keep_a = (best - pa).squaredNorm() < (best - pb).squaredNorm();
    plan.h = keep_a ? h ^ 1u : h;
    // An endpoint keeps its position to the bit, so that the proxy reuses the input's.
    plan.p = best == pa ? va.pos : best == pb ? vb.pos : Vec3(best + centre_);
    plan.cost = cost;
    plan.priority = cost + kLengthWeight * q.w * d.squaredNorm();
    return plan;
  }

  // Face (x, a, b) with x moved to p: its normal turns by under 90 degrees and it keeps a shape.
  static bool face_stays(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& p) {
    const Vec3 before = (a - x).cross(b - x);
    const Vec3 after = (a - p).cross(b - p);
    const double longest = std::max({(a - p).squaredNorm(), (b - p).squaredNorm(), (a - b).squaredNorm()});
    const double area2 = after.squaredNorm();
    if (!(area2 > kMinFaceShape * kMinFaceShape * longest * longest)) return false;
    const double dot = before.dot(after);
    if (kMinNormalCosine == 0) return dot > 0;
    return dot > kMinNormalCosine * std::sqrt(before.squaredNorm() * area2);
  }

  bool collapse_allowed(const Plan& plan) {
    const uint32_t h = plan.h, o = h ^ 1u, v0 = from(h), v1 = he_[h].to;
    // The link condition, as pmp's is_collapse_ok: the triangles on either side must not have both
    // other edges on the border, the two opposite vertices must differ, an inner edge must not join
    // two border vertices, and the endpoints may share no neighbour but those two.
    uint32_t left = kNone, right = kNone;
    if (!boundary_halfedge(h)) {
      const uint32_t h1 = he_[h].next, h2 = he_[h1].next;
      left = he_[h1].to;
      if (boundary_halfedge(h1 ^ 1u) && boundary_halfedge(h2 ^ 1u)) return false;
    }
    if (!boundary_halfedge(o)) {
      const uint32_t o1 = he_[o].next, o2 = he_[o1].next;
      right = he_[o1].to;
      if (boundary_halfedge(o1 ^ 1u) && boundary_halfedge(o2 ^ 1u)) return false;
    }
    if (left == right) return false;
    const bool border0 = vx_[v0].border, border1 = vx_[v1].border;
    if (border0 && border1 && !boundary_halfedge(h) && !boundary_halfedge(o)) return false;
    // v0's neighbours in a list rather than marks on their records, which would dirty their lines.
    ring_.clear();
    for_each_outgoing(v0, [&](uint32_t g) { ring_.push_back(he_[g].to); });
    const uint32_t valence0 = static_cast<uint32_t>(ring_.size());
    uint32_t valence1 = 0;
    bool shared = false;
    for_each_outgoing(v1, [&](uint32_t g) {
      const uint32_t w = he_[g].to;
      if (w != left && w != right && std::find(ring_.begin(), ring_.end(), w) != ring_.end()) shared = true;
      ++valence1;
    });
    if (shared) return false;
    // Two inner endpoints of valence 3 whose links share only the two opposite vertices make a
    // tetrahedron (the edge's link is then a proper part of both links' intersection, which also
    // holds the edge between them): it would flatten to a doubled triangle.
    if (!border0 && !border1 && valence0 == 3 && valence1 == 3) return false;
    // No face around either endpoint folds over or degenerates. The face of outgoing g is
    // (v, to(g), to(ccw(g))), so a fan is read without its rim.
    const uint32_t f_left = he_[h].face, f_right = he_[o].face;
    bool ok = true;
    const auto check_fan = [&](uint32_t v) {
      const Vec3& x = vx_[v].pos;
      const uint32_t start = vx_[v].out;
      uint32_t g = start;
      do {
        const uint32_t next = ccw(g), f = he_[g].face;
        if (f != kNone && f != f_left && f != f_right &&
            !face_stays(x, vx_[he_[g].to].pos, vx_[he_[next].to].pos, plan.p)) {
          ok = false;
          return;
        }
        g = next;
      } while (g != start);
    };
    if (plan.p != vx_[v0].pos) check_fan(v0);
    if (ok && plan.p != vx_[v1].pos) check_fan(v1);
    return ok;
  }

  // pmp's remove_edge_helper: from(h) merges into to(h); the faces on either side become 2-gons.
  void remove_edge(uint32_t h) {
    const uint32_t o = h ^ 1u, hn = he_[h].next, hp = he_[h].prev, on = he_[o].next, op = he_[o].prev;
    const uint32_t vh = he_[h].to, vo = he_[o].to;
    for_each_outgoing(vo, [&](uint32_t g) { he_[g ^ 1u].to = vh; });
    link(hp, hn);
    link(op, on);
    if (vx_[vh].out == o) vx_[vh].out = hn;
    vx_[vo].out = kNone;
    vx_[vo].parent = vh;
    edge_[h >> 1] = kDead;
  }

  // pmp's remove_loop_helper: the 2-gon h, next(h) goes; next(h) takes the place of opposite(h).
  void remove_loop(uint32_t h0) {
    const uint32_t h1 = he_[h0].next, o0 = h0 ^ 1u, o1 = h1 ^ 1u;
    const uint32_t v0 = he_[h0].to, v1 = he_[h1].to, fo = he_[o0].face;
    link(h1, he_[o0].next);
    link(he_[o0].prev, h1);
    he_[h1].face = fo;
    vx_[v0].out = h1;
    vx_[v1].out = o1;
    edge_[h0 >> 1] = kDead;
  }

  void collapse(const Plan& plan) {
    const uint32_t h0 = plan.h, h1 = he_[h0].prev, o0 = h0 ^ 1u, o1 = he_[o0].next;
    const uint32_t v0 = from(h0), v1 = he_[h0].to;
    vx_[v1].q += vx_[v0].q;
    vx_[v1].pos = plan.p;
    vx_[v1].border = vx_[v1].border || vx_[v0].border;
    remove_edge(h0);
    if (he_[he_[h1].next].next == h1) remove_loop(h1);
    if (he_[he_[o1].next].next == o1) remove_loop(o1);
    ++collapses_;
    requeue_around(v1);
  }

  const SurfaceMesh& in_;
  const SimplifyOptions& options_;
  Vec3 centre_;
  double diagonal_;
  double key_scale_;
  std::vector<HalfedgeRecord> he_;
  std::vector<VertexRecord> vx_;
  std::vector<uint32_t> edge_;
  std::vector<uint32_t> ring_;  // scratch: a vertex's neighbours
  RadixHeap heap_;
  uint32_t collapses_ = 0;
  double max_error_ = 0;
};

}  // namespace

SimplifyResult simplify_mesh(const SurfaceMesh& mesh, const SimplifyOptions& options) {
  if (options.target_vertices < 4)
    fail(ErrorCode::kInvalidArgument,
         "simplify: target_vertices " + std::to_string(options.target_vertices) + " is below 4 (a tetrahedron)");
  if (!std::isfinite(options.max_error) || options.max_error < 0)
    fail(ErrorCode::kInvalidArgument, "simplify: max_error must be finite and >= 0");
  if (mesh.n_faces() == 0) fail(ErrorCode::kEmptyMesh, "simplify: the mesh has no faces");
  Vec3 lo = mesh.position(Vertex(0)), hi = lo;
  for (const Vec3& p : mesh.positions()) {
    if (!p.allFinite()) fail(ErrorCode::kNonFinite, "simplify: a vertex position is not finite");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (mesh.n_vertices() <= options.target_vertices) {
    SimplifyResult r;
    r.mesh = mesh;
    r.original_vertex.resize(mesh.n_vertices());
    for (uint32_t v = 0; v < mesh.n_vertices(); ++v) r.original_vertex[v] = v;
    r.proxy_vertex = r.original_vertex;
    return r;
  }
  Simplifier s(mesh, options, 0.5 * (lo + hi), (hi - lo).norm());
  s.run();
  return s.result();
}

}  // namespace topomatch
