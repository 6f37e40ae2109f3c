#include "mesh/repair.h"

#include "core/error.h"
#include "mesh/edge_sides.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <string>

namespace topomatch {
namespace {

using Tri = std::array<uint32_t, 3>;

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // smallest index is the root: deterministic
  }
};

uint64_t edge_key(uint32_t a, uint32_t b) {
  return (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

__extension__ typedef unsigned __int128 CellKey;  // cell indices + 2^41, 42 bits each: x, y, z

constexpr int kCellBits = 42;

CellKey cell_key(uint64_t x, uint64_t y, uint64_t z) {
  return (static_cast<CellKey>(x) << (2 * kCellBits)) | (static_cast<CellKey>(y) << kCellBits) | z;
}

// Merges vertices closer than tol: clusters of vertices linked by distances <= tol become one,
// represented by their lowest index. The vertices are binned in a uniform grid of cells a little
// wider than tol; exact copies collapse first, and each distinct position is compared only with
// those in its own cell and the 26 around it, found by sweeping the cells in sorted order, so the
// cost is one sort whatever the layout (a sweep along x alone was quadratic on vertices sharing an
// x). tol 0 merges exact copies only. Returns the old -> representative map.
std::vector<uint32_t> weld(const std::vector<std::array<double, 3>>& p, double tol, uint32_t& merged) {
  const uint32_t n = static_cast<uint32_t>(p.size());
  UnionFind uf(n);
  if (std::isinf(tol)) {
    for (uint32_t i = 1; i < n; ++i) uf.unite(0, i);
  } else if (tol >= 0 && n > 1) {  // a negative or NaN tolerance merges nothing
    double extent = 0;
    for (const auto& q : p)
      for (double x : q) extent = std::max(extent, std::abs(x));
    // Cells span at most 2^40 steps from the origin, so indices fit int64 and the quotient's
    // rounding (below 2^-13 of a cell) stays inside the 2^-8 widening: a pair within tol is always
    // in the same or adjacent cells. A tol below 2^-40 of the coordinates widens the cells instead.
    const double cell =
        std::max({tol, std::ldexp(extent, -40), std::numeric_limits<double>::min()}) * (1 + std::ldexp(1.0, -8));
    struct Entry {
      CellKey c;
      uint32_t i;
    };
    std::vector<Entry> e(n);
    for (uint32_t i = 0; i < n; ++i) {
      uint64_t q[3] = {0, 0, 0};
      if (tol > 0)
        for (int k = 0; k < 3; ++k) q[k] = static_cast<uint64_t>(std::floor(p[i][k] / cell) + std::ldexp(1.0, 41));
      e[i] = {cell_key(q[0], q[1], q[2]), i};
    }
    // By cell, then position (so exact copies are adjacent), then index.
    std::sort(e.begin(), e.end(), [&](const Entry& a, const Entry& b) {
      if (a.c != b.c) return a.c < b.c;
      return p[a.i] != p[b.i] ? p[a.i] < p[b.i] : a.i < b.i;
    });
    // Exact copies join the first (lowest) index at their position; -0 equals +0 here as before.
    std::vector<Entry> distinct;
    distinct.reserve(n);
    for (uint32_t k = 0; k < n; ++k) {
      if (k > 0 && p[e[k].i] == p[e[k - 1].i])
        uf.unite(distinct.back().i, e[k].i);
      else
        distinct.push_back(e[k]);
    }
    if (tol > 0) {
      // Runs of one cell in `distinct`.
      std::vector<uint32_t> run{0};
      for (uint32_t k = 1; k < distinct.size(); ++k)
        if (distinct[k].c != distinct[k - 1].c) run.push_back(k);
      const uint32_t runs = static_cast<uint32_t>(run.size());
      run.push_back(static_cast<uint32_t>(distinct.size()));
      const double tol2 = tol * tol;
      const auto compare_runs = [&](uint32_t r, uint32_t s) {
        for (uint32_t a = run[r]; a < run[r + 1]; ++a)
          for (uint32_t b = r == s ? a + 1 : run[s]; b < run[s + 1]; ++b) {
            const auto& pi = p[distinct[a].i];
            const auto& pj = p[distinct[b].i];
            // The same tests, in the same arithmetic, as the sweep this replaces.
            if (std::abs(pj[0] - pi[0]) > tol) continue;
            const double d2 = (pi[0] - pj[0]) * (pi[0] - pj[0]) + (pi[1] - pj[1]) * (pi[1] - pj[1]) +
                              (pi[2] - pj[2]) * (pi[2] - pj[2]);
            if (d2 <= tol2) uf.unite(distinct[a].i, distinct[b].i);
          }
      };
      // The 13 neighbours after a cell in sorted order lie in 5 rows (dx, dy) whose z-ranges start
      // ever later as the cell advances, so one forward-moving cursor per row finds them.
      constexpr int64_t kRows[5][2] = {{0, 0}, {0, 1}, {1, -1}, {1, 0}, {1, 1}};
      uint32_t cursor[5] = {0, 0, 0, 0, 0};
      for (uint32_t r = 0; r < runs; ++r) {
        const CellKey c = distinct[run[r]].c;
        const uint64_t mask = (uint64_t{1} << kCellBits) - 1;
        const uint64_t x = static_cast<uint64_t>(c >> (2 * kCellBits)),
                       y = static_cast<uint64_t>(c >> kCellBits) & mask;
        const uint64_t z = static_cast<uint64_t>(c) & mask;
        compare_runs(r, r);
        for (int w = 0; w < 5; ++w) {
          // Indices are at least 2^41 - 2^40, so the -1 offsets never wrap.
          const CellKey first = cell_key(x + kRows[w][0], y + kRows[w][1], w == 0 ? z + 1 : z - 1);
          const CellKey last = cell_key(x + kRows[w][0], y + kRows[w][1], z + 1);
          uint32_t& s = cursor[w];
          while (s < runs && distinct[run[s]].c < first) ++s;
          for (uint32_t t = s; t < runs && distinct[run[t]].c <= last; ++t) compare_runs(r, t);
        }
      }
    }
  }
  std::vector<uint32_t> rep(n);
  merged = 0;
  for (uint32_t i = 0; i < n; ++i) {
    rep[i] = uf.find(i);
    if (rep[i] != i) ++merged;
  }
  return rep;
}

double triangle_area2(const std::vector<std::array<double, 3>>& p, const Tri& t) {
  const auto& a = p[t[0]];
  const auto& b = p[t[1]];
  const auto& c = p[t[2]];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2], z = u[0] * v[1] - u[1] * v[0];
  return std::sqrt(x * x + y * y + z * z);
}

double sq_dist(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
}

// Removes faces of zero area with three distinct corners. For a cap (a, b, c) with c on the
// segment ab, the face g on the other side of ab is split at c into two faces, so the surface
// stays closed; a face with no such neighbour is dropped. A few passes settle chains of caps.
// Returns the number of faces removed.
uint32_t remove_zero_area_faces(const std::vector<std::array<double, 3>>& pos, double diag, std::vector<Tri>& tris) {
  const double area_eps = 1e-14 * diag * diag;
  uint32_t removed = 0;
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<uint32_t> degenerate;
    for (uint32_t f = 0; f < tris.size(); ++f)
      if (triangle_area2(pos, tris[f]) <= area_eps) degenerate.push_back(f);
    if (degenerate.empty()) break;
    std::vector<std::pair<uint64_t, uint32_t>> edge_faces;
    edge_faces.reserve(tris.size() * 3);
    for (uint32_t f = 0; f < tris.size(); ++f)
      for (int i = 0; i < 3; ++i) edge_faces.push_back({edge_key(tris[f][i], tris[f][(i + 1) % 3]), f});
    std::sort(edge_faces.begin(), edge_faces.end());
    std::vector<char> touched(tris.size(), 0), drop(tris.size(), 0);
    for (uint32_t f : degenerate) touched[f] = 1;
    std::vector<Tri> added;
    for (uint32_t f : degenerate) {
      const Tri t = tris[f];
      int longest = 0;
      double best = -1;
      for (int i = 0; i < 3; ++i) {
        const double l = sq_dist(pos[t[i]], pos[t[(i + 1) % 3]]);
        if (l > best) best = l, longest = i;
      }
      const uint32_t a = t[longest], b = t[(longest + 1) % 3], c = t[(longest + 2) % 3];
      drop[f] = 1;
      ++removed;
      // f itself is one of the faces on ab; found by range, not scanned, since caps may share ab by thousands.
      const auto range = std::equal_range(edge_faces.begin(), edge_faces.end(), std::make_pair(edge_key(a, b), 0u),
                                          [](const auto& x, const auto& y) { return x.first < y.first; });
      if (range.second - range.first != 2) continue;  // no unique neighbour: the face just goes
      const uint32_t neighbour = range.first->second != f ? range.first->second : (range.first + 1)->second;
      if (touched[neighbour]) continue;
      const Tri g = tris[neighbour];
      int k = 0;
      while (!((g[k] == a && g[(k + 1) % 3] == b) || (g[k] == b && g[(k + 1) % 3] == a))) ++k;
      const uint32_t p = g[k], q = g[(k + 1) % 3], d = g[(k + 2) % 3];
      if (d == c) continue;  // the two faces are each other's mirror: both vanish
      touched[neighbour] = drop[neighbour] = 1;
      added.push_back({p, c, d});
      added.push_back({c, q, d});
    }
    std::vector<Tri> kept;
    kept.reserve(tris.size() + added.size());
    for (uint32_t f = 0; f < tris.size(); ++f)
      if (!drop[f]) kept.push_back(tris[f]);
    kept.insert(kept.end(), added.begin(), added.end());
    tris.swap(kept);
  }
  return removed;
}

