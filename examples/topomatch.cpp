// topomatch: the command-line tool. Uses the public C ABI only, as any host would.
//
//   topomatch info MESH... [--method heat|dijkstra] [--exact-centre] [--json]
//   topomatch generate CLASS -o OUT [--seed N] [--resolution R] [--noise X] [--limb-scale S] [--rest]
//   topomatch demo [MESH...]
#include "topomatch.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

const char* kUsage =
    "usage: topomatch COMMAND [ARGS]\n"
    "\n"
    "commands:\n"
    "  info MESH...       load and repair meshes; print statistics, what repair changed and a\n"
    "                     geodesic summary (diameter, distance field, surface centre)\n"
    "  generate CLASS     write a synthetic articulated creature (biped, quadruped, hand,\n"
    "                     octopus, snake, table)\n"
    "  demo [MESH...]     the main job: info on the given meshes, or on one generated creature\n"
    "                     of every class when none is given\n"
    "\n"
    "topomatch COMMAND --help shows the options of a command.\n";

const char* kInfoUsage =
    "usage: topomatch info MESH... [--method heat|dijkstra] [--exact-centre] [--json]\n"
    "  --method M       geodesic solver for the distance field and the centre (default heat)\n"
    "  --exact-centre   also compute the exact argmin of the integral geodesic (slow: one field\n"
    "                   per vertex) and compare it with the hierarchical search\n"
    "  --json           one JSON object per mesh\n"
    "  --keep-largest   keep only the largest connected component\n";

const char* kGenerateUsage =
    "usage: topomatch generate CLASS -o OUT.off [--seed N] [--resolution R] [--noise X]\n"
    "                          [--limb-scale S] [--rest]\n"
    "  CLASS            biped, quadruped, hand, octopus, snake or table\n"
    "  --seed N         pose and noise seed (default 1)\n"
    "  --resolution R   grid cells along the longest side, 40..512 (default 64)\n"
    "  --noise X        normal displacement in mean edge lengths, 0..0.5 (default 0)\n"
    "  --limb-scale S   limb length factor, 0.5..1.6 (default 1)\n"
    "  --rest           rest pose instead of a random one\n";

const char* kDemoUsage =
    "usage: topomatch demo [MESH...]\n"
    "  With meshes: the same as `topomatch info`. Without: generates one creature of every\n"
    "  class (written to ./topomatch-demo/), then loads each back and prints its summary.\n";

struct InfoSettings {
  tm_geodesic_method method = TM_GEODESIC_HEAT;
  bool exact_centre = false;
  bool json = false;
  bool keep_largest = false;
};

int fail(tm_context* ctx, tm_status st, const std::string& what) {
  std::fprintf(stderr, "topomatch: %s: %s (%s)\n", what.c_str(), tm_context_last_error(ctx), tm_status_string(st));
  return 2;
}

bool has_help(int argc, char** argv) {
  for (int i = 0; i < argc; ++i)
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) return true;
  return false;
}

