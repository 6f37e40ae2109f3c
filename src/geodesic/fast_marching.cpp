#include "geodesic/fast_marching.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace topomatch {
namespace {

// Unfolding an obtuse corner walks through this many triangles at most (Kimmel-Sethian Sec. 4
// bound it by the angle; a very flat corner has a narrow acute sector and a long walk). Beyond it
// the corner keeps its own (causality-checked) obtuse update.
constexpr int kMaxUnfoldSteps = 24;
// A corner whose sin^2 is below this (angle under ~1e-5 rad or over pi - 1e-5) has an
// ill-conditioned Gram matrix; its vertex is updated along the edges only.
constexpr double kMinSinSquared = 1e-10;

double cross2(const double u[2], const double w[2]) {
  return u[0] * w[1] - u[1] * w[0];
}

}  // namespace

void FastMarchingSolver::add_stencil(uint32_t target, uint32_t a, uint32_t b, const double A[2], const double B[2],
                                     bool virtual_a, bool virtual_b) {
  const double aa = A[0] * A[0] + A[1] * A[1];
  const double bb = B[0] * B[0] + B[1] * B[1];
  const double ab = A[0] * B[0] + A[1] * B[1];
  const double det = aa * bb - ab * ab;
  if (!(det > kMinSinSquared * aa * bb) || !std::isfinite(det) || !(cross2(A, B) > 0.0)) {
    ++degenerate_corners_;
    return;
  }
  Stencil s;
  s.target = target;
  s.a = a;
  s.b = b;
  s.virtual_a = virtual_a ? 1 : 0;
  s.virtual_b = virtual_b ? 1 : 0;
  s.length_a = std::sqrt(aa);
  s.bx = ab / s.length_a;  // B in the frame that puts A on the x axis
  s.by = cross2(A, B) / s.length_a;
  s.length_b = std::sqrt(bb);
  s.length_ab = std::hypot(s.bx - s.length_a, s.by);
  stencils_.push_back(s);
}

// The corner of face(h) opposite its edge h = a -> b, target v. In the triangle's plane v is the
// origin, A = (|va|, 0) and B lies counter-clockwise of A (the face is counter-clockwise).
void FastMarchingSolver::add_corner(const SurfaceMesh& mesh, Halfedge h) {
  const uint32_t a = mesh.from_vertex(h).idx, b = mesh.to_vertex(h).idx;
  const uint32_t v = mesh.to_vertex(mesh.next(h)).idx;
  const Vec3& pv = mesh.position(Vertex(v));
  const Vec3 u = mesh.position(Vertex(a)) - pv, w = mesh.position(Vertex(b)) - pv;
  const double lu = u.norm();
  if (!(lu > 0.0) || !(w.norm() > 0.0) || a == b || v == a || v == b) {
    ++degenerate_corners_;
    return;
  }
  // Angles from the 3D dot and cross products, which stay accurate for needles and caps where
  // the law of cosines loses all digits.
  const double A[2] = {lu, 0.0};
  const double B[2] = {u.dot(w) / lu, u.cross(w).norm() / lu};
  if (!(B[0] < 0.0)) {
    add_stencil(v, a, b, A, B, false, false);
    return;
  }
  ++obtuse_corners_;
  // Sec. 4: the acute sector of the obtuse corner lies between R1 (B turned by -90 degrees) and R2
  // (A turned by +90 degrees). Unfold the triangles across the far edge into this plane until a
  // vertex c lands inside it; the virtual edge v-c splits the corner into two acute updates.
  const double R1[2] = {B[1], -B[0]}, R2[2] = {-A[1], A[0]};
  double Pa[2] = {A[0], A[1]}, Pb[2] = {B[0], B[1]};
  uint32_t ia = a, ib = b;
  Halfedge g = SurfaceMesh::opposite(h);  // runs ib -> ia into the next triangle
  for (int step = 0; step < kMaxUnfoldSteps; ++step) {
    if (mesh.is_boundary(g)) break;
    const uint32_t c = mesh.to_vertex(mesh.next(g)).idx;
    if (c == v || c == a || c == b) break;  // the strip closed on itself (tiny closed mesh)
    // c in the plane: along the edge from a, and across it away from v.
    const Vec3& pa = mesh.position(Vertex(ia));
    const Vec3 e3 = mesh.position(Vertex(ib)) - pa, c3 = mesh.position(Vertex(c)) - pa;
    const double e3_len = e3.norm();
    const double ex = Pb[0] - Pa[0], ey = Pb[1] - Pa[1];
    const double e2_len = std::hypot(ex, ey);
    if (!(e3_len > 0.0) || !(e2_len > 0.0)) break;
    const double along = c3.dot(e3) / e3_len, across = c3.cross(e3).norm() / e3_len;
    const double e[2] = {ex / e2_len, ey / e2_len};
    double n[2] = {e[1], -e[0]};  // right of a -> b, which is away from the origin
    if (n[0] * Pa[0] + n[1] * Pa[1] < 0.0) {
      n[0] = -n[0];
      n[1] = -n[1];
    }
    const double C[2] = {Pa[0] + along * e[0] + across * n[0], Pa[1] + along * e[1] + across * n[1]};
    if (!std::isfinite(C[0]) || !std::isfinite(C[1])) break;
    if (cross2(R1, C) < 0.0) {  // clockwise of the sector: the sector leaves through edge c-b
      Pa[0] = C[0];
      Pa[1] = C[1];
      ia = c;
      g = SurfaceMesh::opposite(mesh.prev(g));
    } else if (cross2(C, R2) < 0.0) {  // counter-clockwise of it: through edge a-c
      Pb[0] = C[0];
      Pb[1] = C[1];
      ib = c;
      g = SurfaceMesh::opposite(mesh.next(g));
    } else {
      ++unfolded_corners_;
      add_stencil(v, a, c, A, C, false, true);
      add_stencil(v, c, b, C, B, true, false);
      return;
    }
  }
  add_stencil(v, a, b, A, B, false, false);
}

