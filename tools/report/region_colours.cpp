#include "report/region_colours.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>
#include <utility>

namespace topomatch {
namespace {

// Tableau's 10 colours and two more that stay apart from them.
constexpr uint8_t kPalette[12][3] = {{31, 119, 180},  {255, 127, 14}, {44, 160, 44},   {214, 39, 40},
                                     {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {188, 189, 34},
                                     {23, 190, 207},  {255, 215, 0},  {0, 128, 128},   {128, 0, 0}};

void hsv_to_rgb(double h, double s, double v, uint8_t rgb[3]) {
  const double c = v * s, hp = h * 6, x = c * (1 - std::abs(std::fmod(hp, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hp) % 6) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  rgb[0] = static_cast<uint8_t>(std::lround(255 * (r + m)));
  rgb[1] = static_cast<uint8_t>(std::lround(255 * (g + m)));
  rgb[2] = static_cast<uint8_t>(std::lround(255 * (b + m)));
}

std::vector<uint32_t> shared_ids(const std::vector<uint32_t>& own, const uint32_t* vertex_regions, size_t n) {
  std::unordered_map<uint32_t, uint32_t> id;
  for (size_t k = 0; k < own.size(); ++k) id.emplace(own[k], static_cast<uint32_t>(k));
  std::vector<uint32_t> out(n, kUnmatchedRegion);
  for (size_t v = 0; v < n; ++v) {
    const auto it = id.find(vertex_regions[v]);
    if (it != id.end()) out[v] = it->second;
  }
  return out;
}

}  // namespace

void region_colour(uint32_t id, uint8_t rgb[3]) {
  if (id == kUnmatchedRegion) {
    rgb[0] = rgb[1] = rgb[2] = 205;
  } else if (id < 12) {
    for (int k = 0; k < 3; ++k) rgb[k] = kPalette[id][k];
  } else {
    const double hue = std::fmod(0.61803398874989485 * (id - 12), 1.0);  // golden-ratio steps around the wheel
    hsv_to_rgb(hue, id % 2 ? 0.55 : 0.85, id % 3 == 0 ? 0.7 : 0.92, rgb);
  }
}

std::vector<uint8_t> colour_by_region(const uint32_t* vertex_regions, size_t vertex_count) {
  std::vector<uint8_t> out(3 * vertex_count);
  for (size_t v = 0; v < vertex_count; ++v) region_colour(vertex_regions[v], &out[3 * v]);
  return out;
}

std::vector<uint32_t> RegionPairing::shared_ids_a(const uint32_t* vertex_regions, size_t vertex_count) const {
  return shared_ids(a_region, vertex_regions, vertex_count);
}

std::vector<uint32_t> RegionPairing::shared_ids_b(const uint32_t* vertex_regions, size_t vertex_count) const {
  return shared_ids(b_region, vertex_regions, vertex_count);
}

RegionPairing pair_regions(const std::vector<RegionLink>& links) {
  std::map<std::pair<uint32_t, uint32_t>, double> mass;
  for (const RegionLink& l : links)
    if (l.mass > 0 && std::isfinite(l.mass)) mass[{l.a, l.b}] += l.mass;
  std::vector<std::pair<double, std::pair<uint32_t, uint32_t>>> order;
  order.reserve(mass.size());
  for (const auto& [ab, m] : mass) order.push_back({m, ab});
  std::stable_sort(order.begin(), order.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  RegionPairing p;
  std::set<uint32_t> used_a, used_b;
  for (const auto& [m, ab] : order) {
    if (used_a.count(ab.first) || used_b.count(ab.second)) continue;
    used_a.insert(ab.first);
    used_b.insert(ab.second);
    p.a_region.push_back(ab.first);
    p.b_region.push_back(ab.second);
  }
  return p;
}

}  // namespace topomatch
