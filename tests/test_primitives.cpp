#include "support/meshes.h"
#include "core/error.h"
#include "mesh/surface_mesh.h"
#include "synth/primitives.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace topomatch {
namespace {

using testing::make_mesh;
using testing::kPi;

double signed_volume(const TriangleSoup& s) {
  double v = 0.0;
  for (const auto& t : s.triangles) {
    const Vec3 a(s.positions[t[0]].data()), b(s.positions[t[1]].data()), c(s.positions[t[2]].data());
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

double surface_area(const TriangleSoup& s) {
  double a = 0.0;
  for (const auto& t : s.triangles) {
    const Vec3 p(s.positions[t[0]].data()), q(s.positions[t[1]].data()), r(s.positions[t[2]].data());
    a += 0.5 * (q - p).cross(r - p).norm();
  }
  return a;
}

uint32_t boundary_vertex_count(const SurfaceMesh& m) {
  uint32_t n = 0;
  for (uint32_t v = 0; v < m.n_vertices(); ++v) n += m.is_boundary(Vertex(v)) ? 1 : 0;
  return n;
}

int euler_characteristic(const SurfaceMesh& m) {
  return static_cast<int>(m.n_vertices()) - static_cast<int>(m.n_edges()) + static_cast<int>(m.n_faces());
}

bool has_duplicate_positions(const TriangleSoup& s) {
  std::set<std::array<double, 3>> seen(s.positions.begin(), s.positions.end());
  return seen.size() != s.positions.size();
}

TEST(Primitives, icosphere_is_a_closed_outward_sphere_with_expected_counts) {
  for (uint32_t sub = 0; sub <= 4; ++sub) {
    const TriangleSoup s = icosphere(sub, 2.0);
    const uint32_t expected = 10u * (1u << (2 * sub)) + 2u;
    EXPECT_EQ(s.positions.size(), expected);
    EXPECT_EQ(s.triangles.size(), 2u * expected - 4u);
    EXPECT_FALSE(has_duplicate_positions(s));
    for (const auto& p : s.positions) EXPECT_NEAR(Vec3(p.data()).norm(), 2.0, 1e-12);
    const SurfaceMesh m = make_mesh(s);
    EXPECT_TRUE(m.is_valid());
    EXPECT_EQ(boundary_vertex_count(m), 0u);
    EXPECT_EQ(euler_characteristic(m), 2);
    EXPECT_GT(signed_volume(s), 0.0);
  }
  const TriangleSoup fine = icosphere(4, 2.0);
  EXPECT_NEAR(signed_volume(fine), 4.0 / 3.0 * kPi * 8.0, 0.01 * 4.0 / 3.0 * kPi * 8.0);
}

TEST(Primitives, uv_sphere_has_poles_and_outward_faces) {
  const TriangleSoup s = uv_sphere(12, 24, 1.5);
  EXPECT_EQ(s.positions.size(), 11u * 24u + 2u);
  EXPECT_FALSE(has_duplicate_positions(s));
  const SurfaceMesh m = make_mesh(s);
  EXPECT_TRUE(m.is_valid());
  EXPECT_EQ(euler_characteristic(m), 2);
  EXPECT_EQ(boundary_vertex_count(m), 0u);
  EXPECT_NEAR(signed_volume(s), 4.0 / 3.0 * kPi * 3.375, 0.05 * 4.0 / 3.0 * kPi * 3.375);
}

TEST(Primitives, open_cylinder_has_two_rims_and_the_analytic_area) {
  const TriangleSoup s = open_cylinder(1.0, 3.0, 32, 12);
  EXPECT_EQ(s.positions.size(), 13u * 32u);
  EXPECT_FALSE(has_duplicate_positions(s));
  const SurfaceMesh m = make_mesh(s);
  EXPECT_TRUE(m.is_valid());
  EXPECT_EQ(boundary_vertex_count(m), 64u);
  EXPECT_EQ(euler_characteristic(m), 0);  // an annulus
  EXPECT_NEAR(surface_area(s), 2.0 * kPi * 3.0, 0.01 * 2.0 * kPi * 3.0);
  for (const auto& p : s.positions) {
    EXPECT_NEAR(std::hypot(p[0], p[1]), 1.0, 1e-12);
    EXPECT_LE(std::abs(p[2]), 1.5 + 1e-12);
  }
  // Outward: each face normal points away from the axis.
  for (const auto& t : s.triangles) {
    const Vec3 a(s.positions[t[0]].data()), b(s.positions[t[1]].data()), c(s.positions[t[2]].data());
    const Vec3 n = (b - a).cross(c - a);
    const Vec3 centre = (a + b + c) / 3.0;
    EXPECT_GT(n.x() * centre.x() + n.y() * centre.y(), 0.0);
  }
}

TEST(Primitives, capped_cylinder_and_capsule_are_closed_with_the_analytic_volume) {
  const TriangleSoup cc = capped_cylinder(1.0, 2.0, 48, 8, 4);
  const SurfaceMesh mc = make_mesh(cc);
  EXPECT_TRUE(mc.is_valid());
  EXPECT_EQ(boundary_vertex_count(mc), 0u);
  EXPECT_EQ(euler_characteristic(mc), 2);
  EXPECT_FALSE(has_duplicate_positions(cc));
  EXPECT_NEAR(signed_volume(cc), kPi * 2.0, 0.01 * kPi * 2.0);

  const TriangleSoup cap = capsule(0.5, 2.0, 48, 16, 12);
  const SurfaceMesh mp = make_mesh(cap);
  EXPECT_TRUE(mp.is_valid());
  EXPECT_EQ(boundary_vertex_count(mp), 0u);
  EXPECT_EQ(euler_characteristic(mp), 2);
  EXPECT_FALSE(has_duplicate_positions(cap));
  const double volume = kPi * 0.25 * 2.0 + 4.0 / 3.0 * kPi * 0.125;
  EXPECT_NEAR(signed_volume(cap), volume, 0.01 * volume);
}

TEST(Primitives, torus_has_genus_one_and_the_analytic_area) {
  const TriangleSoup s = torus(2.0, 0.5, 64, 24);
  EXPECT_EQ(s.positions.size(), 64u * 24u);
  EXPECT_FALSE(has_duplicate_positions(s));
  const SurfaceMesh m = make_mesh(s);
  EXPECT_TRUE(m.is_valid());
  EXPECT_EQ(euler_characteristic(m), 0);
  EXPECT_EQ(boundary_vertex_count(m), 0u);
  EXPECT_NEAR(surface_area(s), 4.0 * kPi * kPi * 2.0 * 0.5, 0.01 * 4.0 * kPi * kPi);
  EXPECT_GT(signed_volume(s), 0.0);
}

TEST(Primitives, tetrahedron_and_cube_are_closed_and_outward) {
  const TriangleSoup t = tetrahedron(1.0);
  EXPECT_EQ(t.positions.size(), 4u);
  EXPECT_EQ(t.triangles.size(), 4u);
  EXPECT_TRUE(make_mesh(t).is_valid());
  EXPECT_GT(signed_volume(t), 0.0);
  for (uint32_t n : {1u, 3u}) {
    const TriangleSoup c = cube(2.0, n);
    EXPECT_EQ(c.positions.size(), 6u * n * n + 2u);  // V = 6 n^2 + 2 for a subdivided cube
    EXPECT_EQ(c.triangles.size(), 12u * n * n);
    EXPECT_FALSE(has_duplicate_positions(c));
    const SurfaceMesh m = make_mesh(c);
    EXPECT_TRUE(m.is_valid());
    EXPECT_EQ(euler_characteristic(m), 2);
    EXPECT_NEAR(signed_volume(c), 8.0, 1e-12);
    EXPECT_NEAR(surface_area(c), 24.0, 1e-12);
  }
}

TEST(Primitives, grid_plane_is_flat_with_upward_normals) {
  const TriangleSoup g = grid_plane(3.0, 2.0, 6, 4);
  EXPECT_EQ(g.positions.size(), 7u * 5u);
  EXPECT_EQ(g.triangles.size(), 48u);
  const SurfaceMesh m = make_mesh(g);
  EXPECT_TRUE(m.is_valid());
  EXPECT_EQ(boundary_vertex_count(m), 2u * (6u + 4u));
  EXPECT_NEAR(surface_area(g), 6.0, 1e-12);
  for (const auto& t : g.triangles) {
    const Vec3 a(g.positions[t[0]].data()), b(g.positions[t[1]].data()), c(g.positions[t[2]].data());
    EXPECT_GT((b - a).cross(c - a).z(), 0.0);
  }
}

TEST(Primitives, invalid_parameters_are_rejected) {
  auto code_of = [](auto&& make) {
    try {
      make();
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::kInternal;
  };
  EXPECT_EQ(code_of([] { icosphere(2, -1.0); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([] { icosphere(10); }), ErrorCode::kLimitExceeded);
  EXPECT_EQ(code_of([] { uv_sphere(1, 8); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([] { open_cylinder(1.0, 1.0, 2, 4); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([] { open_cylinder(1.0, std::nan(""), 8, 4); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([] { open_cylinder(1.0, 1.0, 100000, 100000); }), ErrorCode::kLimitExceeded);
  EXPECT_EQ(code_of([] { torus(1.0, 2.0, 8, 8); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([] { cube(1.0, 0); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([] { grid_plane(1.0, 1.0, 0, 3); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([] { capsule(1.0, 1.0, 8, 4, 0); }), ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace topomatch