// Does face t traverse the directed edge a -> b?
bool has_directed(const Tri& t, uint32_t a, uint32_t b) {
  for (int i = 0; i < 3; ++i)
    if (t[i] == a && t[(i + 1) % 3] == b) return true;
  return false;
}

int corner_of(const Tri& t, uint32_t v) {
  for (int i = 0; i < 3; ++i)
    if (t[i] == v) return i;
  return -1;
}

}  // namespace

RepairedMesh repair_mesh(const TriangleSoup& soup, const RepairOptions& options) {
  RepairReport rep;
  rep.input_vertices = static_cast<uint32_t>(soup.positions.size());
  rep.input_faces = static_cast<uint32_t>(soup.triangles.size());
  const auto& pos = soup.positions;
  for (size_t i = 0; i < pos.size(); ++i)
    for (double x : pos[i])
      if (!std::isfinite(x)) fail(ErrorCode::kNonFinite, "vertex " + std::to_string(i) + " has a non-finite coordinate");
  if (soup.triangles.empty()) fail(ErrorCode::kEmptyMesh, "the mesh has no faces");
  for (size_t f = 0; f < soup.triangles.size(); ++f)
    for (uint32_t v : soup.triangles[f])
      if (v >= pos.size()) fail(ErrorCode::kOutOfRange, "face " + std::to_string(f) + " refers to a missing vertex");

  // Bounding-box diagonal sets the scale of every tolerance.
  std::array<double, 3> lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const auto& t : soup.triangles)
    for (uint32_t v : t)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], pos[v][k]);
        hi[k] = std::max(hi[k], pos[v][k]);
      }
  const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                (hi[2] - lo[2]) * (hi[2] - lo[2]));
  if (!(diag > 0) || !std::isfinite(diag)) fail(ErrorCode::kEmptyMesh, "all faces collapse to a point");

  // 1. Weld.
  std::vector<uint32_t> vmap(pos.size());
  if (options.weld_vertices) {
    vmap = weld(pos, options.weld_tolerance * diag, rep.vertices_welded);
  } else {
    std::iota(vmap.begin(), vmap.end(), 0u);
  }

  // 2. Degenerate faces. A repeated corner is always dropped. A zero-area face with three
  // distinct corners (a "cap": one corner on the opposite edge) is removed by splitting the face
  // across its longest edge at that corner, which closes the slit instead of opening a hole.
  std::vector<Tri> tris;
  tris.reserve(soup.triangles.size());
  for (const auto& t0 : soup.triangles) {
    const Tri t = {vmap[t0[0]], vmap[t0[1]], vmap[t0[2]]};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++rep.degenerate_faces_removed;
      continue;
    }
    tris.push_back(t);
  }
  if (options.remove_degenerate_faces) rep.degenerate_faces_removed += remove_zero_area_faces(pos, diag, tris);
  if (options.remove_duplicate_faces) {
    std::vector<std::pair<Tri, uint32_t>> sorted(tris.size());
    for (uint32_t f = 0; f < tris.size(); ++f) {
      Tri s = tris[f];
      std::sort(s.begin(), s.end());
      sorted[f] = {s, f};
    }
    std::sort(sorted.begin(), sorted.end());
    std::vector<char> drop(tris.size(), 0);
    for (size_t i = 1; i < sorted.size(); ++i)
      if (sorted[i].first == sorted[i - 1].first) drop[sorted[i].second] = 1;
    std::vector<Tri> kept;
    kept.reserve(tris.size());
    for (uint32_t f = 0; f < tris.size(); ++f)
      if (!drop[f]) kept.push_back(tris[f]);
    rep.duplicate_faces_removed = static_cast<uint32_t>(tris.size() - kept.size());
    tris.swap(kept);
  }
  if (tris.empty()) fail(ErrorCode::kEmptyMesh, "no face survives repair (all degenerate)");
  const uint32_t nf = static_cast<uint32_t>(tris.size());

  // 3. Glue faces across edges: an edge with two faces glues them; an edge with more is
  // non-manifold, and its faces are glued in pairs of opposite direction where possible.
  std::vector<std::array<uint32_t, 3>> glue(nf, {kInvalidIndex, kInvalidIndex, kInvalidIndex});  // per side i: t[i]->t[i+1]
  {
    const std::vector<EdgeSide> sides = sorted_edge_sides(tris, static_cast<uint32_t>(pos.size()));
    std::vector<uint32_t> waiting;
    for (size_t i = 0; i < sides.size();) {
      size_t j = i + 1;
      while (j < sides.size() && sides[j].lo == sides[i].lo && sides[j].hi == sides[i].hi) ++j;
      const size_t count = j - i;
      if (count == 2 || !options.split_non_manifold) {
        if (count == 2) {
          const uint32_t a = sides[i].corner, b = sides[i + 1].corner;
          glue[a / 3][a % 3] = b;
          glue[b / 3][b % 3] = a;
        }
      } else if (count > 2) {
        ++rep.non_manifold_edges_split;
        // Each side, in order, is glued to the oldest unglued side of opposite direction before it:
        // the pairs of the greedy "first unused opposite after x", without its scan per side.
        const auto forward = [&](uint32_t c) { return tris[c / 3][c % 3] == sides[i].lo; };
        waiting.clear();
        size_t head = 0;  // waiting[head..] are unglued, all of one direction, oldest first
        for (size_t x = 0; x < count; ++x) {
          const uint32_t cx = sides[i + x].corner;
          if (head < waiting.size() && forward(waiting[head]) != forward(cx)) {
            const uint32_t cy = waiting[head++];
            glue[cx / 3][cx % 3] = cy;
            glue[cy / 3][cy % 3] = cx;
          } else {
            waiting.push_back(cx);
          }
        }
      }
      i = j;
    }
  }
  auto unglue = [&](uint32_t f, int i) {
    const uint32_t other = glue[f][i];
    if (other == kInvalidIndex) return;
    glue[other / 3][other % 3] = kInvalidIndex;
    glue[f][i] = kInvalidIndex;
  };

  // 4. Orientation: breadth-first over glued faces; a neighbour traversing the shared edge in the
  // same direction is flipped; a conflict with an already fixed face means the component is not
  // orientable there, and the glue is cut.
  std::vector<char> flipped(nf, 0), visited(nf, 0);
  auto flip = [&](uint32_t f) {
    std::swap(tris[f][1], tris[f][2]);
    // Sides: 0:(t0,t1) 1:(t1,t2) 2:(t2,t0) become 0:(t0,t2)=old 2, 1:(t2,t1)=old 1, 2:(t1,t0)=old 0.
    std::swap(glue[f][0], glue[f][2]);
    for (int i = 0; i < 3; ++i) {
      const uint32_t other = glue[f][i];
      if (other != kInvalidIndex) glue[other / 3][other % 3] = 3 * f + i;
    }
    flipped[f] ^= 1;
  };
  if (options.fix_orientation) {
    for (uint32_t seed = 0; seed < nf; ++seed) {
      if (visited[seed]) continue;
      std::queue<uint32_t> q;
      q.push(seed);
      visited[seed] = 1;
      while (!q.empty()) {
        const uint32_t f = q.front();
        q.pop();
        for (int i = 0; i < 3; ++i) {
          const uint32_t other = glue[f][i];
          if (other == kInvalidIndex) continue;
          const uint32_t g = other / 3;
          const uint32_t a = tris[f][i], b = tris[f][(i + 1) % 3];
          const bool consistent = has_directed(tris[g], b, a);
          if (!visited[g]) {
            if (!consistent) flip(g);
            visited[g] = 1;
            q.push(g);
          } else if (!consistent) {
            unglue(f, i);
            rep.orientable = false;
          }
        }
      }
    }
  } else {
    for (uint32_t f = 0; f < nf; ++f)
      for (int i = 0; i < 3; ++i) {
        const uint32_t other = glue[f][i];
        if (other != kInvalidIndex && !has_directed(tris[other / 3], tris[f][(i + 1) % 3], tris[f][i])) unglue(f, i);
      }
  }

  // 5. Components over glue, optionally keep the largest (by face count, ties by lowest face).
  std::vector<char> keep(nf, 1);
  {
    UnionFind uf(nf);
    for (uint32_t f = 0; f < nf; ++f)
      for (int i = 0; i < 3; ++i)
        if (glue[f][i] != kInvalidIndex) uf.unite(f, glue[f][i] / 3);
    std::vector<uint32_t> size(nf, 0);
    for (uint32_t f = 0; f < nf; ++f) ++size[uf.find(f)];
    // Closed components face outward: flip a whole component whose signed volume is negative.
    std::vector<double> volume(nf, 0.0);
    std::vector<char> open(nf, 0);
    for (uint32_t f = 0; f < nf; ++f) {
      const auto& a = pos[tris[f][0]];
      const auto& b = pos[tris[f][1]];
      const auto& c = pos[tris[f][2]];
      volume[uf.find(f)] += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                            a[2] * (b[0] * c[1] - b[1] * c[0]);
      for (int i = 0; i < 3; ++i)
        if (glue[f][i] == kInvalidIndex) open[uf.find(f)] = 1;
    }
    if (options.fix_orientation)
      for (uint32_t f = 0; f < nf; ++f) {
        const uint32_t r = uf.find(f);
        if (!open[r] && volume[r] < 0) flip(f);
      }
    if (options.keep_largest_component) {
      uint32_t best = uf.find(0);
      for (uint32_t f = 0; f < nf; ++f)
        if (uf.find(f) == f && size[f] > size[best]) best = f;
      for (uint32_t f = 0; f < nf; ++f)
        if (uf.find(f) == f && f != best) ++rep.components_removed;
      for (uint32_t f = 0; f < nf; ++f) keep[f] = uf.find(f) == best;
    }
  }
  for (uint32_t f = 0; f < nf; ++f) rep.faces_flipped += flipped[f];

  // 6. Split vertices: the corners around one vertex form groups connected by glued sides at that
  // vertex; each group beyond the first gets its own copy of the vertex. After this every vertex
  // is a single fan. Faces whose sides still clash (a slit inside a non-orientable sheet, or
  // pages of a non-manifold edge joined elsewhere) are detached and the split is redone.
  std::vector<Vec3> out_pos;
  std::vector<Tri> out_tris;
  for (int attempt = 0;; ++attempt) {
    UnionFind corners(static_cast<size_t>(nf) * 3);
    for (uint32_t f = 0; f < nf; ++f) {
      if (!keep[f]) continue;
      for (int i = 0; i < 3; ++i) {
        const uint32_t other = glue[f][i];
        if (other == kInvalidIndex) continue;
        const uint32_t g = other / 3;
        // Side i of f is (t[i], t[i+1]); both of its ends are shared with g.
        for (int end = 0; end < 2; ++end) {
          const uint32_t v = tris[f][(i + end) % 3];
          corners.unite(3 * f + static_cast<uint32_t>((i + end) % 3), 3 * g + static_cast<uint32_t>(corner_of(tris[g], v)));
        }
      }
    }
    // The first group of each input vertex keeps the vertex's place (in input order, so a clean
    // mesh comes out with its own numbering); split copies are appended after.
    std::vector<uint32_t> group_vertex(static_cast<size_t>(nf) * 3, kInvalidIndex);
    std::vector<uint32_t> first_group(pos.size(), kInvalidIndex);
    for (uint32_t f = 0; f < nf; ++f) {
      if (!keep[f]) continue;
      for (int i = 0; i < 3; ++i) {
        const uint32_t v = tris[f][i];
        if (first_group[v] == kInvalidIndex) first_group[v] = corners.find(3 * f + static_cast<uint32_t>(i));
      }
    }
    out_pos.clear();
    for (uint32_t v = 0; v < pos.size(); ++v) {
      if (first_group[v] == kInvalidIndex) continue;
      group_vertex[first_group[v]] = static_cast<uint32_t>(out_pos.size());
      out_pos.emplace_back(pos[v][0], pos[v][1], pos[v][2]);
    }
    out_tris.assign(nf, Tri{});
    uint32_t split_vertices = 0;
    std::vector<char> counted(pos.size(), 0);
    for (uint32_t f = 0; f < nf; ++f) {
      if (!keep[f]) continue;
      for (int i = 0; i < 3; ++i) {
        const uint32_t root = corners.find(3 * f + static_cast<uint32_t>(i));
        if (group_vertex[root] == kInvalidIndex) {
          const uint32_t v = tris[f][i];
          if (!counted[v]) {
            counted[v] = 1;
            ++split_vertices;
          }
          group_vertex[root] = static_cast<uint32_t>(out_pos.size());
          out_pos.emplace_back(pos[v][0], pos[v][1], pos[v][2]);
        }
        out_tris[f][i] = group_vertex[root];
      }
    }
    // Clash check: every directed side at most once, every undirected side at most twice. Sides
    // can clash only where a glue was cut or an edge had more than two faces.
    std::vector<uint32_t> bad;
    if (rep.non_manifold_edges_split > 0 || !rep.orientable) {
      std::vector<std::pair<uint64_t, uint32_t>> directed;
      directed.reserve(static_cast<size_t>(nf) * 3);
      for (uint32_t f = 0; f < nf; ++f) {
        if (!keep[f]) continue;
        for (int i = 0; i < 3; ++i)
          directed.push_back({(static_cast<uint64_t>(out_tris[f][i]) << 32) | out_tris[f][(i + 1) % 3], f});
      }
      std::sort(directed.begin(), directed.end());
      for (size_t i = 1; i < directed.size(); ++i)
        if (directed[i].first == directed[i - 1].first) {
          bad.push_back(directed[i].second);
          bad.push_back(directed[i - 1].second);
        }
    }
    if (bad.empty() || attempt >= 8) {
      if (!bad.empty()) fail(ErrorCode::kInternal, "repair could not separate clashing faces");
      rep.non_manifold_vertices_split = split_vertices;
      break;
    }
    for (uint32_t f : bad)
      for (int i = 0; i < 3; ++i) unglue(f, i);
    rep.orientable = false;
  }
  // Only the vertices of kept faces were emitted: unreferenced ones vanish here.
  std::vector<Tri> final_tris;
  final_tris.reserve(nf);
  for (uint32_t f = 0; f < nf; ++f)
    if (keep[f]) final_tris.push_back(out_tris[f]);
  {
    std::vector<char> used(pos.size(), 0);
    for (const auto& t : soup.triangles)
      for (uint32_t v : t) used[v] = 1;
    uint32_t referenced = 0;
    for (char u : used) referenced += u;
    rep.unreferenced_vertices_removed = static_cast<uint32_t>(pos.size()) - referenced;
  }
  RepairedMesh result;
  result.mesh = SurfaceMesh::from_triangles(std::move(out_pos), final_tris);
  result.report = rep;
  return result;
}

}  // namespace topomatch
