#include "synth/primitives.h"

#include "core/error.h"

#include <cmath>
#include <string>
#include <unordered_map>

namespace topomatch {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr uint64_t kMaxVertices = uint64_t{1} << 26;  // refuse absurd requests before allocating

using Tri = std::array<uint32_t, 3>;
using Pos = std::array<double, 3>;

void check_count(uint64_t vertices, const char* what) {
  if (vertices > kMaxVertices)
    fail(ErrorCode::kLimitExceeded, std::string(what) + ": too many vertices requested");
}

void check_positive(double x, const char* what) {
  if (!(x > 0.0) || !std::isfinite(x)) fail(ErrorCode::kInvalidArgument, std::string(what) + " must be positive");
}

// One latitude of a surface of revolution about z: its radius, height and the angular offset of
// its first vertex in units of a segment (0 or 0.5).
struct Ring {
  double rho;
  double z;
  double offset;
};

// Connects the rings in order (each strip oriented so that increasing angle x increasing ring
// index is the outward normal), optionally closing them with a pole below the first and above
// the last ring, or wrapping the last ring back onto the first (torus).
TriangleSoup revolve(const std::vector<Ring>& rings, uint32_t segments, const double* bottom_pole,
                     const double* top_pole, bool wrap) {
  TriangleSoup soup;
  const uint32_t n = segments;
  soup.positions.reserve(rings.size() * n + 2);
  for (const Ring& r : rings)
    for (uint32_t j = 0; j < n; ++j) {
      const double theta = 2.0 * kPi * (j + r.offset) / n;
      soup.positions.push_back({r.rho * std::cos(theta), r.rho * std::sin(theta), r.z});
    }
  auto id = [n](size_t ring, uint32_t j) { return static_cast<uint32_t>(ring * n + j % n); };
  const size_t strips = wrap ? rings.size() : rings.size() - 1;
  for (size_t k = 0; k < strips; ++k) {
    const size_t a = k, b = (k + 1) % rings.size();
    const double oa = rings[a].offset, ob = rings[b].offset;
    for (uint32_t j = 0; j < n; ++j) {
      if (ob > oa) {  // b_j lies between a_j and a_j+1
        soup.triangles.push_back({id(a, j), id(a, j + 1), id(b, j)});
        soup.triangles.push_back({id(a, j + 1), id(b, j + 1), id(b, j)});
      } else if (ob < oa) {  // b_j+1 lies between a_j and a_j+1
        soup.triangles.push_back({id(a, j), id(a, j + 1), id(b, j + 1)});
        soup.triangles.push_back({id(a, j), id(b, j + 1), id(b, j)});
      } else {  // aligned rings: split each quad along the same diagonal
        soup.triangles.push_back({id(a, j), id(a, j + 1), id(b, j + 1)});
        soup.triangles.push_back({id(a, j), id(b, j + 1), id(b, j)});
      }
    }
  }
  if (bottom_pole) {
    const uint32_t p = static_cast<uint32_t>(soup.positions.size());
    soup.positions.push_back({0.0, 0.0, *bottom_pole});
    for (uint32_t j = 0; j < n; ++j) soup.triangles.push_back({p, id(0, j + 1), id(0, j)});
  }
  if (top_pole) {
    const uint32_t p = static_cast<uint32_t>(soup.positions.size());
    soup.positions.push_back({0.0, 0.0, *top_pole});
    const size_t last = rings.size() - 1;
    for (uint32_t j = 0; j < n; ++j) soup.triangles.push_back({id(last, j), id(last, j + 1), p});
  }
  return soup;
}

double alternate(size_t k) { return (k % 2) ? 0.5 : 0.0; }

void append_tube(std::vector<Ring>& rings, double radius, double height, uint32_t bands) {
  for (uint32_t k = 0; k <= bands; ++k)
    rings.push_back({radius, -0.5 * height + height * k / bands, alternate(rings.size())});
}

void check_revolution(uint32_t segments, uint64_t ring_count, const char* what) {
  if (segments < 3) fail(ErrorCode::kInvalidArgument, std::string(what) + ": segments must be >= 3");
  check_count(ring_count * segments + 2, what);
}

// Flips faces whose normal points towards the origin (for convex shapes centred at the origin).
void orient_outward(TriangleSoup& soup) {
  for (Tri& t : soup.triangles) {
    const Pos& a = soup.positions[t[0]];
    const Pos& b = soup.positions[t[1]];
    const Pos& c = soup.positions[t[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double nx = u[1] * v[2] - u[2] * v[1], ny = u[2] * v[0] - u[0] * v[2], nz = u[0] * v[1] - u[1] * v[0];
    if (nx * (a[0] + b[0] + c[0]) + ny * (a[1] + b[1] + c[1]) + nz * (a[2] + b[2] + c[2]) < 0.0)
      std::swap(t[1], t[2]);
  }
}

}  // namespace

TriangleSoup icosphere(uint32_t subdivisions, double radius) {
  check_positive(radius, "icosphere radius");
  if (subdivisions > 9) fail(ErrorCode::kLimitExceeded, "icosphere: at most 9 subdivisions");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleSoup soup;
  soup.positions = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  soup.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                    {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  auto project = [radius](Pos& p) {
    const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (double& x : p) x *= radius / len;
  };
  for (Pos& p : soup.positions) project(p);
  orient_outward(soup);
  for (uint32_t s = 0; s < subdivisions; ++s) {
    std::unordered_map<uint64_t, uint32_t> midpoint;
    midpoint.reserve(soup.triangles.size() * 2);
    auto mid = [&](uint32_t a, uint32_t b) {
      const uint64_t key = (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      const Pos& pa = soup.positions[a];
      const Pos& pb = soup.positions[b];
      Pos m = {pa[0] + pb[0], pa[1] + pb[1], pa[2] + pb[2]};
      project(m);
      const uint32_t id = static_cast<uint32_t>(soup.positions.size());
      soup.positions.push_back(m);
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<Tri> next;
    next.reserve(soup.triangles.size() * 4);
    for (const Tri& f : soup.triangles) {
      const uint32_t ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    soup.triangles = std::move(next);
  }
  return soup;
}

TriangleSoup uv_sphere(uint32_t rings, uint32_t segments, double radius) {
  check_positive(radius, "uv_sphere radius");
  if (rings < 2) fail(ErrorCode::kInvalidArgument, "uv_sphere: rings must be >= 2");
  check_revolution(segments, rings, "uv_sphere");
  std::vector<Ring> profile;
  for (uint32_t k = 1; k < rings; ++k) {
    const double phi = kPi * k / rings;  // polar angle from the south pole
    profile.push_back({radius * std::sin(phi), -radius * std::cos(phi), 0.0});
  }
  const double south = -radius, north = radius;
  return revolve(profile, segments, &south, &north, false);
}

TriangleSoup open_cylinder(double radius, double height, uint32_t segments, uint32_t rings) {
  check_positive(radius, "open_cylinder radius");
  check_positive(height, "open_cylinder height");
  if (rings < 1) fail(ErrorCode::kInvalidArgument, "open_cylinder: rings must be >= 1");
  check_revolution(segments, uint64_t{rings} + 1, "open_cylinder");
  std::vector<Ring> profile;
  append_tube(profile, radius, height, rings);
  return revolve(profile, segments, nullptr, nullptr, false);
}

TriangleSoup capped_cylinder(double radius, double height, uint32_t segments, uint32_t rings,
                             uint32_t cap_rings) {
  check_positive(radius, "capped_cylinder radius");
  check_positive(height, "capped_cylinder height");
  if (rings < 1 || cap_rings < 1) fail(ErrorCode::kInvalidArgument, "capped_cylinder: rings must be >= 1");
  check_revolution(segments, uint64_t{rings} + 1 + 2 * uint64_t{cap_rings}, "capped_cylinder");
  std::vector<Ring> profile;
  for (uint32_t k = 1; k < cap_rings; ++k)
    profile.push_back({radius * k / cap_rings, -0.5 * height, alternate(profile.size())});
  append_tube(profile, radius, height, rings);
  for (uint32_t k = cap_rings - 1; k >= 1; --k)
    profile.push_back({radius * k / cap_rings, 0.5 * height, alternate(profile.size())});
  const double bottom = -0.5 * height, top = 0.5 * height;
  return revolve(profile, segments, &bottom, &top, false);
}

TriangleSoup capsule(double radius, double length, uint32_t segments, uint32_t rings,
                     uint32_t cap_rings) {
  check_positive(radius, "capsule radius");
  check_positive(length, "capsule length");
  if (rings < 1 || cap_rings < 1) fail(ErrorCode::kInvalidArgument, "capsule: rings must be >= 1");
  check_revolution(segments, uint64_t{rings} + 1 + 2 * uint64_t{cap_rings}, "capsule");
  std::vector<Ring> profile;
  for (uint32_t k = 1; k < cap_rings; ++k) {
    const double phi = 0.5 * kPi * k / cap_rings;  // angle from the bottom pole
    profile.push_back({radius * std::sin(phi), -0.5 * length - radius * std::cos(phi), alternate(profile.size())});
  }
  append_tube(profile, radius, length, rings);
  for (uint32_t k = cap_rings - 1; k >= 1; --k) {
    const double phi = 0.5 * kPi * k / cap_rings;
    profile.push_back({radius * std::sin(phi), 0.5 * length + radius * std::cos(phi), alternate(profile.size())});
  }
  const double bottom = -0.5 * length - radius, top = 0.5 * length + radius;
  return revolve(profile, segments, &bottom, &top, false);
}

TriangleSoup torus(double major_radius, double minor_radius, uint32_t major_segments,
                   uint32_t minor_segments) {
  check_positive(major_radius, "torus major radius");
  check_positive(minor_radius, "torus minor radius");
  if (!(minor_radius < major_radius)) fail(ErrorCode::kInvalidArgument, "torus: minor radius must be < major radius");
  if (minor_segments < 3) fail(ErrorCode::kInvalidArgument, "torus: minor_segments must be >= 3");
  check_revolution(major_segments, minor_segments, "torus");
  std::vector<Ring> profile;
  for (uint32_t k = 0; k < minor_segments; ++k) {
    const double phi = 2.0 * kPi * k / minor_segments;  // phi = 0 on the outer equator
    profile.push_back({major_radius + minor_radius * std::cos(phi), minor_radius * std::sin(phi), 0.0});
  }
  return revolve(profile, major_segments, nullptr, nullptr, true);
}

TriangleSoup tetrahedron(double radius) {
  check_positive(radius, "tetrahedron radius");
  const double s = radius / std::sqrt(3.0);
  TriangleSoup soup;
  soup.positions = {{s, s, s}, {s, -s, -s}, {-s, s, -s}, {-s, -s, s}};
  soup.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  orient_outward(soup);
  return soup;
}

TriangleSoup cube(double size, uint32_t subdivisions) {
  check_positive(size, "cube size");
  const uint32_t n = subdivisions;
  if (n < 1) fail(ErrorCode::kInvalidArgument, "cube: subdivisions must be >= 1");
  check_count(6 * (uint64_t{n} + 1) * (uint64_t{n} + 1), "cube");
  TriangleSoup soup;
  std::unordered_map<uint64_t, uint32_t> lattice;  // welds the shared edges of the six face grids
  auto vertex = [&](uint32_t i, uint32_t j, uint32_t k) {
    const uint64_t key = (uint64_t{i} << 42) | (uint64_t{j} << 21) | k;
    auto it = lattice.find(key);
    if (it != lattice.end()) return it->second;
    const uint32_t id = static_cast<uint32_t>(soup.positions.size());
    soup.positions.push_back({size * (double(i) / n - 0.5), size * (double(j) / n - 0.5), size * (double(k) / n - 0.5)});
    lattice.emplace(key, id);
    return id;
  };
  // Each face: the fixed axis and its value, then axes U, V with U x V = outward normal.
  struct FaceFrame {
    int fixed, u, v;
    uint32_t value;
  };
  const FaceFrame frames[6] = {{0, 2, 1, 0}, {0, 1, 2, n}, {1, 0, 2, 0}, {1, 2, 0, n}, {2, 1, 0, 0}, {2, 0, 1, n}};
  for (const FaceFrame& fr : frames)
    for (uint32_t a = 0; a < n; ++a)
      for (uint32_t b = 0; b < n; ++b) {
        auto at = [&](uint32_t du, uint32_t dv) {
          uint32_t c[3];
          c[fr.fixed] = fr.value;
          c[fr.u] = a + du;
          c[fr.v] = b + dv;
          return vertex(c[0], c[1], c[2]);
        };
        const uint32_t p00 = at(0, 0), p10 = at(1, 0), p11 = at(1, 1), p01 = at(0, 1);
        soup.triangles.push_back({p00, p10, p11});
        soup.triangles.push_back({p00, p11, p01});
      }
  return soup;
}

TriangleSoup grid_plane(double width, double height, uint32_t nx, uint32_t ny) {
  check_positive(width, "grid_plane width");
  check_positive(height, "grid_plane height");
  if (nx < 1 || ny < 1) fail(ErrorCode::kInvalidArgument, "grid_plane: nx and ny must be >= 1");
  check_count((uint64_t{nx} + 1) * (uint64_t{ny} + 1), "grid_plane");
  TriangleSoup soup;
  for (uint32_t j = 0; j <= ny; ++j)
    for (uint32_t i = 0; i <= nx; ++i)
      soup.positions.push_back({width * (double(i) / nx - 0.5), height * (double(j) / ny - 0.5), 0.0});
  auto id = [nx](uint32_t i, uint32_t j) { return j * (nx + 1) + i; };
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i) {
      soup.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      soup.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return soup;
}

}  // namespace topomatch
