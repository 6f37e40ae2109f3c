// topomatch info MESH...: load and repair, the statistics, what repair changed and a geodesic summary.
#include "commands.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace cli {
namespace {

const char* kInfoUsage =
    "usage: topomatch info MESH... [--method fast-marching|heat|dijkstra] [--exact-centre] [--json]\n"
    "  --method M       geodesic solver for the distance field and the centre (default\n"
    "                   fast-marching)\n"
    "  --exact-centre   also compute the exact argmin of the integral geodesic (slow: one field\n"
    "                   per vertex) and compare it with the hierarchical search\n"
    "  --json           one JSON object per mesh, one per line\n"
    "  --keep-largest   keep only the largest connected component\n";

}  // namespace

int info_one(tm_context* ctx, const char* path, const InfoSettings& s) {
  tm_mesh_options options;
  tm_mesh_options_init(&options, sizeof options);
  options.keep_largest_component = s.keep_largest;
  tm_mesh* mesh = nullptr;
  const auto t_load = Clock::now();
  tm_status st = tm_mesh_load(ctx, path, &options, &mesh);
  const double load_ms = ms_since(t_load);
  if (st != TM_OK) return fail(ctx, st, path);
  tm_mesh_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  tm_mesh_get_info(ctx, mesh, &info);

  uint32_t pair[2] = {0, 0};
  double diameter = 0;
  auto t0 = Clock::now();
  st = tm_mesh_farthest_pair(ctx, mesh, pair, &diameter);
  const double pair_ms = ms_since(t0);
  if (st != TM_OK) {
    tm_mesh_destroy(mesh);
    return fail(ctx, st, path);
  }
  std::vector<double> field(info.vertex_count);
  t0 = Clock::now();
  st = tm_mesh_geodesic_distance(ctx, mesh, &pair[0], 1, s.method, field.data(), field.size());
  const double field_ms = ms_since(t0);
  if (st != TM_OK) {
    tm_mesh_destroy(mesh);
    return fail(ctx, st, path);
  }
  double far = 0, mean = 0;
  size_t reached = 0;
  for (double d : field)
    if (std::isfinite(d)) {
      far = std::max(far, d);
      mean += d;
      ++reached;
    }
  mean = reached ? mean / reached : 0;
  tm_centre_result centre;
  std::memset(&centre, 0, sizeof centre);
  centre.struct_size = sizeof centre;
  t0 = Clock::now();
  st = tm_mesh_surface_centre(ctx, mesh, s.method, 0, &centre);
  const double centre_ms = ms_since(t0);
  if (st != TM_OK) {
    tm_mesh_destroy(mesh);
    return fail(ctx, st, path);
  }
  tm_centre_result exact;
  std::memset(&exact, 0, sizeof exact);
  exact.struct_size = sizeof exact;
  double exact_ms = 0;
  if (s.exact_centre) {
    t0 = Clock::now();
    st = tm_mesh_surface_centre(ctx, mesh, s.method, 1, &exact);
    exact_ms = ms_since(t0);
    if (st != TM_OK) {
      tm_mesh_destroy(mesh);
      return fail(ctx, st, path);
    }
  }
  const char* method = s.method == TM_GEODESIC_HEAT       ? "heat"
                       : s.method == TM_GEODESIC_DIJKSTRA ? "dijkstra"
                                                          : "fast-marching";
  if (s.json) {
    std::printf(
        "{\"path\":%s,\"vertices\":%llu,\"faces\":%llu,\"edges\":%llu,\"components\":%u,\"boundary_loops\":%u,"
        "\"genus\":%lld,\"area\":%.9g,\"bbox_min\":[%.9g,%.9g,%.9g],\"bbox_max\":[%.9g,%.9g,%.9g],"
        "\"repair\":{\"input_vertices\":%llu,\"input_faces\":%llu,\"polygons_triangulated\":%u,\"welded\":%u,"
        "\"degenerate_removed\":%u,\"duplicates_removed\":%u,\"non_manifold_edges_split\":%u,"
        "\"non_manifold_vertices_split\":%u,\"faces_flipped\":%u,\"components_removed\":%u,\"orientable\":%s},"
        "\"geodesic\":{\"method\":\"%s\",\"farthest_pair\":[%u,%u],\"diameter_dijkstra\":%.9g,"
        "\"field_max\":%.9g,\"field_mean\":%.9g,\"centre\":%u,\"centre_integral_geodesic\":%.9g,"
        "\"centre_evaluations\":%u",
        json_string(path).c_str(), (unsigned long long)info.vertex_count, (unsigned long long)info.face_count,
        (unsigned long long)info.edge_count, info.component_count, info.boundary_loop_count, (long long)info.genus,
        info.surface_area, info.bbox_min[0], info.bbox_min[1], info.bbox_min[2], info.bbox_max[0], info.bbox_max[1],
        info.bbox_max[2], (unsigned long long)info.input_vertex_count, (unsigned long long)info.input_face_count,
        info.polygons_triangulated, info.vertices_welded, info.degenerate_faces_removed, info.duplicate_faces_removed,
        info.non_manifold_edges_split, info.non_manifold_vertices_split, info.faces_flipped, info.components_removed,
        info.orientable ? "true" : "false", method, pair[0], pair[1], diameter, far, mean, centre.vertex,
        centre.integral_geodesic, centre.evaluations);
    if (s.exact_centre)
      std::printf(",\"exact_centre\":%u,\"exact_integral_geodesic\":%.9g", exact.vertex, exact.integral_geodesic);
    std::printf("},\"ms\":{\"load_repair\":%.3f,\"farthest_pair\":%.3f,\"field\":%.3f,\"centre\":%.3f}}\n", load_ms,
                pair_ms, field_ms, centre_ms);
  } else {
    std::printf("%s\n", path);
    std::printf("  mesh      %llu vertices, %llu faces, %llu edges; %u component(s), %u boundary loop(s), genus %lld\n",
                (unsigned long long)info.vertex_count, (unsigned long long)info.face_count,
                (unsigned long long)info.edge_count, info.component_count, info.boundary_loop_count,
                (long long)info.genus);
    std::printf("  geometry  area %.6g, box [%.4g %.4g %.4g] - [%.4g %.4g %.4g]\n", info.surface_area, info.bbox_min[0],
                info.bbox_min[1], info.bbox_min[2], info.bbox_max[0], info.bbox_max[1], info.bbox_max[2]);
    std::printf(
        "  repair    read %llu vertices / %llu faces (%u polygons triangulated); welded %u, dropped %u degenerate + %u "
        "duplicate faces,\n            split %u edges + %u vertices, flipped %u faces, removed %u components%s\n",
        (unsigned long long)info.input_vertex_count, (unsigned long long)info.input_face_count,
        info.polygons_triangulated, info.vertices_welded, info.degenerate_faces_removed, info.duplicate_faces_removed,
        info.non_manifold_edges_split, info.non_manifold_vertices_split, info.faces_flipped, info.components_removed,
        info.orientable ? "" : "; not orientable (cut)");
    std::printf("  geodesic  farthest pair %u - %u, edge distance %.6g  (%.1f ms)\n", pair[0], pair[1], diameter,
                pair_ms);
    std::printf("            %s field from %u: max %.6g, mean %.6g over %zu vertices  (%.1f ms)\n", method, pair[0],
                far, mean, reached, field_ms);
    std::printf("            surface centre %u, integral geodesic %.6g, %u evaluations  (%.1f ms)\n", centre.vertex,
                centre.integral_geodesic, centre.evaluations, centre_ms);
    if (s.exact_centre)
      std::printf("            exact centre %u, integral geodesic %.6g (hierarchical is %+.3f%%)  (%.1f ms)\n",
                  exact.vertex, exact.integral_geodesic,
                  100.0 * (centre.integral_geodesic / exact.integral_geodesic - 1.0), exact_ms);
    std::printf("  time      load + repair %.1f ms\n", load_ms);
  }
  tm_mesh_destroy(mesh);
  return 0;
}

