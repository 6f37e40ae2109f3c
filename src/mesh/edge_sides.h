// Groups the 3 * nf sides of a triangle list by undirected edge in linear time (a counting sort
// by the smaller vertex, then a short sort inside each bucket), the step both repair and the
// half-edge builder start from.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace topomatch {

struct EdgeSide {
  uint32_t lo, hi;   // the edge's vertices, lo < hi
  uint32_t corner;   // 3 * face + i: the side from t[i] to t[(i + 1) % 3]
};

// Sides ordered by (lo, hi, corner): sides of one edge are adjacent, and the order does not
// depend on anything but the input.
inline std::vector<EdgeSide> sorted_edge_sides(const std::vector<std::array<uint32_t, 3>>& tris, uint32_t n_vertices) {
  std::vector<uint32_t> start(static_cast<size_t>(n_vertices) + 1, 0);
  const uint32_t nf = static_cast<uint32_t>(tris.size());
  for (const auto& t : tris)
    for (int i = 0; i < 3; ++i) ++start[std::min(t[i], t[(i + 1) % 3]) + 1];
  for (uint32_t v = 0; v < n_vertices; ++v) start[v + 1] += start[v];
  std::vector<EdgeSide> out(static_cast<size_t>(nf) * 3);
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (uint32_t f = 0; f < nf; ++f)
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t a = tris[f][i], b = tris[f][(i + 1) % 3];
      out[fill[std::min(a, b)]++] = {std::min(a, b), std::max(a, b), 3 * f + i};
    }
  for (uint32_t v = 0; v < n_vertices; ++v)
    std::sort(out.begin() + start[v], out.begin() + start[v + 1], [](const EdgeSide& x, const EdgeSide& y) {
      return x.hi != y.hi ? x.hi < y.hi : x.corner < y.corner;
    });
  return out;
}

}  // namespace topomatch
