#include "support/meshes.h"
#include "core/error.h"
#include "geodesic/dijkstra.h"
#include "geodesic/fast_marching.h"
#include "geodesic/integral_geodesic.h"
#include "geodesic/surface_centre.h"
#include "geometry/laplacian.h"
#include "mesh/surface_mesh.h"
#include "synth/primitives.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace topomatch {
namespace {

using testing::make_mesh;
using testing::kPi;

double great_circle(const Vec3& a, const Vec3& b) {
  return a.norm() * std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0));
}

// Unrolled cylinder of radius 1: the angular difference wraps around.
double cylinder_distance(const Vec3& a, const Vec3& b) {
  double da = std::abs(std::atan2(a.y(), a.x()) - std::atan2(b.y(), b.x()));
  da = std::min(da, 2.0 * kPi - da);
  return std::hypot(da, a.z() - b.z());
}

double euclidean(const Vec3& a, const Vec3& b) {
  return (a - b).norm();
}

// Mean relative error against the analytic distance, leaving out points within two mean edge
// lengths of the source (as in test_geodesic.cpp).
double mean_relative_error(const SurfaceMesh& m, uint32_t source, const std::vector<double>& d,
                           const std::function<double(const Vec3&, const Vec3&)>& truth) {
  const double h = mean_edge_length(m);
  double sum = 0.0;
  int count = 0;
  for (uint32_t v = 0; v < m.n_vertices(); ++v) {
    const double t = truth(m.position(Vertex(source)), m.position(Vertex(v)));
    if (t < 2.0 * h) continue;
    sum += std::abs(d[v] - t) / t;
    ++count;
  }
  return sum / count;
}

SurfaceMesh cylinder_mesh(uint32_t segments) {
  const double row = 2.0 * kPi / segments * std::sqrt(3.0) / 2.0;  // near-equilateral rows
  return make_mesh(open_cylinder(1.0, 4.0, segments, static_cast<uint32_t>(std::lround(4.0 / row))));
}

// A unit grid whose vertices are shifted along x by up to +-0.49 of a cell (a fixed LCG, so the
// mesh is the same on every run): no triangle flips (rows keep their x order), but slivers down
// to 0.02 cells wide and many obtuse corners up to ~135 degrees.
SurfaceMesh needle_grid(uint32_t cells) {
  TriangleSoup soup = grid_plane(1.0, 1.0, cells, cells);
  uint64_t state = 12345;
  const double h = 1.0 / cells;
  for (auto& p : soup.positions) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const double r = static_cast<double>(state >> 11) / static_cast<double>(1ull << 53);  // [0, 1)
    if (std::abs(p[0]) < 0.5 - 1e-9) p[0] += (r - 0.5) * 0.98 * h;                        // keep the border straight
  }
  return make_mesh(soup);
}

// A strip of `count` caps along x: bottom vertices at integers, top ones at half-integers and
// height `width`, so every triangle has a corner of nearly 180 degrees (sin ~ 4 width).
SurfaceMesh cap_strip(uint32_t count, double width) {
  std::vector<Vec3> p;
  std::vector<std::array<uint32_t, 3>> t;
  for (uint32_t i = 0; i <= count; ++i) p.emplace_back(double(i), 0.0, 0.0);
  for (uint32_t i = 0; i < count; ++i) p.emplace_back(i + 0.5, width, 0.0);
  const uint32_t top = count + 1;
  for (uint32_t i = 0; i < count; ++i) {
    t.push_back({i, i + 1, top + i});
    if (i + 1 < count) t.push_back({i + 1, top + i + 1, top + i});
  }
  return SurfaceMesh::from_triangles(std::move(p), t);
}