FastMarchingSolver::FastMarchingSolver(const SurfaceMesh& mesh) {
  const uint32_t n = mesh.n_vertices();
  const auto& off = mesh.adjacency_offsets();
  const auto& tgt = mesh.adjacency_targets();
  if (n > 0 && off.size() != static_cast<size_t>(n) + 1)
    fail(ErrorCode::kInvalidMesh, "fast marching: mesh has no vertex adjacency");
  // The same edge lengths, computed the same way, as DijkstraSolver: the field is then never
  // above the Dijkstra field, not even by rounding.
  edge_offsets_ = off;
  edge_targets_ = tgt;
  edge_lengths_.resize(tgt.size());
  for (uint32_t v = 0; v < n; ++v)
    for (uint32_t k = off[v]; k < off[v + 1]; ++k)
      edge_lengths_[k] = (mesh.position(Vertex(tgt[k])) - mesh.position(Vertex(v))).norm();

  stencils_.reserve(static_cast<size_t>(mesh.n_faces()) * 3);
  for (uint32_t f = 0; f < mesh.n_faces(); ++f) {
    const Halfedge h0 = mesh.halfedge(Face(f));
    Halfedge h = h0;
    for (int i = 0; i < 3; ++i, h = mesh.next(h)) add_corner(mesh, h);
  }

  // Dependents in CSR form: stencils listing a vertex as a or b, in stencil order (determinism).
  dependent_offsets_.assign(static_cast<size_t>(n) + 1, 0);
  for (const Stencil& s : stencils_) {
    ++dependent_offsets_[s.a + 1];
    ++dependent_offsets_[s.b + 1];
  }
  for (uint32_t v = 0; v < n; ++v) dependent_offsets_[v + 1] += dependent_offsets_[v];
  dependents_.resize(stencils_.size() * 2);
  std::vector<uint32_t> fill(dependent_offsets_.begin(), dependent_offsets_.end() - 1);
  for (uint32_t i = 0; i < stencils_.size(); ++i) {
    dependents_[fill[stencils_[i].a]++] = i;
    dependents_[fill[stencils_[i].b]++] = i;
  }

  distance_.assign(n, kInfiniteDistance);
  accepted_.assign(n, 0);
  settled_.reserve(n);
  touched_.reserve(n);
  heap_.reserve(n);
  heap_position_.assign(n, kInvalidIndex);
}

