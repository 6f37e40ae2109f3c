#include "support/meshes.h"
#include "core/error.h"
#include "geodesic/dijkstra.h"
#include "geodesic/farthest_pair.h"
#include "geodesic/heat_method.h"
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

TriangleSoup two_spheres() {
  TriangleSoup a = icosphere(2), b = icosphere(2);
  const uint32_t offset = static_cast<uint32_t>(a.positions.size());
  for (auto p : b.positions) a.positions.push_back({p[0] + 5.0, p[1], p[2]});
  for (auto t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return a;
}

double great_circle(const Vec3& a, const Vec3& b) {
  return a.norm() * std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0));
}

// Unrolled cylinder of radius 1: the angular difference wraps around.
double cylinder_distance(const Vec3& a, const Vec3& b) {
  double da = std::abs(std::atan2(a.y(), a.x()) - std::atan2(b.y(), b.x()));
  da = std::min(da, 2.0 * kPi - da);
  return std::hypot(da, a.z() - b.z());
}

// Mean relative error against the analytic distance, leaving out points within two mean edge
// lengths of the source (where any discrete distance is dominated by the mesh).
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

TEST(Geodesic, heat_method_is_within_one_percent_on_spheres_and_beats_dijkstra) {
  for (uint32_t sub : {2u, 3u, 4u}) {
    const SurfaceMesh m = make_mesh(icosphere(sub));
    const double heat = mean_relative_error(m, 0, heat_method_distances(m, {Vertex(0)}), great_circle);
    const double graph = mean_relative_error(m, 0, dijkstra_distances(m, {Vertex(0)}), great_circle);
    EXPECT_LE(heat, 0.01) << "subdivision " << sub;
    EXPECT_GT(graph, 2.0 * heat) << "subdivision " << sub;
    EXPECT_GT(graph, 0.03);  // the edge graph's zig-zag overestimate
  }
}

TEST(Geodesic, heat_method_is_within_one_percent_on_open_cylinders_and_beats_dijkstra) {
  HeatMethodOptions crane;  // Crane's t = h^2 on these well-shaped meshes
  crane.time_factor = 1.0;
  for (uint32_t segments : {24u, 48u, 96u}) {
    const SurfaceMesh m = cylinder_mesh(segments);
    const uint32_t middle = (m.n_vertices() / segments / 2) * segments;  // a vertex on the middle ring
    for (uint32_t source : {middle, 3u}) {                              // interior and on the rim
      const double heat = mean_relative_error(m, source, heat_method_distances(m, {Vertex(source)}, crane),
                                              cylinder_distance);
      const double graph = mean_relative_error(m, source, dijkstra_distances(m, {Vertex(source)}), cylinder_distance);
      EXPECT_LE(heat, 0.015) << segments << " segments, source " << source;
      if (segments >= 48) {
        EXPECT_LE(heat, 0.01) << segments << " segments, source " << source;
      }
      EXPECT_GT(graph, 3.0 * heat);
    }
  }
  // The default (more diffusion, robust on irregular meshes) still meets 1% at a fine resolution.
  const SurfaceMesh fine = cylinder_mesh(96);
  const uint32_t middle = (fine.n_vertices() / 96 / 2) * 96;
  EXPECT_LE(mean_relative_error(fine, middle, heat_method_distances(fine, {Vertex(middle)}), cylinder_distance), 0.01);
}

TEST(Geodesic, distances_are_symmetric) {
  const SurfaceMesh m = make_mesh(icosphere(3));
  HeatMethodSolver heat(m);
  DijkstraSolver graph(m);
  for (uint32_t a : {0u, 17u, 300u}) {
    const std::vector<double> da = heat.compute({Vertex(a)});
    graph.run(Vertex(a));
    const std::vector<double> ga = graph.distances();
    for (uint32_t b : {5u, 123u, 641u}) {
      const std::vector<double> db = heat.compute({Vertex(b)});
      EXPECT_NEAR(da[b], db[a], 0.01 * da[b] + 0.1 * mean_edge_length(m));
      graph.run(Vertex(b));
      EXPECT_DOUBLE_EQ(ga[b], graph.distance(Vertex(a)));
    }
  }
}

