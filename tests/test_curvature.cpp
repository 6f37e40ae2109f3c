// Areas, normals and Gaussian curvature (Meyer 2002 angle deficit, thesis Eq. 4.5).
#include "geometry/curvature.h"
#include "geometry/measures.h"
#include "mesh/repair.h"
#include "mesh/topology.h"
#include "synth/primitives.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace topomatch {
namespace {

SurfaceMesh build(const TriangleSoup& s) { return repair_mesh(s).mesh; }

double integral(const std::vector<double>& k, const std::vector<double>& area) {
  double sum = 0;
  for (size_t i = 0; i < k.size(); ++i) sum += k[i] * area[i];
  return sum;
}

TEST(Measures, sphere_area_and_outward_normals) {
  const SurfaceMesh m = build(icosphere(5, 2.0));
  EXPECT_NEAR(total_area(m), 4 * M_PI * 4.0, 0.01 * 4 * M_PI * 4.0);
  const auto va = vertex_areas(m);
  EXPECT_NEAR(std::accumulate(va.begin(), va.end(), 0.0), total_area(m), 1e-9);
  const auto n = vertex_normals(m);
  for (uint32_t v = 0; v < m.n_vertices(); ++v) EXPECT_GT(n[v].dot(m.position(Vertex(v)).normalized()), 0.999);
  const BoundingBox b = bounding_box(m);
  EXPECT_NEAR(b.max.x(), 2.0, 1e-9);
  EXPECT_NEAR(b.min.z(), -2.0, 1e-2);
}

TEST(Measures, unit_area_normalisation_centres_and_scales) {
  TriangleSoup s = cube(3.0, 4);
  for (auto& p : s.positions) p = {p[0] + 10, p[1] - 4, p[2] + 1};
  const SurfaceMesh m = normalized_to_unit_area(build(s));
  EXPECT_NEAR(total_area(m), 1.0, 1e-12);
  EXPECT_NEAR(surface_centroid(m).norm(), 0.0, 1e-12);
}

TEST(Curvature, mixed_areas_sum_to_total_area) {
  for (const TriangleSoup& s : {icosphere(3), torus(2, 0.5, 30, 12), capped_cylinder(1, 3, 20, 8, 3)}) {
    const SurfaceMesh m = build(s);
    const auto a = mixed_voronoi_areas(m);
    EXPECT_NEAR(std::accumulate(a.begin(), a.end(), 0.0), total_area(m), 1e-9 * total_area(m));
  }
}

TEST(Curvature, gauss_bonnet_holds_on_closed_surfaces) {
  const SurfaceMesh sphere = build(icosphere(4));
  EXPECT_NEAR(integral(gaussian_curvature(sphere), mixed_voronoi_areas(sphere)), 4 * M_PI, 1e-9);
  const SurfaceMesh t = build(torus(2, 0.7, 40, 16));
  EXPECT_NEAR(integral(gaussian_curvature(t), mixed_voronoi_areas(t)), 0.0, 1e-9);
}

TEST(Curvature, boundary_term_makes_a_disk_integrate_to_two_pi) {
  // Gauss-Bonnet with boundary: integral K + integral k_g = 2 pi chi = 2 pi for a disk; a flat
  // grid carries everything on its border (pi - angle sum at each boundary vertex).
  const SurfaceMesh g = build(grid_plane(2, 1, 8, 4));
  const auto k = gaussian_curvature(g);
  const auto a = mixed_voronoi_areas(g);
  EXPECT_NEAR(integral(k, a), 2 * M_PI, 1e-9);
  for (uint32_t v = 0; v < g.n_vertices(); ++v)
    if (!g.is_boundary(Vertex(v))) {
      EXPECT_NEAR(k[v], 0.0, 1e-9);
    }
}

TEST(Curvature, sphere_curvature_is_one_over_r_squared) {
  const SurfaceMesh m = build(icosphere(5, 3.0));
  const auto k = gaussian_curvature(m);
  double mean = 0;
  for (double x : k) mean += x;
  mean /= k.size();
  EXPECT_NEAR(mean, 1.0 / 9.0, 0.01 / 9.0);
}

TEST(Curvature, normalised_curvature_is_in_unit_range_and_scale_invariant) {
  const SurfaceMesh a = build(torus(2, 0.6, 36, 14));
  TriangleSoup big = torus(2, 0.6, 36, 14);
  for (auto& p : big.positions)
    for (double& x : p) x *= 7.5;
  const SurfaceMesh b = build(big);
  const auto ka = normalized_gaussian_curvature(a);
  const auto kb = normalized_gaussian_curvature(b);
  ASSERT_EQ(ka.size(), kb.size());
  for (size_t i = 0; i < ka.size(); ++i) {
    EXPECT_GE(ka[i], 0.0);
    EXPECT_LT(ka[i], 1.0);
    EXPECT_NEAR(ka[i], kb[i], 1e-9);
  }
}

}  // namespace
}  // namespace topomatch
