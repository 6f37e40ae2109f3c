// Geodesics on a mesh: distances from sources, the farthest pair, the integral geodesic and the
// surface centre.
#include "c_api/api.h"

#include "geodesic/dijkstra.h"
#include "geodesic/farthest_pair.h"
#include "geodesic/fast_marching.h"
#include "geodesic/heat_method.h"
#include "geodesic/surface_centre.h"

using namespace topomatch::capi;

extern "C" {

tm_status tm_mesh_geodesic_distance(tm_context* context, const tm_mesh* mesh, const uint32_t* sources,
                                    size_t source_count, tm_geodesic_method method, double* out,
                                    size_t capacity) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, sources && source_count > 0, "at least one source vertex is required");
  TM_REQUIRE(context, method >= TM_GEODESIC_DIJKSTRA && method <= TM_GEODESIC_FAST_MARCHING,
             "unknown tm_geodesic_method");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  const uint32_t n = mesh->mesh.n_vertices();
  const char* const too_small = "distances need %zu doubles";
  tm_status st;
  // The length is known before the sources are read and the distances solved: a short buffer costs nothing.
  if (!room_for(context, n, out, capacity, nullptr, too_small, st)) return st;
  std::vector<tp::Vertex> src;
  src.reserve(source_count);
  for (size_t i = 0; i < source_count; ++i) {
    if (sources[i] >= n) return report(context, TM_ERROR_OUT_OF_RANGE, "source %zu is not a vertex", i);
    src.emplace_back(sources[i]);
  }
  const std::vector<double> d = method == TM_GEODESIC_DIJKSTRA ? tp::dijkstra_distances(mesh->mesh, src)
                                : method == TM_GEODESIC_HEAT   ? tp::heat_method_distances(mesh->mesh, src)
                                                               : tp::fast_marching_distances(mesh->mesh, src);
  return copy_out(context, d, out, capacity, nullptr, too_small);
  TM_API_END(context)
}

tm_status tm_mesh_farthest_pair(tm_context* context, const tm_mesh* mesh, uint32_t out_vertices[2],
                                double* out_distance) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, out_vertices && out_distance, "output pointer is NULL");
  const std::vector<tp::FarthestPair> pairs = tp::farthest_pairs(mesh->mesh);
  if (pairs.empty()) return report(context, TM_ERROR_INVALID_MESH, "the mesh has no vertices");
  // The component of largest extent stands for the mesh.
  const auto best =
      std::max_element(pairs.begin(), pairs.end(),
                       [](const tp::FarthestPair& a, const tp::FarthestPair& b) { return a.distance < b.distance; });
  out_vertices[0] = best->a.idx;
  out_vertices[1] = best->b.idx;
  *out_distance = best->distance;
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_mesh_integral_geodesic(tm_context* context, const tm_mesh* mesh, const uint32_t* vertices, size_t count,
                                    tm_geodesic_method method, double* out) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, (vertices && out) || count == 0, "vertices or out is NULL");
  TM_REQUIRE(context, method >= TM_GEODESIC_DIJKSTRA && method <= TM_GEODESIC_FAST_MARCHING,
             "unknown tm_geodesic_method");
  for (size_t i = 0; i < count; ++i)
    if (vertices[i] >= mesh->mesh.n_vertices())
      return report(context, TM_ERROR_OUT_OF_RANGE, "vertex %zu is out of range", i);
  tp::IntegralGeodesicOptions o;
  o.solver = to_solver(method);
  tp::IntegralGeodesicSolver solver(mesh->mesh, o);
  for (size_t i = 0; i < count; ++i) out[i] = solver.evaluate(tp::Vertex(vertices[i]));
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_mesh_surface_centre(tm_context* context, const tm_mesh* mesh, tm_geodesic_method method, int32_t exact,
                                 tm_centre_result* result) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, result, "result is NULL");
  TM_REQUIRE(context, caller_end<tm_centre_result>(result->struct_size) != 0,
             "tm_centre_result.struct_size is below the first release's (set it to sizeof)");
  TM_REQUIRE(context, method >= TM_GEODESIC_DIJKSTRA && method <= TM_GEODESIC_FAST_MARCHING,
             "unknown tm_geodesic_method");
  tp::SurfaceCentreOptions o;
  o.integral.solver = to_solver(method);
  const tp::SurfaceCentre c =
      exact ? tp::exact_surface_centre(mesh->mesh, o) : tp::hierarchical_surface_centre(mesh->mesh, o);
  tm_centre_result r;
  std::memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  r.vertex = c.centre.idx;
  r.integral_geodesic = c.integral_geodesic;
  r.evaluations = c.evaluations;
  write_result(result, r);
  return TM_OK;
  TM_API_END(context)
}

}  // extern "C"