TEST(Geodesic, multi_source_field_is_the_minimum_of_single_source_fields) {
  const SurfaceMesh m = make_mesh(icosphere(3));
  const std::vector<Vertex> sources = {Vertex(0), Vertex(100), Vertex(400)};
  DijkstraSolver graph(m);
  graph.run(sources);
  const std::vector<double> multi = graph.distances();
  std::vector<double> lowest(m.n_vertices(), kInfiniteDistance);
  HeatMethodOptions crane;
  crane.time_factor = 1.0;
  HeatMethodSolver heat(m, crane);
  std::vector<double> heat_lowest(m.n_vertices(), kInfiniteDistance);
  for (Vertex s : sources) {
    graph.run(s);
    const std::vector<double> h = heat.compute({s});
    for (uint32_t v = 0; v < m.n_vertices(); ++v) {
      lowest[v] = std::min(lowest[v], graph.distance(Vertex(v)));
      heat_lowest[v] = std::min(heat_lowest[v], h[v]);
    }
  }
  const std::vector<double> heat_multi = heat.compute(sources);
  double diff = 0.0;
  for (uint32_t v = 0; v < m.n_vertices(); ++v) {
    EXPECT_DOUBLE_EQ(multi[v], lowest[v]);
    diff += std::abs(heat_multi[v] - heat_lowest[v]);
  }
  // One potential serves all sources, so their levels differ by ~0.05 radius (measured 0.052 at
  // t = h^2, 0.108 at the default 8 h^2): multi-source heat fields are approximate.
  EXPECT_LT(diff / m.n_vertices(), 0.06);
  for (Vertex s : sources) EXPECT_EQ(heat_multi[s.idx], 0.0);
}

TEST(Geodesic, radius_limit_enters_exactly_the_vertices_within_the_radius) {
  const SurfaceMesh m = make_mesh(icosphere(3));
  DijkstraSolver graph(m);
  graph.run(Vertex(7));
  const std::vector<double> full = graph.distances();
  DijkstraOptions limited;
  limited.max_distance = 0.8;
  graph.run(Vertex(7), limited);
  uint32_t inside = 0;
  for (uint32_t v = 0; v < m.n_vertices(); ++v) {
    if (full[v] <= 0.8) {
      ++inside;
      EXPECT_DOUBLE_EQ(graph.distance(Vertex(v)), full[v]);
    } else {
      EXPECT_EQ(graph.distance(Vertex(v)), kInfiniteDistance);
    }
  }
  EXPECT_EQ(graph.settled().size(), inside);
  EXPECT_GT(inside, 10u);
  EXPECT_LT(inside, m.n_vertices() / 2);
  for (size_t i = 1; i < graph.settled().size(); ++i)  // settled in non-decreasing distance
    EXPECT_LE(graph.distance(Vertex(graph.settled()[i - 1])), graph.distance(Vertex(graph.settled()[i])));
}

TEST(Geodesic, region_mask_keeps_the_search_inside) {
  const SurfaceMesh m = make_mesh(icosphere(3));
  std::vector<uint8_t> northern(m.n_vertices(), 0);
  for (uint32_t v = 0; v < m.n_vertices(); ++v) northern[v] = m.position(Vertex(v)).z() > 0.0;
  DijkstraOptions opt;
  opt.region = northern.data();
  DijkstraSolver graph(m);
  uint32_t source = 0;
  while (!northern[source]) ++source;
  graph.run(Vertex(source), opt);
  for (uint32_t v = 0; v < m.n_vertices(); ++v)
    EXPECT_EQ(graph.distance(Vertex(v)) != kInfiniteDistance, northern[v] != 0);
}

TEST(Geodesic, predecessor_path_is_a_chain_of_edges_of_the_reported_length) {
  const SurfaceMesh m = make_mesh(torus(2.0, 0.6, 24, 12));
  DijkstraSolver graph(m);
  graph.run(Vertex(0));
  const Vertex target(150);
  const std::vector<Vertex> path = graph.path_to(target);
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), Vertex(0));
  EXPECT_EQ(path.back(), target);
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) {
    bool adjacent = false;
    m.for_each_neighbor(path[i - 1], [&](Vertex w) { adjacent |= w == path[i]; });
    EXPECT_TRUE(adjacent);
    length += (m.position(path[i]) - m.position(path[i - 1])).norm();
  }
  EXPECT_NEAR(length, graph.distance(target), 1e-12);
  EXPECT_FALSE(graph.predecessor(Vertex(0)).is_valid());
}

TEST(Geodesic, other_components_are_unreachable) {
  const SurfaceMesh m = make_mesh(two_spheres());
  const uint32_t half = m.n_vertices() / 2;
  const std::vector<double> graph = dijkstra_distances(m, {Vertex(0)});
  const std::vector<double> heat = heat_method_distances(m, {Vertex(0)});
  for (uint32_t v = 0; v < m.n_vertices(); ++v) {
    EXPECT_EQ(std::isinf(graph[v]), v >= half);
    EXPECT_EQ(std::isinf(heat[v]), v >= half);
  }
  // Sources on both components: each component measures from its own source.
  const std::vector<double> both = heat_method_distances(m, {Vertex(0), Vertex(half)});
  for (uint32_t v = 0; v < half; ++v) EXPECT_NEAR(both[v], heat[v], 1e-9);
  const VertexComponents comp = vertex_components(m);
  EXPECT_EQ(comp.count, 2u);
  EXPECT_EQ(comp.label[0], 0u);
  EXPECT_EQ(comp.label[half], 1u);
}