// Every value lies between the Euclidean distance and the edge-graph distance (both bounds
// hold for the exact geodesic; the field must not leave them on any mesh).
void expect_between_euclidean_and_dijkstra(const SurfaceMesh& m, uint32_t source, const std::vector<double>& d) {
  const std::vector<double> graph = dijkstra_distances(m, {Vertex(source)});
  for (uint32_t v = 0; v < m.n_vertices(); ++v) {
    ASSERT_TRUE(std::isfinite(d[v])) << "vertex " << v;
    EXPECT_GE(d[v], (1.0 - 1e-12) * (m.position(Vertex(v)) - m.position(Vertex(source))).norm()) << "vertex " << v;
    EXPECT_LE(d[v], graph[v]) << "vertex " << v;
  }
  EXPECT_EQ(d[source], 0.0);
}

TEST(FastMarching, is_within_one_percent_on_icospheres_and_beats_dijkstra) {
  // Measured (mean relative error): 0.66%, 0.31%, 0.15%, 0.07% at subdivisions 3-6; Dijkstra ~8.5%.
  for (uint32_t sub : {3u, 4u, 5u, 6u}) {
    const SurfaceMesh m = make_mesh(icosphere(sub));
    FastMarchingSolver solver(m);
    solver.run(Vertex(0));
    const double fmm = mean_relative_error(m, 0, solver.distances(), great_circle);
    const double graph = mean_relative_error(m, 0, dijkstra_distances(m, {Vertex(0)}), great_circle);
    EXPECT_LE(fmm, 0.01) << "subdivision " << sub;
    EXPECT_GT(graph, 5.0 * fmm) << "subdivision " << sub;
  }
}

TEST(FastMarching, is_within_one_percent_on_open_cylinders_and_beats_dijkstra) {
  // Measured: 0.16%, 0.04%, 0.01% (interior source) at 24, 48, 96 segments; Dijkstra ~10%. The
  // cylinder is developable, where the point-source update is exact but for the first ring.
  for (uint32_t segments : {24u, 48u, 96u}) {
    const SurfaceMesh m = cylinder_mesh(segments);
    FastMarchingSolver solver(m);
    const uint32_t middle = (m.n_vertices() / segments / 2) * segments;  // a vertex on the middle ring
    for (uint32_t source : {middle, 3u}) {                               // interior and on the rim
      solver.run(Vertex(source));
      const double fmm = mean_relative_error(m, source, solver.distances(), cylinder_distance);
      const double graph = mean_relative_error(m, source, dijkstra_distances(m, {Vertex(source)}), cylinder_distance);
      EXPECT_LE(fmm, 0.005) << segments << " segments, source " << source;
      EXPECT_GT(graph, 10.0 * fmm) << segments << " segments, source " << source;
    }
  }
}

TEST(FastMarching, distances_are_symmetric) {
  const SurfaceMesh m = make_mesh(icosphere(3));
  FastMarchingSolver solver(m);
  const double h = mean_edge_length(m);
  for (uint32_t a : {0u, 17u, 300u}) {
    solver.run(Vertex(a));
    const std::vector<double> da = solver.distances();
    for (uint32_t b : {5u, 123u, 641u}) {
      solver.run(Vertex(b));
      EXPECT_NEAR(da[b], solver.distance(Vertex(a)), 0.01 * da[b] + 0.05 * h) << a << " - " << b;
    }
  }
}

TEST(FastMarching, multi_source_field_is_the_minimum_of_single_source_fields_up_to_the_seams) {
  const SurfaceMesh m = make_mesh(icosphere(4));
  const std::vector<Vertex> sources = {Vertex(0), Vertex(100), Vertex(400)};
  FastMarchingSolver solver(m);
  std::vector<double> lowest(m.n_vertices(), kInfiniteDistance);
  for (Vertex s : sources) {
    solver.run(s);
    for (uint32_t v = 0; v < m.n_vertices(); ++v) lowest[v] = std::min(lowest[v], solver.distance(Vertex(v)));
  }
  solver.run(sources);
  const double h = mean_edge_length(m);
  uint32_t differing = 0;
  for (uint32_t v = 0; v < m.n_vertices(); ++v) {
    const double d = solver.distance(Vertex(v));
    // Not exactly the minimum: where two fronts meet, one triangle update sees corners from two
    // sources and its virtual point source lies between them, so the seam (and what is marched
    // from it) reads less than either field. Measured on this mesh: never above the minimum, 18%
    // of the vertices below it by more than 1e-9 h, by at most 0.16 h.
    EXPECT_LE(d, lowest[v] + 1e-12);
    EXPECT_GE(d, lowest[v] - 0.25 * h);
    if (d < lowest[v] - 1e-9 * h) ++differing;
  }
  EXPECT_LT(differing, m.n_vertices() / 4);
  for (Vertex s : sources) EXPECT_EQ(solver.distance(s), 0.0);
}

