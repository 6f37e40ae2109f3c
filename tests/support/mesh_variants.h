// Copies of a triangle soup for invariance tests: a rigid motion with uniform scale, and a
// re-tessellation (every triangle split into four at its edge midpoints).
#pragma once

#include "io/triangle_soup.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace topomatch::testing {

// Rotation by `angle` about y and then about x, scale, translation.
inline TriangleSoup moved_and_scaled(const TriangleSoup& s, double angle = 1.1, double scale = 3.0) {
  TriangleSoup t = s;
  const double c = std::cos(angle), sn = std::sin(angle);
  for (auto& p : t.positions) {
    const double x = c * p[0] - sn * p[2], z = sn * p[0] + c * p[2];
    const double y = c * p[1] - sn * z, z2 = sn * p[1] + c * z;
    p = {scale * x + 5, scale * y - 2, scale * z2 + 1};
  }
  return t;
}

inline TriangleSoup subdivided(const TriangleSoup& s) {
  TriangleSoup sub = s;
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
  auto midpoint = [&](uint32_t a, uint32_t b) {
    const auto key = std::minmax(a, b);
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    const auto p = sub.positions[a], q = sub.positions[b];
    sub.positions.push_back({(p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2});
    return mid[key] = static_cast<uint32_t>(sub.positions.size() - 1);
  };
  sub.triangles.clear();
  for (const auto& t : s.triangles) {
    const uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    sub.triangles.push_back({t[0], ab, ca});
    sub.triangles.push_back({ab, t[1], bc});
    sub.triangles.push_back({ca, bc, t[2]});
    sub.triangles.push_back({ab, bc, ca});
  }
  return sub;
}

}  // namespace topomatch::testing