// Two updates from accepted corners a and b, each used only if its characteristic reaches the
// target C through the edge AB (the causality check); the edges give the value otherwise.
// 1. Point source (Novotni & Klein 2002), on real triangles: the virtual source S at distance d_A
//    from A and d_B from B, beyond AB; d_C = |S - C|. Exact on a plane when d_A and d_B are, so
//    the error of the strongly curved front near a source does not build up (measured 0.66% vs
//    2.0% for the plane wave on icosphere(3), 0.1% vs 1.1% on the needle grid of the tests).
//    Not used across a virtual edge: on curved meshes the unfolded triangle is no surface patch
//    and S could then come closer than the Euclidean distance (seen on TOSCA, 2% below it).
// 2. Plane wave (Kimmel-Sethian Sec. 3) on virtual triangles and where the circles do not meet:
//    the linear d(x) = d_C + g.x with |g| = 1 through d_A and d_B. With t = d_C - d_A and
//    u = d_B - d_A, (t 1 - u e2)^T Q (t 1 - u e2) = 1, and -g points into the triangle iff
//    lambda = Q (t 1 - u e2) >= 0.
// The result is clamped to >= max(d_A, d_B), so the accepted order stays monotone.
double FastMarchingSolver::update(const Stencil& s) const {
  const double da = distance_[s.a], db = distance_[s.b];
  // Real edges were relaxed on their own (with Dijkstra's lengths); a virtual one is relaxed here.
  double best = kInfiniteDistance;
  if (s.virtual_a) best = da + s.length_a;
  if (s.virtual_b) best = std::min(best, db + s.length_b);
  const double high = std::max(da, db);
  best = std::max(best, high);  // never below the vertex being accepted: the order stays monotone
  const double L = s.length_ab;
  const double ex = (s.bx - s.length_a) / L, ey = s.by / L;      // unit A -> B
  const double x = ((da - db) * (da + db) + L * L) / (2.0 * L);  // S along AB from A
  const double y2 = (da - x) * (da + x);
  if (y2 >= 0.0 && !(s.virtual_a | s.virtual_b)) {
    const double y = std::sqrt(y2);
    // Right of A -> B is away from C (B is counter-clockwise of A around C).
    const double sx = s.length_a + x * ex + y * ey, sy = x * ey - y * ex;
    // S inside the cone of C over AB: the segment S-C crosses the edge.
    if (s.length_a * sy >= 0.0 && sx * s.by - sy * s.bx >= 0.0) {
      const double d = std::sqrt(sx * sx + sy * sy);
      if (d >= high && d < best) best = d;
      return best;
    }
    return best;
  }
  // Q = G^-1 for the Gram matrix G = [[A.A, A.B], [A.B, B.B]]; det G = (length_a by)^2 > 0.
  const double det = s.length_a * s.by * s.length_a * s.by;
  const double q11 = s.length_b * s.length_b / det, q12 = -s.length_a * s.bx / det;
  const double q22 = s.length_a * s.length_a / det;
  const double u = db - da;
  const double sum = q11 + 2.0 * q12 + q22;  // 1^T Q 1 = |A - B|^2 / det > 0
  const double p = q12 + q22;                // 1^T Q e2
  const double disc = p * p * u * u - sum * (u * u * q22 - 1.0);
  if (!(disc >= 0.0)) return best;
  const double t = (u * p + std::sqrt(disc)) / sum;  // the larger root: the front arriving later
  const double l1 = q11 * t + q12 * (t - u);
  const double l2 = q12 * t + q22 * (t - u);
  // max() because da + t can round to below db even for t >= u.
  if (l1 >= 0.0 && l2 >= 0.0 && t >= 0.0 && t >= u) best = std::min(best, std::max(da + t, high));
  return best;
}

bool FastMarchingSolver::before(uint32_t v, uint32_t w) const {
  return distance_[v] < distance_[w] || (distance_[v] == distance_[w] && v < w);
}

