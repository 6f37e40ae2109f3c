#include "geodesic/surface_centre.h"

#include "core/error.h"
#include "geodesic/farthest_pair.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace topomatch {
namespace {

// Vertices of the chosen component (ascending) and its area.
std::vector<uint32_t> component_vertices(const SurfaceMesh& mesh, const std::vector<double>& area, Vertex wanted,
                                         double& component_area) {
  const uint32_t n = mesh.n_vertices();
  if (n == 0) fail(ErrorCode::kEmptyMesh, "surface centre: mesh has no vertex");
  if (wanted.is_valid() && wanted.idx >= n) fail(ErrorCode::kInvalidArgument, "surface centre: vertex out of range");
  const VertexComponents comp = vertex_components(mesh);
  uint32_t chosen = 0;
  if (wanted.is_valid()) {
    chosen = comp.label[wanted.idx];
  } else {
    std::vector<double> comp_area(comp.count, 0.0);
    for (uint32_t v = 0; v < n; ++v) comp_area[comp.label[v]] += area[v];
    for (uint32_t c = 1; c < comp.count; ++c)
      if (comp_area[c] > comp_area[chosen]) chosen = c;
  }
  std::vector<uint32_t> verts;
  component_area = 0.0;
  for (uint32_t v = 0; v < n; ++v)
    if (comp.label[v] == chosen) {
      verts.push_back(v);
      component_area += area[v];
    }
  return verts;
}

// Extract_Center_Point: along the partition's Dijkstra diameter path, the vertex whose
// area-weighted distance sum over the partition is smallest (the sum is read as over the
// partition, "the center vertex of the region", which needs no full field per path vertex).
Vertex extract_center_point(DijkstraSolver& graph, const std::vector<uint32_t>& part, std::vector<uint8_t>& mask,
                            const std::vector<double>& area) {
  for (uint32_t v : part) mask[v] = 1;
  DijkstraOptions inside;
  inside.region = mask.data();
  const FarthestPair diameter = farthest_pair(graph, Vertex(part.front()), inside);
  Vertex best = diameter.path.front();
  double best_sum = kInfiniteDistance;
  for (Vertex c : diameter.path) {
    graph.run(c, inside);
    double sum = 0.0;
    for (uint32_t q : graph.settled()) sum += graph.distance(Vertex(q)) * area[q];
    if (sum < best_sum) {
      best_sum = sum;
      best = c;
    }
  }
  for (uint32_t v : part) mask[v] = 0;
  return best;
}

}  // namespace

SurfaceCentre hierarchical_surface_centre(IntegralGeodesicSolver& solver, const SurfaceMesh& mesh,
                                          const SurfaceCentreOptions& options) {
  if (!(options.radius_factor > 0.0) || !(options.stop_area_fraction > 0.0))
    fail(ErrorCode::kInvalidArgument, "surface centre: radius_factor and stop_area_fraction must be positive");
  const std::vector<double>& area = solver.vertex_area();
  if (area.size() != mesh.n_vertices()) fail(ErrorCode::kInvalidArgument, "surface centre: solver built for another mesh");
  double total_area = 0.0;
  std::vector<uint32_t> region = component_vertices(mesh, area, options.component, total_area);
  DijkstraSolver& graph = solver.graph();
  const uint32_t first_evaluation = solver.evaluations();

  SurfaceCentre result;
  result.centre = Vertex(region.front());
  result.integral_geodesic = kInfiniteDistance;
  if (region.size() == 1) {
    result.integral_geodesic = solver.evaluate(result.centre);
    result.evaluations = 1;
    return result;
  }
  std::vector<uint8_t> open(mesh.n_vertices(), 0), mask(mesh.n_vertices(), 0);
  double r = options.radius_factor * std::sqrt(total_area);
  // The radius halves every round and the round stops below a fixed area, so the loop is short.
  for (uint32_t round = 0; round < 64 && !region.empty(); ++round) {
    ++result.levels;
    // Mesh_Partitioning: grow a radius-r Dijkstra ball from the lowest unvisited vertex through
    // unvisited vertices of the region, until every vertex is in a partition.
    for (uint32_t v : region) open[v] = 1;
    DijkstraOptions ball;
    ball.max_distance = r;
    ball.region = open.data();
    for (uint32_t seed : region) {
      if (!open[seed]) continue;
      graph.run(Vertex(seed), ball);
      std::vector<uint32_t> part = graph.settled();
      for (uint32_t v : part) open[v] = 0;
      std::sort(part.begin(), part.end());
      const Vertex c = extract_center_point(graph, part, mask, area);
      const double g = solver.evaluate(c);
      if (g < result.integral_geodesic) {
        result.integral_geodesic = g;
        result.centre = c;
      }
    }
    // The next round partitions the radius-r ball around the best centre so far rather than the
    // best partition itself: a centre near a partition border (or a sliver partition left over
    // by the greedy growth) would otherwise cut the true minimum off.
    DijkstraOptions around;
    around.max_distance = r;
    graph.run(result.centre, around);
    region = graph.settled();
    std::sort(region.begin(), region.end());
    double region_area = 0.0;
    for (uint32_t v : region) region_area += area[v];
    // Sec. 5.3.2.2 step 4: stop once the partition to be refined is below 0.005 area(S).
    if (region_area < options.stop_area_fraction * total_area || region.size() <= 1) break;
    r *= 0.5;
  }
  result.evaluations = solver.evaluations() - first_evaluation;
  return result;
}