int parse_info_args(int argc, char** argv, InfoSettings& s, std::vector<const char*>& paths) {
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--method" && i + 1 < argc) {
      const std::string m = argv[++i];
      if (m == "fast-marching") {
        s.method = TM_GEODESIC_FAST_MARCHING;
      } else if (m == "heat") {
        s.method = TM_GEODESIC_HEAT;
      } else if (m == "dijkstra") {
        s.method = TM_GEODESIC_DIJKSTRA;
      } else {
        return usage_error("unknown --method " + m + " (fast-marching, heat or dijkstra)", kInfoUsage);
      }
    } else if (a == "--exact-centre") {
      s.exact_centre = true;
    } else if (a == "--json") {
      s.json = true;
    } else if (a == "--keep-largest") {
      s.keep_largest = true;
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option " + a, kInfoUsage);
    } else {
      paths.push_back(argv[i]);
    }
  }
  return 0;
}

int cmd_info(tm_context* ctx, int argc, char** argv) {
  if (has_help(argc, argv)) {
    std::printf("%s", kInfoUsage);
    return 0;
  }
  InfoSettings s;
  std::vector<const char*> paths;
  if (const int rc = parse_info_args(argc, argv, s, paths)) return rc;
  if (paths.empty()) return usage_error("", kInfoUsage);
  int rc = 0;
  for (const char* p : paths) rc = std::max(rc, info_one(ctx, p, s));
  return rc;
}

}  // namespace cli
