#include "support/meshes.h"
#include "support/shared_data.h"
#include "core/error.h"
#include "geodesic/integral_geodesic.h"
#include "geodesic/sampled_integral_geodesic.h"
#include "io/mesh_io.h"
#include "mesh/repair.h"
#include "synth/primitives.h"

#include "support/missing.h"
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace topomatch {
namespace {

using testing::make_mesh;

struct FieldError {
  double mean = 0, worst = 0;
};

// Error of the normalised field (G - Gmin) / (Gmax - Gmin), the form every user of G (Eq. 5.11,
// Hilaga's mu) reads it in, against the exact edge-graph integral geodesic.
FieldError normalised_error(const std::vector<double>& approx, const std::vector<double>& exact) {
  const auto [amin, amax] = std::minmax_element(approx.begin(), approx.end());
  const auto [emin, emax] = std::minmax_element(exact.begin(), exact.end());
  FieldError e;
  for (size_t v = 0; v < exact.size(); ++v) {
    const double d = std::abs(normalized_integral_geodesic(approx[v], *amin, *amax) -
                              normalized_integral_geodesic(exact[v], *emin, *emax));
    e.mean += d;
    e.worst = std::max(e.worst, d);
  }
  e.mean /= static_cast<double>(exact.size());
  return e;
}

const IntegralGeodesicOptions kGraph{GeodesicSolver::kDijkstra, {}, nullptr};

TEST(SampledIntegralGeodesic, normalised_field_is_close_to_the_exact_one_on_synthetic_shapes) {
  // Not a sphere: there G is nearly constant and its normalised form is all noise (checked raw below).
  const TriangleSoup shapes[] = {capsule(0.4, 3.0, 16, 24, 4), torus(1.0, 0.35, 32, 12)};
  for (const TriangleSoup& s : shapes) {
    const SurfaceMesh m = make_mesh(s);
    const SampledIntegralGeodesic g = sampled_integral_geodesic(m);
    const FieldError e = normalised_error(g.value, integral_geodesic_all(m, kGraph));
    std::printf("%u vertices: mean %.4f worst %.4f with %zu bases\n", m.n_vertices(), e.mean, e.worst, g.bases.size());
    EXPECT_LT(e.mean, 0.02);
    EXPECT_LT(e.worst, 0.06);
    EXPECT_EQ(g.bases.size(), std::min<size_t>(128, m.n_vertices()));
  }
}

TEST(SampledIntegralGeodesic, cells_partition_the_surface_and_the_values_scale_with_the_exact_ones) {
  const SurfaceMesh m = make_mesh(capsule(0.4, 3.0, 16, 24, 4));
  IntegralGeodesicSolver solver(m, kGraph);
  const SampledIntegralGeodesic g = sampled_integral_geodesic(solver, m);
  double cells = 0, total = 0;
  for (double a : g.cell_area) cells += a;
  for (double a : solver.vertex_area()) total += a;
  EXPECT_NEAR(cells, total, 1e-9 * total);
  const std::vector<double> exact = integral_geodesic_all(m, kGraph);
  for (uint32_t v = 0; v < m.n_vertices(); v += 37) EXPECT_NEAR(g.value[v], exact[v], 0.03 * exact[v]) << v;
}

TEST(SampledIntegralGeodesic, sphere_values_are_within_one_percent) {
  const SurfaceMesh m = make_mesh(icosphere(3));
  const SampledIntegralGeodesic g = sampled_integral_geodesic(m);
  const std::vector<double> exact = integral_geodesic_all(m, kGraph);
  for (uint32_t v = 0; v < m.n_vertices(); ++v) EXPECT_NEAR(g.value[v], exact[v], 0.01 * exact[v]) << v;
}

TEST(SampledIntegralGeodesic, every_vertex_as_a_base_is_exact) {
  const SurfaceMesh m = make_mesh(icosphere(1));
  SampledIntegralGeodesicOptions o;
  o.base_vertices = m.n_vertices() + 10;
  const SampledIntegralGeodesic g = sampled_integral_geodesic(m, o);
  const std::vector<double> exact = integral_geodesic_all(m, kGraph);
  ASSERT_EQ(g.bases.size(), m.n_vertices());
  for (uint32_t v = 0; v < m.n_vertices(); ++v) EXPECT_NEAR(g.value[v], exact[v], 1e-5 * exact[v]);
}

TEST(SampledIntegralGeodesic, each_component_is_integrated_on_its_own) {
  TriangleSoup a = icosphere(2), b = capsule(0.4, 3.0, 12, 16, 3);
  const uint32_t offset = static_cast<uint32_t>(a.positions.size());
  for (auto p : b.positions) a.positions.push_back({p[0] + 6.0, p[1], p[2]});
  for (auto t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const SurfaceMesh m = make_mesh(a);
  const SampledIntegralGeodesic g = sampled_integral_geodesic(m);
  const std::vector<double> exact = integral_geodesic_all(m, kGraph);
  for (uint32_t v = 0; v < m.n_vertices(); ++v) {
    ASSERT_TRUE(std::isfinite(g.value[v])) << v;
    EXPECT_NEAR(g.value[v], exact[v], 0.05 * exact[v]) << v;
  }
  // The second base is the first vertex of the other component: unreached means infinitely far.
  ASSERT_GE(g.bases.size(), 2u);
  EXPECT_GE(g.bases[1], offset);
}

TEST(SampledIntegralGeodesic, is_deterministic_and_cancellable) {
  const SurfaceMesh m = make_mesh(torus(1.0, 0.35, 32, 12));
  EXPECT_EQ(sampled_integral_geodesic(m).value, sampled_integral_geodesic(m).value);
  SampledIntegralGeodesicOptions o;
  int calls = 0;
  o.check = [&calls] {
    if (++calls == 5) fail(ErrorCode::kCancelled, "stop");
  };
  try {
    sampled_integral_geodesic(m, o);
    FAIL() << "not cancelled";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kCancelled);
  }
  EXPECT_EQ(calls, 5);
}

TEST(SampledIntegralGeodesic, rejects_bad_input) {
  const SurfaceMesh m = make_mesh(icosphere(1)), other = make_mesh(icosphere(2));
  SampledIntegralGeodesicOptions zero;
  zero.base_vertices = 0;
  EXPECT_THROW(sampled_integral_geodesic(m, zero), Error);
  IntegralGeodesicSolver solver(other, kGraph);
  EXPECT_THROW(sampled_integral_geodesic(solver, m), Error);
}

// Hilaga's approximation on the smallest real meshes of each set, against one exact field per vertex.
TEST(SampledIntegralGeodesic, normalised_field_is_close_to_the_exact_one_on_real_meshes) {
  std::vector<std::pair<size_t, std::string>> picked;
  for (const std::string set : {"shrec07-watertight", "tosca5k"}) {
    std::vector<std::pair<size_t, std::string>> sizes;
    for (const auto& row : testing::labelled_set(set))
      sizes.push_back({read_mesh_file(row.path, MeshFormat::kAuto).positions.size(), row.path});
    std::sort(sizes.begin(), sizes.end());
    for (size_t i = 0; i < std::min<size_t>(2, sizes.size()); ++i) picked.push_back(sizes[i]);
  }
  if (picked.empty()) TM_SKIP_IF_MISSING("real data not found under $TOPOMATCH_DATA_DIR");
  for (const auto& [n, path] : picked) {
    const SurfaceMesh m = repair_mesh(read_mesh_file(path, MeshFormat::kAuto)).mesh;
    const FieldError e = normalised_error(sampled_integral_geodesic(m).value, integral_geodesic_all(m, kGraph));
    std::printf("%s (%u vertices): mean %.4f worst %.4f\n", path.c_str(), m.n_vertices(), e.mean, e.worst);
    EXPECT_LT(e.mean, 0.02) << path;
    EXPECT_LT(e.worst, 0.06) << path;
  }
}

}  // namespace
}  // namespace topomatch