SurfaceCentre sampled_surface_centre(IntegralGeodesicSolver& solver, const SurfaceMesh& mesh,
                                     const SurfaceCentreOptions& options, uint32_t samples) {
  if (samples == 0) fail(ErrorCode::kInvalidArgument, "surface centre: samples must be positive");
  const std::vector<double>& area = solver.vertex_area();
  if (area.size() != mesh.n_vertices()) fail(ErrorCode::kInvalidArgument, "surface centre: solver built for another mesh");
  double total_area = 0.0;
  const std::vector<uint32_t> region = component_vertices(mesh, area, options.component, total_area);
  DijkstraSolver& graph = solver.graph();
  const uint32_t first_evaluation = solver.evaluations();
  const uint32_t n = mesh.n_vertices();
  samples = std::min<uint32_t>(samples, static_cast<uint32_t>(region.size()));
  // Farthest-point sampling; each base's field is kept to build its Voronoi cell and G.
  std::vector<std::vector<double>> fields;
  std::vector<double> nearest(n, kInfiniteDistance);
  std::vector<uint32_t> owner(n, 0);
  uint32_t next = region.front();
  for (uint32_t k = 0; k < samples; ++k) {
    solver.check();
    graph.run(Vertex(next));
    fields.push_back(graph.distances());
    const std::vector<double>& d = fields.back();
    double far = -1;
    uint32_t far_vertex = next;
    for (uint32_t v : region) {
      if (d[v] < nearest[v]) nearest[v] = d[v], owner[v] = k;
      if (nearest[v] > far) far = nearest[v], far_vertex = v;
    }
    if (far <= 0) break;
    next = far_vertex;
  }
  std::vector<double> cell(fields.size(), 0.0);
  for (uint32_t v : region) cell[owner[v]] += area[v];
  Vertex best(region.front());
  double best_approx = kInfiniteDistance;
  for (uint32_t v : region) {
    double g = 0;
    for (size_t k = 0; k < fields.size(); ++k) g += cell[k] * fields[k][v];
    if (g < best_approx) best_approx = g, best = Vertex(v);
  }
  // Exact descent over 1-rings from the approximate minimum.
  SurfaceCentre result;
  result.centre = best;
  result.integral_geodesic = solver.evaluate(best);
  const auto& off = mesh.adjacency_offsets();
  const auto& adj = mesh.adjacency_targets();
  std::vector<uint8_t> seen(n, 0);
  seen[best.idx] = 1;
  for (int step = 0; step < 256; ++step) {
    Vertex step_best = result.centre;
    double step_g = result.integral_geodesic;
    for (uint32_t k = off[result.centre.idx]; k < off[result.centre.idx + 1]; ++k) {
      const uint32_t w = adj[k];
      if (seen[w]) continue;
      seen[w] = 1;
      const double g = solver.evaluate(Vertex(w));
      if (g < step_g) step_g = g, step_best = Vertex(w);
    }
    if (step_best == result.centre) break;
    result.centre = step_best;
    result.integral_geodesic = step_g;
    ++result.levels;
  }
  result.evaluations = solver.evaluations() - first_evaluation + static_cast<uint32_t>(fields.size());
  return result;
}

SurfaceCentre hierarchical_surface_centre(const SurfaceMesh& mesh, const SurfaceCentreOptions& options) {
  IntegralGeodesicSolver solver(mesh, options.integral);
  return hierarchical_surface_centre(solver, mesh, options);
}

SurfaceCentre exact_surface_centre(const SurfaceMesh& mesh, const SurfaceCentreOptions& options) {
  IntegralGeodesicSolver solver(mesh, options.integral);
  double total_area = 0.0;
  const std::vector<uint32_t> verts = component_vertices(mesh, solver.vertex_area(), options.component, total_area);
  SurfaceCentre result;
  result.integral_geodesic = kInfiniteDistance;
  for (uint32_t v : verts) {
    const double g = solver.evaluate(Vertex(v));
    if (g < result.integral_geodesic) {
      result.integral_geodesic = g;
      result.centre = Vertex(v);
    }
  }
  result.evaluations = solver.evaluations();
  return result;
}

}  // namespace topomatch