TEST(FastMarching, radius_limit_gives_the_unlimited_values_inside_and_infinity_outside) {
  const SurfaceMesh m = make_mesh(icosphere(3));
  FastMarchingSolver solver(m);
  solver.run(Vertex(7));
  const std::vector<double> full = solver.distances();
  FastMarchingOptions limited;
  limited.max_distance = 0.8;
  solver.run(Vertex(7), limited);
  uint32_t inside = 0;
  for (uint32_t v = 0; v < m.n_vertices(); ++v) {
    if (full[v] <= 0.8) {
      ++inside;
      EXPECT_EQ(solver.distance(Vertex(v)), full[v]);
    } else {
      EXPECT_EQ(solver.distance(Vertex(v)), kInfiniteDistance);
    }
  }
  EXPECT_EQ(solver.settled().size(), inside);
  EXPECT_GT(inside, 10u);
  EXPECT_LT(inside, m.n_vertices() / 2);
  for (size_t i = 1; i < solver.settled().size(); ++i)  // settled in non-decreasing distance
    EXPECT_LE(solver.distance(Vertex(solver.settled()[i - 1])), solver.distance(Vertex(solver.settled()[i])));
}

TEST(FastMarching, other_components_are_unreachable) {
  TriangleSoup a = icosphere(2), b = icosphere(2);
  const uint32_t half = static_cast<uint32_t>(a.positions.size());
  for (auto p : b.positions) a.positions.push_back({p[0] + 5.0, p[1], p[2]});
  for (auto t : b.triangles) a.triangles.push_back({t[0] + half, t[1] + half, t[2] + half});
  const SurfaceMesh m = make_mesh(a);
  FastMarchingSolver solver(m);
  solver.run(Vertex(0));
  const std::vector<double> one = solver.distances();
  for (uint32_t v = 0; v < m.n_vertices(); ++v) EXPECT_EQ(std::isinf(one[v]), v >= half) << v;
  // Sources on both components: each component measures from its own source.
  solver.run({Vertex(0), Vertex(half)});
  for (uint32_t v = 0; v < half; ++v) {
    EXPECT_EQ(solver.distance(Vertex(v)), one[v]);
    EXPECT_NEAR(solver.distance(Vertex(v + half)), one[v], 1e-12);  // the same sphere, translated
  }
  solver.run(std::vector<Vertex>{});
  for (double d : solver.distances()) EXPECT_EQ(d, kInfiniteDistance);
}

TEST(FastMarching, needle_grid_stays_between_euclidean_and_dijkstra_and_beats_dijkstra) {
  const SurfaceMesh m = needle_grid(24);
  FastMarchingSolver solver(m);
  EXPECT_GT(solver.obtuse_corners(), m.n_faces() / 4);
  EXPECT_GT(solver.unfolded_corners(), solver.obtuse_corners() / 2);
  for (uint32_t source : {0u, m.n_vertices() / 2 + 12, m.n_vertices() - 1}) {
    solver.run(Vertex(source));
    expect_between_euclidean_and_dijkstra(m, source, solver.distances());
    // The plane's geodesic is the Euclidean distance. Measured: ~0.1% mean vs Dijkstra ~5.5%
    // (the plane wave alone gives 1.2%, without unfolding 1.6%).
    const double fmm = mean_relative_error(m, source, solver.distances(), euclidean);
    const double graph = mean_relative_error(m, source, dijkstra_distances(m, {Vertex(source)}), euclidean);
    EXPECT_LT(fmm, 0.005) << source;
    EXPECT_LT(10.0 * fmm, graph) << source;
  }
}