int info_one(tm_context* ctx, const char* path, const InfoSettings& s) {
  tm_mesh_options options;
  tm_mesh_options_init(&options);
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
  const char* method = s.method == TM_GEODESIC_HEAT ? "heat" : "dijkstra";
  if (s.json) {
    std::printf(
        "{\"path\":\"%s\",\"vertices\":%llu,\"faces\":%llu,\"edges\":%llu,\"components\":%u,\"boundary_loops\":%u,"
        "\"genus\":%lld,\"area\":%.9g,\"bbox_min\":[%.9g,%.9g,%.9g],\"bbox_max\":[%.9g,%.9g,%.9g],"
        "\"repair\":{\"input_vertices\":%llu,\"input_faces\":%llu,\"polygons_triangulated\":%u,\"welded\":%u,"
        "\"degenerate_removed\":%u,\"duplicates_removed\":%u,\"non_manifold_edges_split\":%u,"
        "\"non_manifold_vertices_split\":%u,\"faces_flipped\":%u,\"components_removed\":%u,\"orientable\":%s},"
        "\"geodesic\":{\"method\":\"%s\",\"farthest_pair\":[%u,%u],\"diameter_dijkstra\":%.9g,"
        "\"field_max\":%.9g,\"field_mean\":%.9g,\"centre\":%u,\"centre_integral_geodesic\":%.9g,"
        "\"centre_evaluations\":%u",
        path, (unsigned long long)info.vertex_count, (unsigned long long)info.face_count,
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
    std::printf("  geodesic  farthest pair %u - %u, edge distance %.6g  (%.1f ms)\n", pair[0], pair[1], diameter, pair_ms);
    std::printf("            %s field from %u: max %.6g, mean %.6g over %zu vertices  (%.1f ms)\n", method, pair[0], far,
                mean, reached, field_ms);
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
      if (m == "heat") {
        s.method = TM_GEODESIC_HEAT;
      } else if (m == "dijkstra") {
        s.method = TM_GEODESIC_DIJKSTRA;
      } else {
        std::fprintf(stderr, "topomatch: unknown --method %s (heat or dijkstra)\n", m.c_str());
        return 1;
      }
    } else if (a == "--exact-centre") {
      s.exact_centre = true;
    } else if (a == "--json") {
      s.json = true;
    } else if (a == "--keep-largest") {
      s.keep_largest = true;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "topomatch: unknown option %s\n%s", a.c_str(), kInfoUsage);
      return 1;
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
  if (parse_info_args(argc, argv, s, paths)) return 1;
  if (paths.empty()) {
    std::fprintf(stderr, "%s", kInfoUsage);
    return 1;
  }
  int rc = 0;
  for (const char* p : paths) rc = std::max(rc, info_one(ctx, p, s));
  return rc;
}

bool parse_class(const std::string& name, tm_creature_class& out) {
  for (tm_creature_class c = 0; tm_creature_class_name(c); ++c)
    if (name == tm_creature_class_name(c)) {
      out = c;
      return true;
    }
  return false;
}

int cmd_generate(tm_context* ctx, int argc, char** argv) {
  if (has_help(argc, argv)) {
    std::printf("%s", kGenerateUsage);
    return 0;
  }
  tm_creature_options c;
  tm_creature_options_init(&c);
  const char* out = nullptr;
  bool have_class = false;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    const bool value = i + 1 < argc;
    if (a == "-o" && value) {
      out = argv[++i];
    } else if (a == "--seed" && value) {
      c.seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--resolution" && value) {
      c.resolution = std::atof(argv[++i]);
    } else if (a == "--noise" && value) {
      c.noise = std::atof(argv[++i]);
    } else if (a == "--limb-scale" && value) {
      c.limb_length_scale = std::atof(argv[++i]);
    } else if (a == "--rest") {
      c.pose_amplitude = 0;
    } else if (!have_class && a[0] != '-' && parse_class(a, c.creature)) {
      have_class = true;
    } else {
      std::fprintf(stderr, "topomatch: unexpected argument %s\n%s", a.c_str(), kGenerateUsage);
      return 1;
    }
  }
  if (!have_class || !out) {
    std::fprintf(stderr, "%s", kGenerateUsage);
    return 1;
  }
  tm_mesh* mesh = nullptr;
  tm_status st = tm_mesh_create_creature(ctx, &c, nullptr, &mesh);
  if (st != TM_OK) return fail(ctx, st, "generate");
  st = tm_mesh_save(ctx, mesh, out, TM_FORMAT_AUTO, 0);
  tm_mesh_destroy(mesh);
  if (st != TM_OK) return fail(ctx, st, out);
  std::printf("wrote %s\n", out);
  return 0;
}

int cmd_demo(tm_context* ctx, int argc, char** argv) {
  if (has_help(argc, argv)) {
    std::printf("%s", kDemoUsage);
    return 0;
  }
  InfoSettings s;
  std::vector<const char*> paths;
  if (parse_info_args(argc, argv, s, paths)) return 1;
  std::vector<std::string> generated;
  if (paths.empty()) {
    std::system("mkdir -p topomatch-demo");
    for (tm_creature_class c = 0; tm_creature_class_name(c); ++c) {
      tm_creature_options o;
      tm_creature_options_init(&o);
      o.creature = c;
      o.seed = 7 + static_cast<uint64_t>(c);
      o.resolution = 96;
      tm_mesh* mesh = nullptr;
      tm_status st = tm_mesh_create_creature(ctx, &o, nullptr, &mesh);
      if (st != TM_OK) return fail(ctx, st, "generate");
      generated.push_back(std::string("topomatch-demo/") + tm_creature_class_name(c) + ".off");
      st = tm_mesh_save(ctx, mesh, generated.back().c_str(), TM_FORMAT_OFF, 0);
      tm_mesh_destroy(mesh);
      if (st != TM_OK) return fail(ctx, st, generated.back());
    }
    std::printf("generated %zu synthetic creatures in topomatch-demo/ (no mesh given)\n\n", generated.size());
    for (const std::string& g : generated) paths.push_back(g.c_str());
  }
  int rc = 0;
  for (const char* p : paths) rc = std::max(rc, info_one(ctx, p, s));
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::printf("%s", kUsage);
    return argc < 2 ? 1 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::printf("topomatch %s\n", tm_version_string());
    return 0;
  }
  if (tm_version() != TOPOMATCH_VERSION) {
    std::fprintf(stderr, "topomatch: library version %s does not match the header\n", tm_version_string());
    return 2;
  }
  tm_context* ctx = nullptr;
  if (tm_context_create(nullptr, &ctx) != TM_OK) return 2;
  const std::string cmd = argv[1];
  int rc;
  if (cmd == "info") {
    rc = cmd_info(ctx, argc - 2, argv + 2);
  } else if (cmd == "generate") {
    rc = cmd_generate(ctx, argc - 2, argv + 2);
  } else if (cmd == "demo") {
    rc = cmd_demo(ctx, argc - 2, argv + 2);
  } else {
    std::fprintf(stderr, "topomatch: unknown command %s\n%s", cmd.c_str(), kUsage);
    rc = 1;
  }
  tm_context_destroy(ctx);
  return rc;
}
