#include "report/rasterize.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace topomatch {
namespace {

constexpr uint32_t kMaxSide = 8192;
constexpr uint64_t kMaxSamples = 1ull << 24;
constexpr int kSubpixelBits = 8;  // vertices snapped to 1/256 of a sample, so edge tests are exact
constexpr int64_t kOne = int64_t{1} << kSubpixelBits;

double dot(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

void cross(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

bool normalise(double v[3]) {
  const double n = std::sqrt(dot(v, v));
  if (!(n > 0) || !std::isfinite(n)) return false;
  for (int k = 0; k < 3; ++k) v[k] /= n;
  return true;
}

bool finite3(const double v[3]) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

void check_options(const RasterizeOptions& o) {
  const auto bad = [](const std::string& what) { fail(ErrorCode::kInvalidArgument, "rasterize: " + what); };
  if (o.width < 1 || o.width > kMaxSide || o.height < 1 || o.height > kMaxSide)
    bad("width and height must be in [1, " + std::to_string(kMaxSide) + "]");
  if (o.supersample < 1 || o.supersample > 8) bad("supersample must be in [1, 8]");
  const uint64_t samples = uint64_t{o.width} * o.height * o.supersample * o.supersample;
  if (samples > kMaxSamples)
    fail(ErrorCode::kLimitExceeded, "rasterize: width x height x supersample^2 = " + std::to_string(samples) +
                                        " samples, above the limit of " + std::to_string(kMaxSamples));
  if (!finite3(o.view_direction) || dot(o.view_direction, o.view_direction) == 0)
    bad("view_direction must be finite and non-zero");
  if (!finite3(o.up)) bad("up must be finite");
  if (!(o.margin >= 0 && o.margin <= 0.45)) bad("margin must be in [0, 0.45]");
  if (!(o.ambient >= 0 && std::isfinite(o.ambient)) || !(o.diffuse >= 0 && std::isfinite(o.diffuse)))
    bad("ambient and diffuse must be finite and >= 0");
  if (o.shading != Shading::kFlat && o.shading != Shading::kGouraud) bad("shading must be kFlat or kGouraud");
}

void check_mesh(const RasterMesh& m) {
  const auto bad = [](const std::string& what) { fail(ErrorCode::kInvalidArgument, "rasterize: " + what); };
  if (m.index_count % 3 != 0) bad("index_count " + std::to_string(m.index_count) + " is not a multiple of 3");
  if (m.vertex_count > 0 && !m.positions) bad("positions is null with " + std::to_string(m.vertex_count) + " vertices");
  if (m.index_count > 0 && !m.indices) bad("indices is null with index_count " + std::to_string(m.index_count));
  for (size_t i = 0; i < m.index_count; ++i)
    if (m.indices[i] >= m.vertex_count)
      bad("index " + std::to_string(m.indices[i]) + " at position " + std::to_string(i) + " is not below the " +
          std::to_string(m.vertex_count) + " vertices");
}

// The image-plane basis: toward the viewer, right and up (right-handed: right x up = toward).
void view_basis(const RasterizeOptions& o, RasterView& v) {
  for (int k = 0; k < 3; ++k) v.toward[k] = o.view_direction[k];
  normalise(v.toward);
  double up[3] = {o.up[0], o.up[1], o.up[2]};
  const double along = dot(up, v.toward);
  for (int k = 0; k < 3; ++k) up[k] -= along * v.toward[k];
  if (!normalise(up) || std::abs(along) > 0.999999 * std::sqrt(dot(o.up, o.up))) {
    // up is (nearly) parallel to the view: take the coordinate axis least aligned with it.
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(v.toward[k]) < std::abs(v.toward[axis])) axis = k;
    up[0] = up[1] = up[2] = 0;
    up[axis] = 1;
    const double a = dot(up, v.toward);
    for (int k = 0; k < 3; ++k) up[k] -= a * v.toward[k];
    normalise(up);
  }
  for (int k = 0; k < 3; ++k) v.up[k] = up[k];
  cross(v.up, v.toward, v.right);
  normalise(v.right);
}

int64_t floor_div(int64_t a, int64_t b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}
int64_t ceil_div(int64_t a, int64_t b) {
  return -floor_div(-a, b);
}

// E(a, b, p) = cross(b - a, p - a) in image coordinates (y down): > 0 inside a triangle of positive area.
struct Edge {
  int64_t step_x, step_y, row;  // value at the first sample of the first row, increments per sample
  int64_t bias;                 // 1 on a top or left edge (a sample exactly on it is inside), else 0
};

Edge make_edge(int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t px, int64_t py) {
  const int64_t dx = bx - ax, dy = by - ay;
  Edge e;
  e.row = dx * (py - ay) - dy * (px - ax);
  e.step_x = -dy * kOne;
  e.step_y = dx * kOne;
  // Top-left rule: a top edge is horizontal with the interior below (dx > 0), a left edge has the
  // interior to its right (dy < 0); samples on them belong to this triangle, on the others to the neighbour.
  e.bias = (dy < 0 || (dy == 0 && dx > 0)) ? 1 : 0;
  return e;
}

}  // namespace

void RasterView::to_image(const double p[3], double* x, double* y) const {
  const double d[3] = {p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]};
  *x = offset_x + scale * dot(d, right);
  *y = offset_y - scale * dot(d, up);
}