TEST(FastMarching, near_degenerate_caps_fall_back_to_edges_without_nan) {
  for (double width : {1e-2, 1e-6, 1e-12, 0.0}) {
    const SurfaceMesh m = cap_strip(40, width);
    FastMarchingSolver solver(m);
    if (width < 1e-6) {
      EXPECT_GT(solver.degenerate_corners(), 0u) << width;
    }
    for (uint32_t source : {0u, 20u, 41u}) {
      solver.run(Vertex(source));
      expect_between_euclidean_and_dijkstra(m, source, solver.distances());
      // Along the strip the bottom edges are the geodesic: nothing to gain or lose.
      EXPECT_NEAR(solver.distance(Vertex(40)), std::abs(40.0 - m.position(Vertex(source)).x()), 1e-5);
    }
  }
}

TEST(FastMarching, long_thin_strip_follows_its_length) {
  // 200 x 1 cells of 1 x 0.01: triangles of aspect 100 with 90-degree corners.
  const SurfaceMesh m = make_mesh(grid_plane(200.0, 0.01, 200, 1));
  FastMarchingSolver solver(m);
  solver.run(Vertex(0));
  expect_between_euclidean_and_dijkstra(m, 0, solver.distances());
  for (uint32_t v = 0; v < m.n_vertices(); ++v)
    EXPECT_NEAR(solver.distance(Vertex(v)), euclidean(m.position(Vertex(0)), m.position(Vertex(v))), 1e-6);
}

TEST(FastMarching, fields_are_deterministic_and_independent_of_earlier_runs) {
  const SurfaceMesh m = needle_grid(16);
  FastMarchingSolver first(m), second(m);
  first.run(Vertex(5));
  const std::vector<double> fresh = first.distances();
  FastMarchingOptions limited;
  limited.max_distance = 0.3;
  second.run({Vertex(100), Vertex(200)});
  second.run(Vertex(30), limited);
  second.run(Vertex(5));
  EXPECT_EQ(second.distances(), fresh);  // bit for bit
  EXPECT_EQ(fast_marching_distances(m, {Vertex(5)}), fresh);
}

TEST(FastMarching, invalid_sources_are_rejected) {
  const SurfaceMesh m = make_mesh(icosphere(1));
  FastMarchingSolver solver(m);
  auto code_of = [](auto&& call) {
    try {
      call();
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::kInternal;
  };
  EXPECT_EQ(code_of([&] { solver.run(Vertex(m.n_vertices())); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { solver.run(Vertex()); }), ErrorCode::kInvalidArgument);
  FastMarchingOptions nan_radius;
  nan_radius.max_distance = std::nan("");
  EXPECT_EQ(code_of([&] { solver.run(Vertex(0), nan_radius); }), ErrorCode::kInvalidArgument);
  solver.run(Vertex(3));  // still usable after the errors
  EXPECT_EQ(solver.distance(Vertex(3)), 0.0);
}

TEST(FastMarching, integral_geodesic_and_surface_centre_accept_fast_marching) {
  const SurfaceMesh m = make_mesh(capsule(0.5, 3.0, 24, 12, 6));
  IntegralGeodesicOptions fmm;
  fmm.solver = GeodesicSolver::kFastMarching;
  IntegralGeodesicSolver solver(m, fmm);
  const double g = solver.evaluate(Vertex(0));
  EXPECT_EQ(solver.last_distances(), fast_marching_distances(m, {Vertex(0)}));
  EXPECT_GT(g, 0.0);
  SurfaceCentreOptions options;
  options.integral = fmm;
  const SurfaceCentre centre = hierarchical_surface_centre(m, options);
  EXPECT_LT(std::abs(m.position(centre.centre).z()), 0.2);  // on the waist of the capsule along z
}

}  // namespace
}  // namespace topomatch
