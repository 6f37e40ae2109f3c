// The Shape Diameter Function: on a sphere and a long cylinder it equals the value computed
// analytically from the cone's rays (chord lengths, the outlier rule, Shapira's weights), it is
// invariant to rotation and translation and proportional to scale, rays escaping an open mesh
// give no value, and bad options are rejected.
#include "core/error.h"
#include "geometry/shape_diameter.h"
#include "mesh/repair.h"
#include "support/error_code.h"
#include "support/mesh_variants.h"
#include "support/meshes.h"
#include "synth/articulated.h"
#include "synth/primitives.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

namespace topomatch {
namespace {

using testing::code_of;

// The SDF definition applied to known ray lengths: drop those farther than k std devs from the
// median, weighted mean of the rest with the rays' weights.
double expected_sdf(const std::vector<double>& length, const std::vector<ConeRay>& rays, double k) {
  std::vector<double> sorted = length;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  double mean = 0, var = 0;
  for (double x : length) mean += x / n;
  for (double x : length) var += (x - mean) * (x - mean) / n;
  double sum = 0, w = 0;
  for (size_t i = 0; i < n; ++i)
    if (std::abs(length[i] - median) <= k * std::sqrt(var)) {
      sum += rays[i].weight * length[i];
      w += rays[i].weight;
    }
  return sum / w;
}

TEST(ShapeDiameter, cone_has_the_asked_rays_within_the_opening_angle) {
  const std::vector<ConeRay> rays = cone_rays({});
  ASSERT_EQ(rays.size(), 30u);
  double min_angle = 10, max_angle = 0;
  for (const ConeRay& r : rays) {
    EXPECT_NEAR(r.direction.norm(), 1.0, 1e-15);
    EXPECT_NEAR(std::acos(r.direction.z()), r.angle, 1e-12);
    EXPECT_DOUBLE_EQ(r.weight, 1.0 / r.angle);
    min_angle = std::min(min_angle, r.angle);
    max_angle = std::max(max_angle, r.angle);
  }
  EXPECT_GT(min_angle, 0.0);
  EXPECT_LT(max_angle, testing::kPi / 3);  // half of 120 degrees
  EXPECT_GT(max_angle, 0.95 * testing::kPi / 3);
}

TEST(ShapeDiameter, sphere_gives_the_analytic_value_near_its_diameter) {
  const double r = 2.5;
  const SurfaceMesh sphere = testing::make_mesh(icosphere(4, r));
  for (const double k : {1.0, HUGE_VAL}) {
    ShapeDiameterOptions o;
    o.outlier_std_devs = k;
    const ShapeDiameter sdf(sphere, o);
    const std::vector<ConeRay> rays = cone_rays(o);
    // From any point of a sphere a ray at angle theta to the inward normal has chord 2 r cos(theta).
    std::vector<double> chord;
    for (const ConeRay& ray : rays) chord.push_back(2 * r * std::cos(ray.angle));
    const double expected = expected_sdf(chord, rays, k);
    double worst = 0;
    for (uint32_t f = 0; f < sphere.n_faces(); ++f) {
      const ShapeDiameterSample s = sdf.at_face(Face(f));
      ASSERT_TRUE(s.valid());
      EXPECT_EQ(s.rays_hit, 30u);
      worst = std::max(worst, std::abs(s.value / expected - 1));
    }
    std::printf("  sphere r = %.1f, k = %g: analytic SDF %.4f = %.3f x 2r, worst face off by %.3f%%\n", r, k, expected,
                expected / (2 * r), 100 * worst);
    EXPECT_LT(worst, 0.01);             // faceting of the icosphere (5120 faces)
    EXPECT_GT(expected, 0.93 * 2 * r);  // chords 2 r cos(theta) <= 2 r, most weight near the axis
    EXPECT_LT(expected, 2 * r);
  }
}

TEST(ShapeDiameter, long_cylinder_gives_the_analytic_value_near_its_diameter) {
  // Radius 1, height 20: from the middle band no ray of a 60-degree half-cone reaches a cap
  // (|dz| <= sin 60 * L with L < 2 / (1 - sin^2 60) = 8 < 10).
  const double r = 1.0;
  const SurfaceMesh cyl = testing::make_mesh(capped_cylinder(r, 20.0, 96, 120, 2));
  const ShapeDiameter sdf(cyl);
  const std::vector<ConeRay> rays = cone_rays({});
  uint32_t checked = 0;
  double worst = 0, lo = HUGE_VAL, hi = 0;
  for (uint32_t f = 0; f < cyl.n_faces(); ++f) {
    const auto& t = cyl.triangles()[f];
    const Vec3 a = cyl.position(Vertex(t[0])), b = cyl.position(Vertex(t[1])), c = cyl.position(Vertex(t[2]));
    const Vec3 centroid = (a + b + c) / 3.0;
    const Vec3 n = (b - a).cross(c - a).normalized();
    if (std::abs(centroid.z()) > 2 || std::abs(n.z()) > 0.05) continue;  // the side's middle only
    // The face's ray frame (its first edge), and each ray's chord through the infinite cylinder
    // x^2 + y^2 = r^2: in the cross-section a chord of 2 r cos(psi), stretched by 1 / |d_xy|.
    const Vec3 axis = -n, tangent = (b - a).normalized(), bitangent = axis.cross(tangent);
    std::vector<double> chord;
    for (const ConeRay& ray : rays) {
      const Vec3 d = ray.direction.x() * tangent + ray.direction.y() * bitangent + ray.direction.z() * axis;
      const double dxy2 = d.x() * d.x() + d.y() * d.y();
      chord.push_back(2 * r * d.dot(axis) / dxy2);
    }
    const double expected = expected_sdf(chord, rays, 1.0);
    const ShapeDiameterSample s = sdf.at_face(Face(f));
    ASSERT_TRUE(s.valid());
    worst = std::max(worst, std::abs(s.value / expected - 1));
    lo = std::min(lo, s.value);
    hi = std::max(hi, s.value);
    ++checked;
  }
  std::printf("  cylinder r = 1: %u middle faces, SDF in [%.4f, %.4f], worst off the analytic value by %.3f%%\n",
              checked, lo, hi, 100 * worst);
  EXPECT_GT(checked, 1000u);
  EXPECT_LT(worst, 0.01);
  EXPECT_GT(lo, 0.8 * 2 * r);
  EXPECT_LT(hi, 1.25 * 2 * r);
}

TEST(ShapeDiameter, invariant_to_rotation_and_translation_and_proportional_to_scale) {
  CreatureOptions co;
  co.creature = CreatureClass::kQuadruped;
  co.resolution = 48;
  const TriangleSoup soup = make_creature(co);
  const SurfaceMesh a = testing::make_mesh(soup);
  const SurfaceMesh b = testing::make_mesh(testing::moved_and_scaled(soup, 1.1, 3.0));
  ASSERT_EQ(a.n_faces(), b.n_faces());
  const ShapeDiameter sa(a), sb(b);
  uint32_t valid = 0, differ = 0;
  double worst = 0;
  for (uint32_t f = 0; f < a.n_faces(); ++f) {
    const ShapeDiameterSample x = sa.at_face(Face(f)), y = sb.at_face(Face(f));
    EXPECT_EQ(x.valid(), y.valid());
    if (!x.valid() || !y.valid()) continue;
    ++valid;
    const double rel = std::abs(y.value / (3.0 * x.value) - 1);
    worst = std::max(worst, rel);
    if (rel > 1e-9) ++differ;
  }
  std::printf("  quadruped: %u faces, %u valid, %u differ by more than 1e-9 after the motion, worst %.2e\n",
              a.n_faces(), valid, differ, worst);
  EXPECT_GT(valid, a.n_faces() * 99 / 100);
  // Rounding can move a grazing hit to the neighbouring triangle or across the facing test, on a
  // handful of faces at most.
  EXPECT_LE(differ, a.n_faces() / 1000 + 2);
}

TEST(ShapeDiameter, open_surfaces_and_degenerate_faces_give_no_value) {
  const SurfaceMesh plane = testing::make_mesh(grid_plane(1, 1, 4, 4));
  const ShapeDiameter sdf(plane);
  for (uint32_t f = 0; f < plane.n_faces(); ++f) {
    const ShapeDiameterSample s = sdf.at_face(Face(f));
    EXPECT_FALSE(s.valid());
    EXPECT_EQ(s.value, 0.0);
    EXPECT_EQ(s.rays_hit, 0u);
  }
  // A closed mesh seen from outside: turn the sphere inside out and every ray escapes.
  TriangleSoup inside_out = icosphere(2);
  for (auto& t : inside_out.triangles) std::swap(t[1], t[2]);
  const SurfaceMesh flipped = testing::make_mesh(inside_out);
  const ShapeDiameter sf(flipped);
  for (uint32_t f = 0; f < flipped.n_faces(); ++f) EXPECT_FALSE(sf.at_face(Face(f)).valid());
  // A zero-area face has no normal.
  const SurfaceMesh sliver = SurfaceMesh::from_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, {{0, 1, 2}});
  EXPECT_FALSE(ShapeDiameter(sliver).at_face(Face(0)).valid());
}

TEST(ShapeDiameter, rejects_bad_options_and_faces) {
  const SurfaceMesh sphere = testing::make_mesh(icosphere(1));
  ShapeDiameterOptions o;
  o.rays = 0;
  EXPECT_EQ(code_of([&] { ShapeDiameter s(sphere, o); }), ErrorCode::kInvalidArgument);
  o = {};
  o.rays = 2000;
  EXPECT_EQ(code_of([&] { ShapeDiameter s(sphere, o); }), ErrorCode::kInvalidArgument);
  o = {};
  o.cone_angle_deg = 180;
  EXPECT_EQ(code_of([&] { ShapeDiameter s(sphere, o); }), ErrorCode::kInvalidArgument);
  o.cone_angle_deg = std::nan("");
  EXPECT_EQ(code_of([&] { cone_rays(o); }), ErrorCode::kInvalidArgument);
  o = {};
  o.outlier_std_devs = 0;
  EXPECT_EQ(code_of([&] { ShapeDiameter s(sphere, o); }), ErrorCode::kInvalidArgument);
  const ShapeDiameter sdf(sphere);
  EXPECT_EQ(code_of([&] { sdf.at_face(Face(sphere.n_faces())); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { sdf.at_face(Face()); }), ErrorCode::kInvalidArgument);
  // One ray, a narrow cone: still a value, close to the diameter.
  o = {};
  o.rays = 1;
  o.cone_angle_deg = 10;
  const ShapeDiameterSample one = ShapeDiameter(testing::make_mesh(icosphere(4)), o).at_face(Face(0));
  ASSERT_TRUE(one.valid());
  EXPECT_EQ(one.rays_used, 1u);
  EXPECT_NEAR(one.value, 2.0, 0.01);
}

}  // namespace
}  // namespace topomatch