RasterImage rasterize(const RasterMesh& mesh, const RasterizeOptions& options) {
  check_options(options);
  check_mesh(mesh);
  const RasterizeOptions& o = options;
  const uint32_t s = o.supersample;
  const int64_t sw = int64_t{o.width} * s, sh = int64_t{o.height} * s;
  const size_t triangle_count = mesh.index_count / 3;
  const uint32_t* idx = mesh.indices;
  const double* pos = mesh.positions;

  RasterImage image;
  image.width = o.width;
  image.height = o.height;
  image.channels = o.alpha ? 4 : 3;
  view_basis(o, image.view);
  RasterView& view = image.view;

  // Triangles with three finite corners are drawn; the fit takes their corners only.
  std::vector<uint8_t> usable(triangle_count, 0);
  std::vector<uint8_t> used(mesh.vertex_count, 0);
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (size_t t = 0; t < triangle_count; ++t) {
    bool ok = true;
    for (int c = 0; c < 3; ++c) ok = ok && finite3(pos + 3 * size_t{idx[3 * t + c]});
    if (!ok) continue;
    usable[t] = 1;
    for (int c = 0; c < 3; ++c) {
      const uint32_t v = idx[3 * t + c];
      if (used[v]) continue;
      used[v] = 1;
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], pos[3 * size_t{v} + k]);
        hi[k] = std::max(hi[k], pos[3 * size_t{v} + k]);
      }
    }
  }

  const uint8_t* bg = o.background;
  std::vector<uint8_t> sample_rgb(size_t(sw * sh) * 3);
  std::vector<float> depth(size_t(sw * sh), -std::numeric_limits<float>::infinity());

  bool any = lo[0] <= hi[0];
  if (any) {
    for (int k = 0; k < 3; ++k) view.origin[k] = 0.5 * (lo[k] + hi[k]);
    double umin = HUGE_VAL, umax = -HUGE_VAL, vmin = HUGE_VAL, vmax = -HUGE_VAL;
    for (size_t v = 0; v < mesh.vertex_count; ++v) {
      if (!used[v]) continue;
      const double d[3] = {pos[3 * v] - view.origin[0], pos[3 * v + 1] - view.origin[1],
                           pos[3 * v + 2] - view.origin[2]};
      const double u = dot(d, view.right), w = dot(d, view.up);
      umin = std::min(umin, u), umax = std::max(umax, u);
      vmin = std::min(vmin, w), vmax = std::max(vmax, w);
    }
    const double fx = o.width * (1 - 2 * o.margin), fy = o.height * (1 - 2 * o.margin);
    const double ex = umax - umin, ey = vmax - vmin;
    double scale = HUGE_VAL;
    if (ex > 0) scale = std::min(scale, fx / ex);
    if (ey > 0) scale = std::min(scale, fy / ey);
    if (!(scale < HUGE_VAL) || !(scale > 0)) {
      any = false;  // every corner projects onto one point: nothing has an area on screen
    } else {
      view.scale = scale;
      view.offset_x = 0.5 * o.width - scale * 0.5 * (umin + umax);
      view.offset_y = 0.5 * o.height + scale * 0.5 * (vmin + vmax);
    }
  }

  if (any) {
    // Normals: per triangle (flat), or area-weighted per vertex (Gouraud).
    std::vector<double> face_normal(3 * triangle_count, 0.0);
    std::vector<double> vertex_normal(o.shading == Shading::kGouraud ? 3 * mesh.vertex_count : 0, 0.0);
    for (size_t t = 0; t < triangle_count; ++t) {
      if (!usable[t]) continue;
      const double* a = pos + 3 * size_t{idx[3 * t]};
      const double* b = pos + 3 * size_t{idx[3 * t + 1]};
      const double* c = pos + 3 * size_t{idx[3 * t + 2]};
      const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      const double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      double* n = &face_normal[3 * t];
      cross(e1, e2, n);
      if (!vertex_normal.empty())
        for (int k = 0; k < 3; ++k)
          for (int j = 0; j < 3; ++j) vertex_normal[3 * size_t{idx[3 * t + k]} + j] += n[j];
      normalise(n);
    }
    std::vector<float> vertex_light;
    if (!vertex_normal.empty()) {
      vertex_light.assign(mesh.vertex_count, 0.f);
      for (size_t v = 0; v < mesh.vertex_count; ++v) {
        if (!used[v]) continue;
        double* n = &vertex_normal[3 * v];
        const double cosine = normalise(n) ? std::abs(dot(n, view.toward)) : 0.0;
        vertex_light[v] = static_cast<float>(o.ambient + o.diffuse * cosine);
      }
    }

    const double sub = double(s) * double(kOne);  // fixed-point units per output pixel
    for (size_t t = 0; t < triangle_count; ++t) {
      if (!usable[t]) continue;
      uint32_t vi[3] = {idx[3 * t], idx[3 * t + 1], idx[3 * t + 2]};
      int64_t fx[3], fy[3];
      double z[3];
      bool ok = true;
      for (int c = 0; c < 3; ++c) {
        const double* p = pos + 3 * size_t{vi[c]};
        double x, y;
        view.to_image(p, &x, &y);
        const double d[3] = {p[0] - view.origin[0], p[1] - view.origin[1], p[2] - view.origin[2]};
        z[c] = dot(d, view.toward);
        x *= sub, y *= sub;
        // The fit keeps corners inside the image; anything far outside is an overflow, skipped.
        if (!(std::abs(x) < 1e12 && std::abs(y) < 1e12 && std::isfinite(z[c]))) ok = false;
        fx[c] = std::llround(x);
        fy[c] = std::llround(y);
      }
      if (!ok) continue;
      int64_t area = (fx[1] - fx[0]) * (fy[2] - fy[0]) - (fy[1] - fy[0]) * (fx[2] - fx[0]);
      if (area == 0) continue;
      // On screen (y down) a triangle wound counter-clockwise around its normal towards the viewer
      // has a negative area: that is the front.
      if (area > 0 && !o.back_faces) continue;
      if (area < 0) {
        std::swap(vi[1], vi[2]);
        std::swap(fx[1], fx[2]);
        std::swap(fy[1], fy[2]);
        std::swap(z[1], z[2]);
        area = -area;
      }
      ++image.triangles_drawn;

      // Sample (i, j) sits at ((i + 1/2), (j + 1/2)) samples, i.e. i * kOne + kOne / 2.
      const int64_t half = kOne / 2;
      int64_t i0 = ceil_div(std::min({fx[0], fx[1], fx[2]}) - half, kOne);
      int64_t i1 = floor_div(std::max({fx[0], fx[1], fx[2]}) - half, kOne);
      int64_t j0 = ceil_div(std::min({fy[0], fy[1], fy[2]}) - half, kOne);
      int64_t j1 = floor_div(std::max({fy[0], fy[1], fy[2]}) - half, kOne);
      i0 = std::max<int64_t>(i0, 0), j0 = std::max<int64_t>(j0, 0);
      i1 = std::min<int64_t>(i1, sw - 1), j1 = std::min<int64_t>(j1, sh - 1);
      if (i0 > i1 || j0 > j1) continue;

      const int64_t px = i0 * kOne + half, py = j0 * kOne + half;
      // e[k] is the edge opposite corner k, so e[k] / area is corner k's barycentric weight.
      Edge e[3] = {make_edge(fx[1], fy[1], fx[2], fy[2], px, py), make_edge(fx[2], fy[2], fx[0], fy[0], px, py),
                   make_edge(fx[0], fy[0], fx[1], fy[1], px, py)};

      // Colour at the corners (already lit for Gouraud) and the face's light (flat).
      float rgb[3][3], light[3];
      uint8_t majority[3];
      const uint8_t* cols = mesh.colours;
      for (int c = 0; c < 3; ++c) {
        const uint8_t* src = cols ? cols + 3 * size_t{vi[c]} : o.base_colour;
        for (int k = 0; k < 3; ++k) rgb[c][k] = src[k];
        light[c] = vertex_light.empty()
                       ? static_cast<float>(o.ambient + o.diffuse * std::abs(dot(&face_normal[3 * t], view.toward)))
                       : vertex_light[vi[c]];
      }
      const bool flat_colour = !o.interpolate_colours || !cols;
      if (flat_colour) {
        // The colour two corners share (the region most of the triangle is in), else the first.
        int pick = 0;
        if (cols && std::equal(rgb[1], rgb[1] + 3, rgb[2])) pick = 1;
        for (int k = 0; k < 3; ++k) majority[k] = static_cast<uint8_t>(rgb[pick][k]);
      }
      const double inv_area = 1.0 / double(area);

      for (int64_t j = j0; j <= j1; ++j) {
        int64_t w0 = e[0].row, w1 = e[1].row, w2 = e[2].row;
        for (int64_t i = i0; i <= i1; ++i) {
          if ((w0 + e[0].bias > 0) & (w1 + e[1].bias > 0) & (w2 + e[2].bias > 0)) {
            const double l0 = double(w0) * inv_area, l1 = double(w1) * inv_area, l2 = 1.0 - l0 - l1;
            const float zz = static_cast<float>(l0 * z[0] + l1 * z[1] + l2 * z[2]);
            const size_t at = size_t(j * sw + i);
            if (zz > depth[at]) {
              depth[at] = zz;
              const float lit = static_cast<float>(l0 * light[0] + l1 * light[1] + l2 * light[2]);
              for (int k = 0; k < 3; ++k) {
                const float base = flat_colour ? float(majority[k])
                                               : static_cast<float>(l0 * rgb[0][k] + l1 * rgb[1][k] + l2 * rgb[2][k]);
                sample_rgb[3 * at + k] = static_cast<uint8_t>(std::min(255.f, std::max(0.f, base * lit + 0.5f)));
              }
            }
          }
          w0 += e[0].step_x, w1 += e[1].step_x, w2 += e[2].step_x;
        }
        e[0].row += e[0].step_y, e[1].row += e[1].step_y, e[2].row += e[2].step_y;
      }
    }
  }

  // Resolve: the box filter over each pixel's s x s samples, with alpha premultiplied so a
  // transparent background does not bleed its colour into the edges.
  image.pixels.assign(size_t(o.width) * o.height * image.channels, 0);
  const uint32_t n = s * s;
  const uint32_t bg_alpha = o.alpha ? bg[3] : 255;
  for (uint32_t y = 0; y < o.height; ++y) {
    for (uint32_t x = 0; x < o.width; ++x) {
      uint32_t sum[3] = {0, 0, 0}, alpha = 0;
      for (uint32_t sy = 0; sy < s; ++sy) {
        for (uint32_t sx = 0; sx < s; ++sx) {
          const size_t at = size_t((int64_t(y) * s + sy) * sw + int64_t(x) * s + sx);
          const bool covered = depth[at] != -std::numeric_limits<float>::infinity();
          const uint8_t* c = covered ? &sample_rgb[3 * at] : bg;
          const uint32_t a = covered ? 255 : bg_alpha;
          for (int k = 0; k < 3; ++k) sum[k] += c[k] * a;
          alpha += a;
        }
      }
      uint8_t* out = &image.pixels[(size_t(y) * o.width + x) * image.channels];
      for (int k = 0; k < 3; ++k) out[k] = alpha ? static_cast<uint8_t>((sum[k] + alpha / 2) / alpha) : bg[k];
      if (o.alpha) out[3] = static_cast<uint8_t>((alpha + n / 2) / n);
    }
  }
  return image;
}

}  // namespace topomatch
