// The thumbnail rasterizer (tools/report/rasterize.h): the silhouette of a unit cube against its
// analytic projection, occlusion by depth, colours and Lambert shading, the top-left fill rule on
// edges through sample centres, degenerate input, and its time on a 5k-vertex mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "core/error.h"
#include "report/rasterize.h"
#include "support/error_code.h"

namespace topomatch {
namespace {

using testing::code_of;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

struct Mesh {
  std::vector<double> positions;
  std::vector<uint32_t> indices;
  std::vector<uint8_t> colours;
  RasterMesh view() const {
    RasterMesh m;
    m.positions = positions.data();
    m.vertex_count = positions.size() / 3;
    m.indices = indices.data();
    m.index_count = indices.size();
    m.colours = colours.empty() ? nullptr : colours.data();
    return m;
  }
  uint32_t add_vertex(double x, double y, double z) {
    positions.insert(positions.end(), {x, y, z});
    return static_cast<uint32_t>(positions.size() / 3 - 1);
  }
  // A quad (a, b, c, d counter-clockwise seen from its front) as two triangles.
  void add_quad(uint32_t a, uint32_t b, uint32_t c, uint32_t d) { indices.insert(indices.end(), {a, b, c, a, c, d}); }
};

// The unit cube [0, 1]^3, outward counter-clockwise triangles.
Mesh unit_cube() {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.add_vertex(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  m.add_quad(0, 2, 3, 1);  // z = 0
  m.add_quad(4, 5, 7, 6);  // z = 1
  m.add_quad(0, 1, 5, 4);  // y = 0
  m.add_quad(2, 6, 7, 3);  // y = 1
  m.add_quad(0, 4, 6, 2);  // x = 0
  m.add_quad(1, 3, 7, 5);  // x = 1
  return m;
}

// A UV sphere of rings x segments vertices (poles included as rings of one vertex each).
Mesh uv_sphere(int rings, int segments) {
  Mesh m;
  const double pi = std::acos(-1.0);
  m.add_vertex(0, 1, 0);
  for (int r = 1; r < rings - 1; ++r) {
    const double th = pi * r / (rings - 1);
    for (int s = 0; s < segments; ++s) {
      const double ph = 2 * pi * s / segments;
      m.add_vertex(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
    }
  }
  const uint32_t south = m.add_vertex(0, -1, 0);
  const auto at = [&](int r, int s) { return static_cast<uint32_t>(1 + (r - 1) * segments + (s % segments)); };
  for (int s = 0; s < segments; ++s) m.indices.insert(m.indices.end(), {0, at(1, s + 1), at(1, s)});
  for (int r = 1; r < rings - 2; ++r)
    for (int s = 0; s < segments; ++s) m.add_quad(at(r, s), at(r, s + 1), at(r + 1, s + 1), at(r + 1, s));
  for (int s = 0; s < segments; ++s) m.indices.insert(m.indices.end(), {south, at(rings - 2, s), at(rings - 2, s + 1)});
  return m;
}

const uint8_t* pixel(const RasterImage& im, uint32_t x, uint32_t y) {
  return &im.pixels[(size_t(y) * im.width + x) * im.channels];
}

bool is_background(const RasterImage& im, uint32_t x, uint32_t y, const RasterizeOptions& o) {
  const uint8_t* p = pixel(im, x, y);
  return p[0] == o.background[0] && p[1] == o.background[1] && p[2] == o.background[2];
}

// Signed distance (pixels) of q from the convex hull of pts, negative inside.
double hull_distance(std::vector<std::pair<double, double>> pts, double qx, double qy) {
  std::sort(pts.begin(), pts.end());
  const auto turn = [](auto o, auto a, auto b) {
    return (a.first - o.first) * (b.second - o.second) - (a.second - o.second) * (b.first - o.first);
  };
  std::vector<std::pair<double, double>> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {  // Andrew's monotone chain
    while (k >= 2 && turn(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && turn(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  double inside = -HUGE_VAL, outside = HUGE_VAL;
  bool in = true;
  for (size_t i = 0; i < h.size(); ++i) {
    const auto a = h[i], b = h[(i + 1) % h.size()];
    const double ex = b.first - a.first, ey = b.second - a.second, len = std::hypot(ex, ey);
    const double side = (ex * (qy - a.second) - ey * (qx - a.first)) / len;  // > 0 left of a->b
    inside = std::max(inside, -side);
    const double t = std::clamp(((qx - a.first) * ex + (qy - a.second) * ey) / (len * len), 0.0, 1.0);
    outside = std::min(outside, std::hypot(qx - a.first - t * ex, qy - a.second - t * ey));
    if (side < 0) in = false;
  }
  return in ? inside : outside;
}

TEST(Rasterize, cube_covers_its_projected_area) {
  const Mesh cube = unit_cube();
  RasterizeOptions o;
  o.alpha = true;
  o.supersample = 4;
  o.background[3] = 0;
  const RasterImage im = rasterize(cube.view(), o);
  ASSERT_EQ(im.channels, 4u);
  EXPECT_EQ(im.triangles_drawn, 12u);  // back faces are drawn too by default, hidden by the z-buffer
  double covered = 0;
  for (uint32_t y = 0; y < im.height; ++y)
    for (uint32_t x = 0; x < im.width; ++x) covered += pixel(im, x, y)[3] / 255.0;
  // A unit cube seen along the unit vector d covers |dx| + |dy| + |dz| (each face times its cosine).
  double d[3] = {o.view_direction[0], o.view_direction[1], o.view_direction[2]};
  const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const double area = (std::abs(d[0]) + std::abs(d[1]) + std::abs(d[2])) / n;
  const double expected = area * im.view.scale * im.view.scale;
  EXPECT_GT(expected, 0.3 * 160 * 160);  // the fit makes it large
  EXPECT_NEAR(covered, expected, 0.005 * expected);
}

TEST(Rasterize, cube_silhouette_is_where_its_corners_project) {
  const Mesh cube = unit_cube();
  RasterizeOptions o;
  o.supersample = 1;
  const RasterImage im = rasterize(cube.view(), o);
  std::vector<std::pair<double, double>> corners;
  for (int i = 0; i < 8; ++i) {
    double x, y;
    im.view.to_image(&cube.positions[3 * i], &x, &y);
    EXPECT_GE(x, 0);
    EXPECT_LE(x, 160);
    corners.push_back({x, y});
  }
  size_t inside = 0, outside = 0, sum_x = 0, sum_y = 0, covered = 0;
  for (uint32_t y = 0; y < im.height; ++y) {
    for (uint32_t x = 0; x < im.width; ++x) {
      const double dist = hull_distance(corners, x + 0.5, y + 0.5);
      const bool bg = is_background(im, x, y, o);
      if (dist < -0.01) {
        EXPECT_FALSE(bg) << "pixel " << x << "," << y << " inside by " << -dist;
        ++inside;
      } else if (dist > 0.01) {
        EXPECT_TRUE(bg) << "pixel " << x << "," << y << " outside by " << dist;
        ++outside;
      }
      if (!bg) sum_x += x, sum_y += y, ++covered;
    }
  }
  EXPECT_GT(inside, 8000u);
  EXPECT_GT(outside, 8000u);
  // The fit centres the silhouette's box; the cube's silhouette is symmetric about its centre.
  EXPECT_NEAR(double(sum_x) / covered + 0.5, 80.0, 0.5);
  EXPECT_NEAR(double(sum_y) / covered + 0.5, 80.0, 0.5);
}

// Two axis-aligned squares seen along +z: a large far one (green) and a small near one (red).
Mesh two_squares(bool near_first) {
  Mesh m;
  const auto square = [&](double lo, double hi, double z, uint8_t r, uint8_t g) {
    const uint32_t a = m.add_vertex(lo, lo, z), b = m.add_vertex(hi, lo, z), c = m.add_vertex(hi, hi, z),
                   d = m.add_vertex(lo, hi, z);
    for (int k = 0; k < 4; ++k) m.colours.insert(m.colours.end(), {r, g, 0});
    m.add_quad(a, b, c, d);
  };
  if (near_first) {
    square(3, 7, 1, 255, 0);
    square(0, 10, 0, 0, 255);
  } else {
    square(0, 10, 0, 0, 255);
    square(3, 7, 1, 255, 0);
  }
  return m;
}

RasterizeOptions unlit_front_view() {
  RasterizeOptions o;
  o.view_direction[0] = 0, o.view_direction[1] = 0, o.view_direction[2] = 1;
  o.ambient = 1, o.diffuse = 0;  // colours exactly as given
  o.margin = 0;
  o.supersample = 1;
  o.width = o.height = 10;
  return o;
}

TEST(Rasterize, nearer_triangles_occlude_farther_ones_in_either_order) {
  for (bool near_first : {true, false}) {
    const RasterImage im = rasterize(two_squares(near_first).view(), unlit_front_view());
    const uint8_t* centre = pixel(im, 5, 5);
    EXPECT_EQ(centre[0], 255) << near_first;
    EXPECT_EQ(centre[1], 0) << near_first;
    const uint8_t* corner = pixel(im, 0, 0);
    EXPECT_EQ(corner[0], 0) << near_first;
    EXPECT_EQ(corner[1], 255) << near_first;
  }
}

TEST(Rasterize, edges_through_sample_centres_follow_the_top_left_rule) {
  // With margin 0 and a 10-unit square in a 10 x 10 image a unit is a pixel, so the near square
  // [2.5, 6.5]^2 has its edges through pixel centres: the left and top edges' centres are in, the
  // right and bottom edges' out, 4 x 4 pixels (5 x 5 if every edge counted, 3 x 3 if none did),
  // and its diagonal, shared by its two triangles, colours each pixel on it once.
  Mesh m;
  const auto square = [&](double lo, double hi, double z, uint8_t r) {
    const uint32_t a = m.add_vertex(lo, lo, z), b = m.add_vertex(hi, lo, z), c = m.add_vertex(hi, hi, z),
                   d = m.add_vertex(lo, hi, z);
    for (int k = 0; k < 4; ++k) m.colours.insert(m.colours.end(), {r, 0, 0});
    m.add_quad(a, b, c, d);
  };
  square(0, 10, 0, 10);
  square(2.5, 6.5, 1, 200);
  const RasterImage im = rasterize(m.view(), unlit_front_view());
  int near = 0;
  for (uint32_t y = 0; y < 10; ++y)
    for (uint32_t x = 0; x < 10; ++x)
      if (pixel(im, x, y)[0] == 200) {
        ++near;
        EXPECT_TRUE(x >= 2 && x <= 5 && y >= 3 && y <= 6) << x << "," << y;  // image y = 10 - model y
      }
  EXPECT_EQ(near, 16);
}

TEST(Rasterize, vertex_colours_come_through_and_interpolate) {
  Mesh m;
  const uint32_t a = m.add_vertex(0, 0, 0), b = m.add_vertex(1, 0, 0), c = m.add_vertex(1, 1, 0),
                 d = m.add_vertex(0, 1, 0);
  m.add_quad(a, b, c, d);
  m.colours = {255, 0, 0, 255, 0, 0, 0, 0, 255, 0, 0, 255};  // red along y = 0, blue along y = 1
  RasterizeOptions o = unlit_front_view();
  o.width = o.height = 64;
  const RasterImage im = rasterize(m.view(), o);
  // Row 0 (top, y near 1) is nearly blue, the last row nearly red, the middle half and half.
  EXPECT_GT(pixel(im, 32, 0)[2], 245);
  EXPECT_LT(pixel(im, 32, 0)[0], 10);
  EXPECT_GT(pixel(im, 32, 63)[0], 245);
  EXPECT_NEAR(pixel(im, 32, 32)[0], 130, 1);  // model y = 1 - 32.5 / 64: blue's weight 0.492
  EXPECT_NEAR(pixel(im, 32, 32)[2], 126, 1);
  EXPECT_EQ(pixel(im, 32, 32)[1], 0);

  // Without interpolation each triangle takes the colour most of its corners have.
  o.interpolate_colours = false;
  const RasterImage flat = rasterize(m.view(), o);
  for (uint32_t y = 0; y < 64; ++y)
    for (uint32_t x = 0; x < 64; ++x) {
      const uint8_t* p = pixel(flat, x, y);
      EXPECT_TRUE((p[0] == 255 && p[2] == 0) || (p[0] == 0 && p[2] == 255)) << x << "," << y;
    }
}

TEST(Rasterize, lambert_shading_follows_the_cosine_to_the_headlight) {
  // A square tilted by 60 degrees about x, seen along +z: cos = 1/2.
  Mesh m;
  const double c = 0.5, s = std::sqrt(3.0) / 2;
  const uint32_t a = m.add_vertex(0, 0, 0), b = m.add_vertex(1, 0, 0), p = m.add_vertex(1, c, s),
                 q = m.add_vertex(0, c, s);
  m.add_quad(a, b, p, q);
  RasterizeOptions o = unlit_front_view();
  o.width = o.height = 32;
  o.ambient = 0.2, o.diffuse = 0.8;
  o.base_colour[0] = o.base_colour[1] = o.base_colour[2] = 200;
  for (Shading shading : {Shading::kFlat, Shading::kGouraud}) {
    o.shading = shading;
    const RasterImage im = rasterize(m.view(), o);
    EXPECT_EQ(pixel(im, 16, 16)[0], 120);  // 200 x (0.2 + 0.8 x 0.5)
  }
  o.view_direction[1] = -s, o.view_direction[2] = c;  // along its normal: full light
  const RasterImage lit = rasterize(m.view(), o);
  EXPECT_EQ(pixel(lit, 16, 16)[0], 200);
}

TEST(Rasterize, back_faces_can_be_culled) {
  Mesh m;
  m.add_vertex(0, 0, 0), m.add_vertex(0, 1, 0), m.add_vertex(1, 0, 0);  // clockwise seen from +z: facing away
  m.indices = {0, 1, 2};
  RasterizeOptions o = unlit_front_view();
  EXPECT_EQ(rasterize(m.view(), o).triangles_drawn, 1u);
  o.back_faces = false;
  const RasterImage im = rasterize(m.view(), o);
  EXPECT_EQ(im.triangles_drawn, 0u);
  for (uint32_t y = 0; y < im.height; ++y)
    for (uint32_t x = 0; x < im.width; ++x) EXPECT_TRUE(is_background(im, x, y, o));
}

bool blank(const RasterImage& im, const RasterizeOptions& o) {
  for (uint32_t y = 0; y < im.height; ++y)
    for (uint32_t x = 0; x < im.width; ++x)
      if (!is_background(im, x, y, o)) return false;
  return true;
}

TEST(Rasterize, degenerate_input_gives_a_blank_image) {
  RasterizeOptions o;
  o.background[0] = 12, o.background[1] = 34, o.background[2] = 56;
  const RasterImage empty = rasterize(RasterMesh{}, o);
  EXPECT_EQ(empty.pixels.size(), 160u * 160u * 3u);
  EXPECT_TRUE(blank(empty, o));
  EXPECT_EQ(empty.view.scale, 0);

  Mesh point;  // a zero-size box: every corner the same
  for (int k = 0; k < 3; ++k) point.add_vertex(1, 2, 3);
  point.indices = {0, 1, 2};
  EXPECT_TRUE(blank(rasterize(point.view(), o), o));

  Mesh cube = unit_cube();  // NaN and infinite corners: their triangles are skipped, the others drawn
  const double nan = std::numeric_limits<double>::quiet_NaN();
  cube.positions[3 * 7] = nan;
  const RasterImage holed = rasterize(cube.view(), o);
  EXPECT_FALSE(blank(holed, o));
  EXPECT_LT(holed.triangles_drawn, 12u);
  for (double& v : cube.positions) v = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(blank(rasterize(cube.view(), o), o));

  Mesh edge_on;  // a flat square seen exactly edge-on
  const uint32_t a = edge_on.add_vertex(0, 0, 0), b = edge_on.add_vertex(1, 0, 0), c = edge_on.add_vertex(1, 1, 0),
                 d = edge_on.add_vertex(0, 1, 0);
  edge_on.add_quad(a, b, c, d);
  RasterizeOptions side = o;
  side.view_direction[0] = 1, side.view_direction[1] = 0, side.view_direction[2] = 0;
  EXPECT_TRUE(blank(rasterize(edge_on.view(), side), side));
  side.view_direction[0] = 0, side.view_direction[1] = 1;  // along up: another up axis is taken
  EXPECT_FALSE(blank(rasterize(unit_cube().view(), side), side));
}

TEST(Rasterize, refuses_malformed_input_and_options) {
  const Mesh cube = unit_cube();
  RasterMesh m = cube.view();
  m.index_count = 35;
  EXPECT_EQ(code_of([&] { rasterize(m); }), ErrorCode::kInvalidArgument);
  std::vector<uint32_t> bad = cube.indices;
  bad[5] = 8;
  m = cube.view();
  m.indices = bad.data();
  EXPECT_EQ(code_of([&] { rasterize(m); }), ErrorCode::kInvalidArgument);
  m = cube.view();
  m.positions = nullptr;
  EXPECT_EQ(code_of([&] { rasterize(m); }), ErrorCode::kInvalidArgument);
  m = cube.view();
  m.indices = nullptr;
  EXPECT_EQ(code_of([&] { rasterize(m); }), ErrorCode::kInvalidArgument);

  const auto refused = [&](auto change) {
    RasterizeOptions o;
    change(o);
    return code_of([&] { rasterize(cube.view(), o); });
  };
  EXPECT_EQ(refused([](RasterizeOptions& o) { o.width = 0; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(refused([](RasterizeOptions& o) { o.supersample = 0; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(refused([](RasterizeOptions& o) { o.supersample = 9; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(refused([](RasterizeOptions& o) { o.width = o.height = 8192; }), ErrorCode::kLimitExceeded);
  EXPECT_EQ(refused([](RasterizeOptions& o) { o.view_direction[0] = o.view_direction[1] = o.view_direction[2] = 0; }),
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(refused([](RasterizeOptions& o) { o.view_direction[1] = std::nan(""); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(refused([](RasterizeOptions& o) { o.margin = 0.5; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(refused([](RasterizeOptions& o) { o.ambient = -1; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(refused([](RasterizeOptions&) {}), static_cast<ErrorCode>(0));
}

TEST(Rasterize, draws_a_5k_vertex_mesh_at_160_pixels_quickly) {
  const Mesh sphere = uv_sphere(52, 98);  // 2 + 50 x 98 = 4902 vertices, 9604 triangles
  ASSERT_GT(sphere.positions.size() / 3, 4900u);
  RasterizeOptions o;  // 160 x 160, 2 x 2 samples a pixel
  o.alpha = true;
  o.background[3] = 0;
  RasterImage im = rasterize(sphere.view(), o);
  const int runs = 20;
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < runs; ++r) im = rasterize(sphere.view(), o);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / runs;
  std::printf("rasterize: %zu vertices, %zu triangles at %ux%u with %ux%u samples: %.2f ms\n",
              sphere.positions.size() / 3, sphere.indices.size() / 3, o.width, o.height, o.supersample, o.supersample,
              ms);
  // A sphere of radius 1 covers pi r^2 in pixels, r = scale.
  double covered = 0;
  for (uint32_t y = 0; y < im.height; ++y)
    for (uint32_t x = 0; x < im.width; ++x) covered += pixel(im, x, y)[3] / 255.0;
  const double expected = std::acos(-1.0) * im.view.scale * im.view.scale;
  EXPECT_NEAR(covered, expected, 0.01 * expected);
#ifdef NDEBUG
  if (!kSanitized) {
    EXPECT_LT(ms, 50.0);
  }
#endif
  (void)kSanitized;
}

}  // namespace
}  // namespace topomatch
