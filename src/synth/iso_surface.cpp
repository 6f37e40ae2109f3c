#include "synth/iso_surface.h"

#include "core/error.h"

#include <cmath>
#include <string>
#include <unordered_map>
#include <utility>

namespace topomatch {

namespace {

// Corners of a cube are numbered by their offset bits: bit 0 = +x, bit 1 = +y, bit 2 = +z.
// Kuhn triangulation: one tetrahedron per axis order (a, b, c), the path 0 -> a -> a+b -> 7.
// Odd axis orders are listed with corners 1 and 2 swapped so every tetrahedron is positively
// oriented: det(v1 - v0, v2 - v0, v3 - v0) > 0.
constexpr int kTetrahedra[6][4] = {
    {0, 1, 3, 7},  // x y z
    {0, 5, 1, 7},  // x z y (odd)
    {0, 3, 2, 7},  // y x z (odd)
    {0, 2, 6, 7},  // y z x
    {0, 4, 5, 7},  // z x y
    {0, 6, 4, 7},  // z y x (odd)
};

// Even permutations of (0, 1, 2, 3) that put a given corner first (the Klein four-group), so the
// reordered tetrahedron keeps its positive orientation.
constexpr int kLoneFirst[4][4] = {{0, 1, 2, 3}, {1, 0, 3, 2}, {2, 3, 0, 1}, {3, 2, 1, 0}};

// Even permutations putting a given pair of corners first, indexed by the pair's bit mask.
constexpr int kPairFirst[16][4] = {
    {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 1, 2, 3},   // 3 = {0, 1}
    {0, 0, 0, 0}, {0, 2, 3, 1}, {1, 2, 0, 3}, {0, 0, 0, 0},   // 5 = {0, 2}, 6 = {1, 2}
    {0, 0, 0, 0}, {0, 3, 1, 2}, {1, 3, 2, 0}, {0, 0, 0, 0},   // 9 = {0, 3}, 10 = {1, 3}
    {2, 3, 0, 1}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}};  // 12 = {2, 3}

struct Extractor {
  const ScalarGrid& grid;
  double iso;
  double min_fraction;
  TriangleSoup soup;
  std::unordered_map<uint64_t, uint32_t> edge_vertex;

  std::array<double, 3> sample_position(uint32_t x, uint32_t y, uint32_t z) const {
    return {grid.origin[0] + grid.spacing * x, grid.origin[1] + grid.spacing * y,
            grid.origin[2] + grid.spacing * z};
  }

  // Vertex on the tetrahedral-grid edge between cube corners ca and cb (one inside, one
  // outside) of the cube whose lowest corner is (x, y, z). The edge is keyed by its lower sample
  // and its offset bits, so the 6 tetrahedra of every cube that share it find the same vertex.
  uint32_t crossing(uint32_t x, uint32_t y, uint32_t z, int ca, int cb, const double* value) {
    const int low = ca & cb;
    const int dir = ca ^ cb;
    const uint64_t lx = x + (low & 1), ly = y + ((low >> 1) & 1), lz = z + ((low >> 2) & 1);
    const uint64_t sample = lx + grid.size[0] * (ly + uint64_t{grid.size[1]} * lz);
    const uint64_t key = sample * 8u + static_cast<uint64_t>(dir);
    auto found = edge_vertex.find(key);
    if (found != edge_vertex.end()) return found->second;

    // Interpolate from the inside corner towards the outside one.
    int in = ca, out = cb;
    if (value[in] >= iso) std::swap(in, out);
    double t = (iso - value[in]) / (value[out] - value[in]);
    if (t < min_fraction) t = min_fraction;
    if (t > 1.0 - min_fraction) t = 1.0 - min_fraction;
    const auto pin = sample_position(x + (in & 1), y + ((in >> 1) & 1), z + ((in >> 2) & 1));
    const auto pout = sample_position(x + (out & 1), y + ((out >> 1) & 1), z + ((out >> 2) & 1));
    std::array<double, 3> p;
    for (int k = 0; k < 3; ++k) p[k] = pin[k] + t * (pout[k] - pin[k]);
    const auto index = static_cast<uint32_t>(soup.positions.size());
    soup.positions.push_back(p);
    edge_vertex.emplace(key, index);
    return index;
  }

  static double distance2(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return dx * dx + dy * dy + dz * dz;
  }