TEST(Geodesic, invalid_sources_are_rejected) {
  const SurfaceMesh m = make_mesh(icosphere(1));
  DijkstraSolver graph(m);
  HeatMethodSolver heat(m);
  auto code_of = [](auto&& call) {
    try {
      call();
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::kInternal;
  };
  EXPECT_EQ(code_of([&] { graph.run(Vertex(m.n_vertices())); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { heat.compute({Vertex(9999)}); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { heat.compute({}); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { farthest_pair(m, Vertex(500)); }), ErrorCode::kInvalidArgument);
  HeatMethodOptions bad;
  bad.time_factor = -1.0;
  EXPECT_EQ(code_of([&] { HeatMethodSolver s(m, bad); }), ErrorCode::kInvalidArgument);
}

TEST(Geodesic, farthest_pair_on_a_cylinder_spans_its_analytic_diameter) {
  const SurfaceMesh m = cylinder_mesh(48);
  const FarthestPair pair = farthest_pair(m, Vertex(0));
  const double diameter = std::hypot(kPi, 4.0);  // opposite points on opposite rims
  EXPECT_NEAR(std::abs(m.position(pair.a).z() - m.position(pair.b).z()), 4.0, 1e-9);
  // The graph distance overestimates by the zig-zag factor but not by more than ~10%.
  EXPECT_GT(pair.distance, 0.99 * diameter);
  EXPECT_LT(pair.distance, 1.10 * diameter);
  // The accurate distance between the two vertices is the diameter.
  HeatMethodOptions crane;
  crane.time_factor = 1.0;
  const std::vector<double> d = heat_method_distances(m, {pair.a}, crane);
  EXPECT_NEAR(d[pair.b.idx], diameter, 0.02 * diameter);
  ASSERT_FALSE(pair.path.empty());
  EXPECT_EQ(pair.path.front(), pair.a);
  EXPECT_EQ(pair.path.back(), pair.b);
  // Deterministic: the same call gives the same pair.
  const FarthestPair again = farthest_pair(m, Vertex(0));
  EXPECT_EQ(again.a, pair.a);
  EXPECT_EQ(again.b, pair.b);
}

TEST(Geodesic, farthest_pairs_reports_one_pair_per_component) {
  const SurfaceMesh m = make_mesh(two_spheres());
  const std::vector<FarthestPair> pairs = farthest_pairs(m);
  ASSERT_EQ(pairs.size(), 2u);
  const uint32_t half = m.n_vertices() / 2;
  EXPECT_LT(pairs[0].a.idx, half);
  EXPECT_LT(pairs[0].b.idx, half);
  EXPECT_GE(pairs[1].a.idx, half);
  EXPECT_GE(pairs[1].b.idx, half);
  for (const FarthestPair& p : pairs) {
    EXPECT_GT(p.distance, kPi);        // at least half a great circle of the unit sphere
    EXPECT_LT(p.distance, 1.15 * kPi);
  }
}

TEST(Geodesic, integral_geodesic_on_a_sphere_is_the_same_everywhere) {
  const SurfaceMesh m = make_mesh(icosphere(3));
  IntegralGeodesicSolver solver(m);
  const double analytic = 2.0 * kPi * kPi;  // integral of R*theta over the unit sphere
  double lo = kInfiniteDistance, hi = 0.0;
  for (uint32_t v = 0; v < m.n_vertices(); v += 37) {
    const double g = solver.evaluate(Vertex(v));
    lo = std::min(lo, g);
    hi = std::max(hi, g);
  }
  EXPECT_LT((hi - lo) / lo, 0.01);
  EXPECT_NEAR(lo, analytic, 0.02 * analytic);
  EXPECT_EQ(solver.evaluations(), (m.n_vertices() + 36) / 37);

  IntegralGeodesicOptions graph;
  graph.solver = GeodesicSolver::kDijkstra;
  const double g_graph = integral_geodesic(m, Vertex(0), graph);
  EXPECT_GT(g_graph, analytic);  // the edge graph overestimates
  EXPECT_LT(g_graph, 1.15 * analytic);
}

TEST(Geodesic, integral_geodesic_ignores_other_components) {
  const SurfaceMesh pair = make_mesh(two_spheres());
  const SurfaceMesh single = make_mesh(icosphere(2));
  EXPECT_NEAR(integral_geodesic(pair, Vertex(3)), integral_geodesic(single, Vertex(3)), 1e-9);
}

TEST(Geodesic, normalized_integral_geodesic_maps_the_range_to_unit_interval) {
  EXPECT_DOUBLE_EQ(normalized_integral_geodesic(10.0, 10.0, 30.0), 0.0);
  EXPECT_DOUBLE_EQ(normalized_integral_geodesic(20.0, 10.0, 30.0), 0.5);
  EXPECT_DOUBLE_EQ(normalized_integral_geodesic(30.0, 10.0, 30.0), 1.0);
  EXPECT_DOUBLE_EQ(normalized_integral_geodesic(40.0, 10.0, 30.0), 1.0);
  EXPECT_DOUBLE_EQ(normalized_integral_geodesic(5.0, 7.0, 7.0), 0.0);
}

TriangleSoup bumpy_sphere() {
  TriangleSoup s = icosphere(3);
  for (auto& p : s.positions) {
    const double k = 1.0 + 0.15 * std::sin(5.0 * p[0]) * std::sin(4.0 * p[1] + 1.0) * std::sin(3.0 * p[2] + 2.0);
    for (double& x : p) x *= k;
  }
  return s;
}

TEST(Geodesic, hierarchical_centre_is_within_one_percent_of_the_exact_minimum) {
  const TriangleSoup shapes[] = {capsule(0.4, 3.0, 16, 24, 4), torus(1.0, 0.35, 32, 12), bumpy_sphere()};
  for (GeodesicSolver kind : {GeodesicSolver::kDijkstra, GeodesicSolver::kHeatMethod}) {
    SurfaceCentreOptions options;
    options.integral.solver = kind;
    for (const TriangleSoup& s : shapes) {
      const SurfaceMesh m = make_mesh(s);
      const SurfaceCentre exact = exact_surface_centre(m, options);
      const SurfaceCentre fast = hierarchical_surface_centre(m, options);
      EXPECT_EQ(exact.evaluations, m.n_vertices());
      EXPECT_LE(fast.integral_geodesic, 1.01 * exact.integral_geodesic);
      EXPECT_GE(fast.integral_geodesic, exact.integral_geodesic);
      EXPECT_LT(fast.evaluations, m.n_vertices() / 2);
      EXPECT_GE(fast.levels, 2u);
    }
  }
}

TEST(Geodesic, sampled_centre_is_within_one_percent_of_the_exact_minimum) {
  const TriangleSoup shapes[] = {capsule(0.4, 3.0, 16, 24, 4), torus(1.0, 0.35, 32, 12), bumpy_sphere()};
  for (const TriangleSoup& s : shapes) {
    const SurfaceMesh m = make_mesh(s);
    const SurfaceCentre exact = exact_surface_centre(m);
    IntegralGeodesicSolver solver(m, SurfaceCentreOptions().integral);
    const SurfaceCentre sampled = sampled_surface_centre(solver, m);
    EXPECT_LE(sampled.integral_geodesic, 1.01 * exact.integral_geodesic);
    EXPECT_GE(sampled.integral_geodesic, exact.integral_geodesic);
    EXPECT_LT(sampled.evaluations, m.n_vertices() / 4);
    EXPECT_LT(sampled.evaluations, hierarchical_surface_centre(m).evaluations);
  }
}

TEST(Geodesic, capsule_centre_lies_on_its_waist) {
  const SurfaceMesh m = make_mesh(capsule(0.4, 3.0, 16, 24, 4));
  const SurfaceCentre c = hierarchical_surface_centre(m);
  EXPECT_LT(std::abs(m.position(c.centre).z()), 0.2);  // total length 3.8
  const SurfaceCentre again = hierarchical_surface_centre(m);
  EXPECT_EQ(again.centre, c.centre);  // deterministic
}

TEST(Geodesic, surface_centre_searches_the_largest_component_by_default) {
  TriangleSoup s = icosphere(2);
  const uint32_t offset = static_cast<uint32_t>(s.positions.size());
  const TriangleSoup big = icosphere(2, 3.0);
  for (auto p : big.positions) s.positions.push_back({p[0] + 10.0, p[1], p[2]});
  for (auto t : big.triangles) s.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const SurfaceMesh m = make_mesh(s);
  EXPECT_GE(hierarchical_surface_centre(m).centre.idx, offset);
  SurfaceCentreOptions small;
  small.component = Vertex(0);
  EXPECT_LT(hierarchical_surface_centre(m, small).centre.idx, offset);
}

}  // namespace
}  // namespace topomatch