void FastMarchingSolver::sift_up(uint32_t i) {
  const uint32_t v = heap_[i];
  while (i > 0) {
    const uint32_t parent = (i - 1) / 2;
    if (!before(v, heap_[parent])) break;
    heap_[i] = heap_[parent];
    heap_position_[heap_[i]] = i;
    i = parent;
  }
  heap_[i] = v;
  heap_position_[v] = i;
}

void FastMarchingSolver::sift_down(uint32_t i) {
  const uint32_t v = heap_[i];
  const uint32_t size = static_cast<uint32_t>(heap_.size());
  for (;;) {
    uint32_t child = 2 * i + 1;
    if (child >= size) break;
    if (child + 1 < size && before(heap_[child + 1], heap_[child])) ++child;
    if (!before(heap_[child], v)) break;
    heap_[i] = heap_[child];
    heap_position_[heap_[i]] = i;
    i = child;
  }
  heap_[i] = v;
  heap_position_[v] = i;
}

void FastMarchingSolver::relax(uint32_t v, double d) {
  if (!(d < distance_[v]) || d > limit_) return;  // also drops NaN
  if (distance_[v] == kInfiniteDistance) touched_.push_back(v);
  distance_[v] = d;
  if (heap_position_[v] == kInvalidIndex) {
    heap_position_[v] = static_cast<uint32_t>(heap_.size());
    heap_.push_back(v);
  }
  sift_up(heap_position_[v]);
}

void FastMarchingSolver::run(Vertex source, const FastMarchingOptions& options) {
  march(&source, 1, options);
}

void FastMarchingSolver::run(const std::vector<Vertex>& sources, const FastMarchingOptions& options) {
  march(sources.data(), sources.size(), options);
}

void FastMarchingSolver::march(const Vertex* sources, size_t count, const FastMarchingOptions& options) {
  const uint32_t n = n_vertices();
  for (size_t i = 0; i < count; ++i)
    if (sources[i].idx >= n)
      fail(ErrorCode::kInvalidArgument, "fast marching: source " + std::to_string(sources[i].idx) + " out of range");
  if (std::isnan(options.max_distance)) fail(ErrorCode::kInvalidArgument, "fast marching: max_distance is NaN");
  for (uint32_t v : touched_) {
    distance_[v] = kInfiniteDistance;
    accepted_[v] = 0;
  }
  touched_.clear();
  settled_.clear();
  heap_.clear();  // empty already: every run drains it
  limit_ = options.max_distance;

  for (size_t i = 0; i < count; ++i) {
    const Vertex s = sources[i];
    if (distance_[s.idx] == 0.0) continue;  // repeated source
    distance_[s.idx] = 0.0;
    touched_.push_back(s.idx);
    heap_position_[s.idx] = static_cast<uint32_t>(heap_.size());
    heap_.push_back(s.idx);
    sift_up(heap_position_[s.idx]);
  }
  while (!heap_.empty()) {
    const uint32_t v = heap_.front();
    heap_position_[v] = kInvalidIndex;
    heap_.front() = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) sift_down(0);
    const double d = distance_[v];
    accepted_[v] = 1;
    settled_.push_back(v);
    // Each stencil is evaluated once, when the later of its two corners is accepted. Triangle
    // updates go first: they are usually below the edge ones, which then cost no sift.
    for (uint32_t k = dependent_offsets_[v], end = dependent_offsets_[v + 1]; k < end; ++k) {
      const Stencil& s = stencils_[dependents_[k]];
      if (accepted_[s.target]) continue;
      if (!accepted_[s.a == v ? s.b : s.a]) continue;
      relax(s.target, update(s));
    }
    for (uint32_t k = edge_offsets_[v], end = edge_offsets_[v + 1]; k < end; ++k) {
      const uint32_t w = edge_targets_[k];
      if (!accepted_[w]) relax(w, d + edge_lengths_[k]);
    }
  }
}

std::vector<double> fast_marching_distances(const SurfaceMesh& mesh, const std::vector<Vertex>& sources,
                                            const FastMarchingOptions& options) {
  FastMarchingSolver solver(mesh);
  solver.run(sources, options);
  return solver.distances();
}

}  // namespace topomatch