  void tetrahedron(uint32_t x, uint32_t y, uint32_t z, const int corner[4], const double* value) {
    int mask = 0;
    for (int i = 0; i < 4; ++i)
      if (value[corner[i]] < iso) mask |= 1 << i;
    if (mask == 0 || mask == 15) return;
    const int inside = (mask & 1) + ((mask >> 1) & 1) + ((mask >> 2) & 1) + ((mask >> 3) & 1);
    if (inside == 1 || inside == 3) {
      // Lone corner a first; the triangle on edges a-b, a-c, a-d faces away from a (positive
      // orientation), which is outward when a is inside.
      const int lone_mask = inside == 1 ? mask : (~mask & 15);
      const int lone = lone_mask == 1 ? 0 : lone_mask == 2 ? 1 : lone_mask == 4 ? 2 : 3;
      const int* o = kLoneFirst[lone];
      const int a = corner[o[0]], b = corner[o[1]], c = corner[o[2]], d = corner[o[3]];
      const uint32_t vb = crossing(x, y, z, a, b, value);
      const uint32_t vc = crossing(x, y, z, a, c, value);
      const uint32_t vd = crossing(x, y, z, a, d, value);
      if (inside == 1)
        soup.triangles.push_back({vb, vc, vd});
      else
        soup.triangles.push_back({vb, vd, vc});
      return;
    }
    // Two inside corners (a, b) and two outside (c, d) in a positive order: the quad
    // ac, ad, bd, bc has its normal towards c and d. Split along the shorter diagonal.
    const int* o = kPairFirst[mask];
    const int a = corner[o[0]], b = corner[o[1]], c = corner[o[2]], d = corner[o[3]];
    const uint32_t vac = crossing(x, y, z, a, c, value);
    const uint32_t vad = crossing(x, y, z, a, d, value);
    const uint32_t vbd = crossing(x, y, z, b, d, value);
    const uint32_t vbc = crossing(x, y, z, b, c, value);
    const auto& P = soup.positions;
    if (distance2(P[vac], P[vbd]) <= distance2(P[vad], P[vbc])) {
      soup.triangles.push_back({vac, vad, vbd});
      soup.triangles.push_back({vac, vbd, vbc});
    } else {
      soup.triangles.push_back({vad, vbd, vbc});
      soup.triangles.push_back({vad, vbc, vac});
    }
  }
};

}  // namespace

TriangleSoup extract_iso_surface(const ScalarGrid& grid, const IsoSurfaceOptions& options) {
  for (int k = 0; k < 3; ++k)
    if (grid.size[k] < 2) fail(ErrorCode::kInvalidArgument, "iso surface: grid needs >= 2 samples per axis");
  if (!(std::isfinite(grid.spacing) && grid.spacing > 0.0))
    fail(ErrorCode::kInvalidArgument, "iso surface: spacing must be positive and finite");
  for (double o : grid.origin)
    if (!std::isfinite(o)) fail(ErrorCode::kInvalidArgument, "iso surface: origin must be finite");
  if (!std::isfinite(options.iso_value))
    fail(ErrorCode::kInvalidArgument, "iso surface: iso value must be finite");
  if (!(options.min_edge_fraction >= 0.0 && options.min_edge_fraction < 0.5))
    fail(ErrorCode::kInvalidArgument, "iso surface: min_edge_fraction must be in [0, 0.5)");
  // Up to 7 crossed edges per sample must fit in 32-bit vertex ids.
  constexpr uint64_t kMaxSamples = uint64_t{1} << 29;
  const uint64_t samples = uint64_t{grid.size[0]} * grid.size[1] * grid.size[2];
  if (samples > kMaxSamples)
    fail(ErrorCode::kLimitExceeded, "iso surface: grid has " + std::to_string(samples) +
                                        " samples, more than the limit of " + std::to_string(kMaxSamples));
  if (grid.values.size() != samples)
    fail(ErrorCode::kInvalidArgument, "iso surface: values holds " + std::to_string(grid.values.size()) +
                                          " samples, the grid size needs " + std::to_string(samples));
  for (double v : grid.values)
    if (!std::isfinite(v)) fail(ErrorCode::kNonFinite, "iso surface: sample is NaN or infinite");

  Extractor ex{grid, options.iso_value, options.min_edge_fraction, {}, {}};
  const uint64_t nx = grid.size[0], nxy = nx * grid.size[1];
  const uint64_t corner_offset[8] = {0, 1, nx, nx + 1, nxy, nxy + 1, nxy + nx, nxy + nx + 1};
  for (uint32_t z = 0; z + 1 < grid.size[2]; ++z) {
    for (uint32_t y = 0; y + 1 < grid.size[1]; ++y) {
      for (uint32_t x = 0; x + 1 < grid.size[0]; ++x) {
        const uint64_t base = x + nx * y + nxy * z;
        double value[8];
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          value[c] = grid.values[base + corner_offset[c]];
          inside += value[c] < ex.iso ? 1 : 0;
        }
        if (inside == 0 || inside == 8) continue;
        for (const auto& tet : kTetrahedra) ex.tetrahedron(x, y, z, tet, value);
      }
    }
  }
  return std::move(ex.soup);
}

}  // namespace topomatch
