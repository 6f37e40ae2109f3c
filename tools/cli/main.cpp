// topomatch: the command-line tool. Meshes and signatures go through the public C ABI, as any
// host's would; the retrieval evaluation and its plots use the library's eval stage directly.
//
//   topomatch info MESH... [--method fast-marching|heat|dijkstra] [--exact-centre]
//   topomatch generate CLASS -o OUT [--seed N] [--resolution R] [--noise X] [--limb-scale S] [--rest]
//   topomatch describe MESH... -o OUT
//   topomatch distance A B        topomatch match A B
//   topomatch export-features MESH -o OUT.ply
//   topomatch eval DATASET_DIR [--matrix FILE] [--classes a,b] [--method bdla|d2|mlsd|strings|mrg|fused|heat] [--out
//   DIR] topomatch index build|add|info ...   topomatch query LIBRARY.tmi INPUT [-k K]  (cli_index.cpp) topomatch demo
//   [MESH...]
// Every command takes --json (cli_common.h: JSON on stdout, errors as JSON on stderr).
#include "topomatch.h"

#include "cli_common.h"

#include "eval/plot_svg.h"
#include "eval/rerank.h"
#include "eval/retrieval_metrics.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include <cerrno>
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
    "  describe MESH...   meshes to signature files (-o OUT)\n"
    "  distance A B       EMD between two signatures or meshes\n"
    "  match A B          the feature correspondence behind the distance\n"
    "  export-features M  a PLY coloured by bounded region, rings and points marked\n"
    "  eval DATASET_DIR   retrieval figures (NN, FT, ST, E, DCG) on a labelled set\n"
    "  index build|add|info  a metric index of signatures (exact k-NN by EMD), saved to a file\n"
    "  query LIB INPUT    the nearest library entries to a mesh or signature\n"
    "  demo [MESH...]     the main job: a retrieval over a generated library of creatures, or\n"
    "                     info on the given meshes\n"
    "\n"
    "topomatch COMMAND --help shows the options of a command; topomatch --version the version.\n"
    "\n"
    "--json (any command, anywhere after it): the results as JSON on stdout instead of text:\n"
    "  one object per line per input for info, describe and demo MESH... (JSON Lines), one\n"
    "  object for every other command. An error is then one object on stderr,\n"
    "  {\"error\": \"...\", \"status\": \"TM_ERROR_...\"}, with the same exit code. Strings are\n"
    "  UTF-8 (bytes of a path that are not UTF-8 become U+FFFD).\n"
    "A progress bar is drawn on stderr only when stderr is a terminal.\n"
    "\n"
    "exit codes:\n"
    "  0  success\n"
    "  1  usage error: unknown command or option, missing or malformed argument\n"
    "  2  the operation failed: an input cannot be read or is invalid, an output cannot be\n"
    "     written, the library rejected an option value (the message and status say which)\n"
    "     (several inputs: 2 if any failed; the others are still processed)\n";

const char* kInfoUsage =
    "usage: topomatch info MESH... [--method fast-marching|heat|dijkstra] [--exact-centre] [--json]\n"
    "  --method M       geodesic solver for the distance field and the centre (default\n"
    "                   fast-marching)\n"
    "  --exact-centre   also compute the exact argmin of the integral geodesic (slow: one field\n"
    "                   per vertex) and compare it with the hierarchical search\n"
    "  --json           one JSON object per mesh, one per line\n"
    "  --keep-largest   keep only the largest connected component\n";

const char* kGenerateUsage =
    "usage: topomatch generate CLASS -o OUT.off [--seed N] [--resolution R] [--noise X]\n"
    "                          [--limb-scale S] [--rest] [--json]\n"
    "  CLASS            biped, quadruped, hand, octopus, snake or table\n"
    "  --seed N         pose and noise seed (default 1)\n"
    "  --resolution R   grid cells along the longest side, 40..512 (default 64)\n"
    "  --noise X        normal displacement in mean edge lengths, 0..0.5 (default 0)\n"
    "  --limb-scale S   limb length factor, 0.5..1.6 (default 1)\n"
    "  --rest           rest pose instead of a random one\n"
    "  --json           {\"path\", \"class\", \"seed\", \"resolution\", \"vertices\", \"faces\", \"genus\"}\n";

const char* kDemoUsage =
    "usage: topomatch demo [MESH...] [--json]\n"
    "  Without meshes: builds a library of synthetic articulated creatures (six poses of each\n"
    "  of six classes), describes every one, then queries it with a new pose of each class and\n"
    "  prints the ranked results. With meshes: the same as `topomatch info`.\n"
    "  --json  one object: the library, each query's five nearest models and the count of\n"
    "          correct nearest neighbours (with meshes: one object per mesh per line, as info)\n";

struct InfoSettings {
  tm_geodesic_method method = TM_GEODESIC_FAST_MARCHING;
  bool exact_centre = false;
  bool json = false;
  bool keep_largest = false;
};

using cli::bad_number;
using cli::fail;
using cli::has_help;
using cli::json_string;
using cli::parse_real;
using cli::parse_u32;
using cli::parse_u64;
using cli::Progress;
using cli::usage_error;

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
  tm_creature_options_init(&c, sizeof c);
  const char* out = nullptr;
  bool have_class = false;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    const bool value = i + 1 < argc;
    if (a == "-o" && value) {
      out = argv[++i];
    } else if (a == "--seed" && value) {
      if (!parse_u64(argv[++i], c.seed)) return bad_number(a, argv[i], kGenerateUsage);
    } else if (a == "--resolution" && value) {
      if (!parse_real(argv[++i], c.resolution)) return bad_number(a, argv[i], kGenerateUsage);
    } else if (a == "--noise" && value) {
      if (!parse_real(argv[++i], c.noise)) return bad_number(a, argv[i], kGenerateUsage);
    } else if (a == "--limb-scale" && value) {
      if (!parse_real(argv[++i], c.limb_length_scale)) return bad_number(a, argv[i], kGenerateUsage);
    } else if (a == "--rest") {
      c.pose_amplitude = 0;
    } else if (a == "--json") {
    } else if (!have_class && a[0] != '-' && parse_class(a, c.creature)) {
      have_class = true;
    } else {
      return usage_error("unexpected argument " + a, kGenerateUsage);
    }
  }
  if (!have_class || !out) return usage_error(have_class ? "-o OUT is missing" : "", kGenerateUsage);
  tm_mesh* mesh = nullptr;
  tm_status st = tm_mesh_create_creature(ctx, &c, nullptr, &mesh);
  if (st != TM_OK) return fail(ctx, st, "generate");
  st = tm_mesh_save(ctx, mesh, out, TM_FORMAT_AUTO, 0);
  tm_mesh_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  if (st == TM_OK) tm_mesh_get_info(ctx, mesh, &info);
  tm_mesh_destroy(mesh);
  if (st != TM_OK) return fail(ctx, st, out);
  if (cli::json_mode()) {
    std::printf(
        "{\"path\":%s,\"class\":%s,\"seed\":%llu,\"resolution\":%.9g,\"vertices\":%llu,\"faces\":%llu,"
        "\"genus\":%lld}\n",
        json_string(out).c_str(), json_string(tm_creature_class_name(c.creature)).c_str(), (unsigned long long)c.seed,
        c.resolution, (unsigned long long)info.vertex_count, (unsigned long long)info.face_count,
        (long long)info.genus);
  } else {
    std::printf("wrote %s\n", out);
  }
  return 0;
}

// ---- signatures ---------------------------------------------------------------------------

// The heat kind's describe parameters beyond the shared --spectrum, for describe and eval.
#define TM_CLI_HEAT_USAGE                                                                             \
  "  --eigenpairs N  heat and fused: Laplacian eigenpairs in the heat kernel's sum (1..1000,\n"       \
  "              default 60)\n"                                                                       \
  "  --heat-times K, --heat-min-time T, --heat-max-time T  heat and fused: K diffusion times\n"       \
  "              log-spaced in [T_min, T_max] for the unit-area mesh (defaults 7, 10^-2.2, 10^0.2)\n" \
  "  --heat-quantiles Q  heat and fused: area-weighted quantiles per time (1..64, default 10)\n"       \
  "  --proxy N   describe a mesh of more than N vertices through a proxy of at most N (quadric\n"     \
  "              edge collapse, topology kept); default 5000; 0: the mesh itself\n"

const char* kDescribeUsage =
    "usage: topomatch describe MESH... -o OUT [--method heat|bdla|d2|mlsd|strings|mrg|fused] [--seeds N]\n"
    "                          [--exact-integral] [--mrg-resolution R] [--spectrum N] [--eigenpairs N]\n"
    "                          [--heat-times K] [--heat-min-time T] [--heat-max-time T]\n"
    "                          [--heat-quantiles Q] [--proxy N] [--json]\n"
    "  One mesh: OUT is the signature file. Several: OUT is a folder that receives one\n"
    "  <name>.tms per mesh. A progress bar is shown on a terminal.\n"
    "  --method M  heat (the default: the kind that does best held out, docs/HELD_OUT.md);\n"
    "              bdla: thesis ch. 5, Bi-Directional LSD Analysis + EMD;\n"
    "              d2: Osada 2001 shape distribution; mlsd: thesis ch. 4, Modified LSD points +\n"
    "              bipartite matching; strings: Hong & Kim, topological strings of Shape\n"
    "              Diameter Function values + Hungarian matching; mrg: Hilaga 2001\n"
    "              multiresolution Reeb graph of the integral geodesic (64 intervals, 128 base\n"
    "              vertices) + topology matching; fused: the bdla and strings signatures of\n"
    "              the mesh together with its heat signature, compared by (EMD + 0.4 x\n"
    "              strings distance) x heat distance^0.5; heat: heat kernel signature\n"
    "              (Sun 2009) quantiles from 60 Laplacian eigenpairs and the eigenvalues\n"
    "              lambda_1..lambda_20, L1 of the quantiles + 0.008 x ShapeDNA's L2\n"
    "  --seeds N   Modified LSD seeds (bdla; default 4: the farthest pair and two more)\n"
    "  --exact-integral  strings: the exact integral geodesic (one field per vertex, slow)\n"
    "                    instead of Hilaga's approximation from 128 base vertices\n"
    "  --mrg-resolution R  2^R mu intervals at the finest level (mrg; 1..10, default 6)\n"
    "  --spectrum N  heat and fused: eigenvalues kept beside the quantiles (0..59, default 20;\n"
    "              0 writes the format version 1 descriptor)\n" TM_CLI_HEAT_USAGE
    "  --json      one object per input, one per line: {\"input\", \"output\", \"method\",\n"
    "              \"features\", \"ms\"}; a failed input is an error object on stderr\n";
const char* kDistanceUsage =
    "usage: topomatch distance A B [--json]\n"
    "  A and B are signature files (.tms) or meshes, described on the fly with the other's kind\n"
    "  (both meshes: the default kind, heat). Prints the kind's distance.\n"
    "  --json  {\"a\", \"b\", \"distance\"}\n";
const char* kMatchUsage =
    "usage: topomatch match A B [--json]\n"
    "  The EMD and the flow that realises it: which topological points and rings of A were\n"
    "  (a mesh is described as BDLA unless the other argument is a signature of another kind)\n"
    "  matched to which of B, with how much mass (largest first) and at what ground distance.\n"
    "  --json  {\"a\", \"b\", \"distance\", \"flow\": [{\"from\", \"from_kind\", \"from_vertex\", \"to\", ...}]}\n";
const char* kExportUsage =
    "usage: topomatch export-features MESH -o OUT.ply [--json]\n"
    "  Writes the mesh as an ascii PLY with a colour per bounded region, ring vertices dark,\n"
    "  protrusion tips (topological points) white, for any mesh viewer.\n"
    "  --json  {\"input\", \"output\", \"vertices\", \"faces\", \"regions\", \"points\", \"rings\",\n"
    "          \"features\": [{\"kind\", \"vertex\", \"region\", \"position\", \"weight\"}]}\n";
const char* kEvalUsage =
    "usage: topomatch eval DATASET_DIR [--json] [--matrix FILE] [--classes a,b,...]\n"
    "                      [--method heat|bdla|d2|mlsd|strings|mrg|fused]\n"
    "                      [--out DIR] [--baseline FILE.json] [--curves PR.csv]... [--seeds N]\n"
    "                      [--mrg-resolution R] [--spectrum N] [--spectrum-weight W] [--eigenpairs N]\n"
    "                      [--heat-times K] [--heat-min-time T] [--heat-max-time T] [--heat-quantiles Q]\n"
    "                      [--proxy N] [--from-matrix FILE] [--rerank rl-sim|k-reciprocal|diffusion]\n"
    "                      [--rerank-k K] [--rerank-iterations T] [--rerank-list L] [--rerank-k2 K2]\n"
    "                      [--rerank-lambda X] [--rerank-alpha A]\n"
    "  Reads DATASET_DIR/labels.csv (a header, then a line per model: its columns named file or\n"
    "  path, and class; other columns ignored), describes every model, ranks every model\n"
    "  against all others and prints NN, FT, ST, E (first 32) and DCG with the Princeton Shape\n"
    "  Benchmark definitions, and the median time per stage.\n"
    "  --out DIR      write pr.csv and pr.svg (precision-recall) there (default: DATASET_DIR's name\n"
    "                 under ./eval-out)\n"
    "  --baseline F   add the curves of a baselines JSON file to the plot\n"
    "  --curves F     add the curves of an earlier eval's pr.csv to the plot (repeatable)\n"
    "  --matrix FILE  write the full distance matrix as CSV in the row order of labels.csv\n"
    "  --method M     heat (heat kernel signature, Sun 2009; the default), bdla (thesis ch. 5),\n"
    "                 d2 (Osada 2001), mlsd (thesis ch. 4), strings (Hong & Kim), mrg (Hilaga\n"
    "                 2001) or fused (bdla + strings + heat); see describe --help\n"
    "  --seeds N      Modified LSD seeds (bdla; default 4)\n"
    "  --exact-integral  strings: the exact integral geodesic instead of the sampled one\n"
    "  --alpha A      strings: Eq. 4 penalty slope (default 0.2)\n"
    "  --heat-exponent B  fused: the power of the heat distance that multiplies the rest\n"
    "                 (default 0.5; 0 leaves the heat part out)\n"
    "  --spectrum-weight W  heat and fused's heat part: the weight of the eigenvalues' term\n"
    "                 (ShapeDNA's L2 of lambda_i / i) beside the HKS quantiles (default 0.008; 0\n"
    "                 leaves it out)\n"
    "  --mrg-resolution R  2^R mu intervals at the finest level (mrg; default 6)\n"
    "  --spectrum N   heat and fused: eigenvalues kept (default 20; see describe --help)\n" TM_CLI_HEAT_USAGE
    "  --from-matrix FILE  rank this distance matrix instead of describing the models: CSV, one row\n"
    "                 per model evaluated (after --classes), in labels.csv's order, as --matrix writes\n"
    "  --rerank M     re-rank the library against itself before the figures are computed\n"
    "                 (docs/RERANK.md; default none: the distances' own ranking): rl-sim (ranked-\n"
    "                 list similarity, Pedronette & Torres 2013), k-reciprocal (k-reciprocal\n"
    "                 encoding, Zhong et al. 2017) or diffusion (manifold ranking on the k-NN graph,\n"
    "                 Iscen et al. 2017). --matrix still writes the distances, not the re-ranking\n"
    "  --rerank-k K   rl-sim: neighbourhood of the first round, counting the query (default 15);\n"
    "                 k-reciprocal: k1, reciprocal neighbours (default 20); diffusion: neighbours in\n"
    "                 the graph (default 10)\n"
    "  --rerank-iterations T  rl-sim: rounds, k growing by one each (default 3)\n"
    "  --rerank-list L  rl-sim: entries of each list re-sorted (default 0: all)\n"
    "  --rerank-k2 K2   k-reciprocal: query expansion over the K2 nearest, counting the query\n"
    "                 (default 6; 1: none)\n"
    "  --rerank-lambda X  k-reciprocal: weight of the original distance, 0 .. 1 (default 0.3)\n"
    "  --rerank-alpha A   diffusion: 0 < A < 1 (default 0.99)\n"
    "  --json         one object: the figures, the median times, the re-ranking (\"rerank\": its\n"
    "                 method and settings) and the precision-recall curve\n";

// TM_CLI_HEAT_USAGE's options: chained from tm_describe_options.next (tm_heat_describe_options)
// when any is given.
struct HeatFlags {
  tm_heat_describe_options link;
  bool given = false;
  HeatFlags() { tm_heat_describe_options_init(&link, sizeof link); }
  // argv[i] is one of the options above with its value: 1 read (i moved past the value), 0 not one
  // of them, -1 a bad value (reported; *rc is the exit code).
  int parse(int argc, char** argv, int& i, const char* usage, int* rc) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return 0;
    bool ok;
    if (a == "--eigenpairs")
      ok = parse_u32(argv[i + 1], link.eigenpairs);
    else if (a == "--heat-times")
      ok = parse_u32(argv[i + 1], link.times);
    else if (a == "--heat-min-time")
      ok = parse_real(argv[i + 1], link.min_time);
    else if (a == "--heat-max-time")
      ok = parse_real(argv[i + 1], link.max_time);
    else if (a == "--heat-quantiles")
      ok = parse_u32(argv[i + 1], link.quantiles);
    else
      return 0;
    ++i;
    if (!ok) {
      *rc = bad_number(a, argv[i], usage);
      return -1;
    }
    given = true;
    return 1;
  }
  // After every option is read: the link (with --spectrum's value) chained when any was given.
  void chain(tm_describe_options& o) {
    if (!given) return;
    link.spectrum = o.heat_spectrum;
    o.next = &link;
  }
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string stem(const std::string& path) {
  std::string b = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  const size_t dot = b.find_last_of('.');
  return dot == std::string::npos ? b : b.substr(0, dot);
}

// A signature from a .tms file, or by describing a mesh with the kind's default options.
tm_status obtain_signature(tm_context* ctx, const std::string& path, tm_signature_kind kind, tm_signature** out,
                           tm_mesh** mesh_out = nullptr) {
  if (ends_with(path, ".tms")) return tm_signature_load(ctx, path.c_str(), out);
  tm_mesh* mesh = nullptr;
  tm_status st = tm_mesh_load(ctx, path.c_str(), nullptr, &mesh);
  if (st != TM_OK) return st;
  tm_describe_options o;
  tm_describe_options_init(&o, sizeof o);
  o.kind = kind;
  st = tm_signature_compute(ctx, mesh, &o, out);
  if (mesh_out && st == TM_OK) {
    *mesh_out = mesh;
  } else {
    tm_mesh_destroy(mesh);
  }
  return st;
}

int cmd_describe(tm_context* ctx, int argc, char** argv) {
  if (has_help(argc, argv)) {
    std::printf("%s", kDescribeUsage);
    return 0;
  }
  std::vector<std::string> inputs;
  tm_describe_options o;
  tm_describe_options_init(&o, sizeof o);
  std::string out, method = cli::kind_name(o.kind);  // the library's default kind
  HeatFlags heat;
  for (int i = 0; i < argc; ++i) {
    int rc = 0;
    if (const int r = heat.parse(argc, argv, i, kDescribeUsage, &rc)) {
      if (r < 0) return rc;
      continue;
    }
    const std::string a = argv[i];
    if (a == "-o" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--seeds" && i + 1 < argc) {
      if (!parse_u32(argv[++i], o.seed_count)) return bad_number(a, argv[i], kDescribeUsage);
    } else if (a == "--exact-integral") {
      o.strings_exact_integral = 1;
    } else if (a == "--mrg-resolution" && i + 1 < argc) {
      if (!parse_u32(argv[++i], o.mrg_resolution)) return bad_number(a, argv[i], kDescribeUsage);
    } else if (a == "--spectrum" && i + 1 < argc) {
      if (!parse_u32(argv[++i], o.heat_spectrum)) return bad_number(a, argv[i], kDescribeUsage);
    } else if (a == "--proxy" && i + 1 < argc) {
      if (!parse_u32(argv[++i], o.proxy_vertices)) return bad_number(a, argv[i], kDescribeUsage);
    } else if (a == "--method" && i + 1 < argc) {
      method = argv[++i];
      if (!cli::parse_method(method, &o.kind))
        return usage_error("unknown --method " + method + " (bdla, d2, mlsd, strings, mrg, fused or heat)",
                           kDescribeUsage);
    } else if (a == "--json") {
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option " + a, kDescribeUsage);
    } else {
      inputs.push_back(a);
    }
  }
  if (inputs.empty() || out.empty()) return usage_error(inputs.empty() ? "" : "-o OUT is missing", kDescribeUsage);
  heat.chain(o);
  const bool folder = inputs.size() > 1;
  if (folder && !cli::make_directories(out)) return fail("cannot create folder " + out + ": " + std::strerror(errno));
  Progress progress;
  int rc = 0;
  for (size_t i = 0; i < inputs.size(); ++i) {
    progress.show(i, inputs.size(), inputs[i]);
    tm_mesh* mesh = nullptr;
    tm_status st = tm_mesh_load(ctx, inputs[i].c_str(), nullptr, &mesh);
    tm_signature* sig = nullptr;
    const auto t0 = Clock::now();
    if (st == TM_OK) st = tm_signature_compute(ctx, mesh, &o, &sig);
    const double ms = ms_since(t0);
    const std::string target = folder ? out + "/" + stem(inputs[i]) + ".tms" : out;
    if (st == TM_OK) st = tm_signature_save(ctx, sig, target.c_str());
    if (st != TM_OK) {
      progress.interrupt();
      rc = fail(ctx, st, inputs[i]);
    } else if (cli::json_mode()) {
      size_t n = 0;
      tm_signature_feature_count(ctx, sig, &n);
      std::printf("{\"input\":%s,\"output\":%s,\"method\":%s,\"features\":%zu,\"ms\":%.3f}\n",
                  json_string(inputs[i]).c_str(), json_string(target).c_str(), json_string(method).c_str(), n, ms);
      std::fflush(stdout);
    } else if (!progress.enabled) {
      size_t n = 0;
      tm_signature_feature_count(ctx, sig, &n);
      std::printf("%s -> %s (%zu features, %.0f ms)\n", inputs[i].c_str(), target.c_str(), n, ms);
    }
    tm_signature_destroy(sig);
    tm_mesh_destroy(mesh);
  }
  progress.show(inputs.size(), inputs.size(), "done");
  return rc;
}

// The two signatures named by argv[0] and argv[1]; on failure nothing is left allocated and the
// exit code is returned. A mesh is described with the kind of the other argument when that is a
// signature file, else with `kind`.
int obtain_pair(tm_context* ctx, char** argv, tm_signature_kind kind, tm_signature** a, tm_signature** b) {
  const bool second_first = !ends_with(argv[0], ".tms") && ends_with(argv[1], ".tms");
  tm_signature** first = second_first ? b : a;
  tm_signature** second = second_first ? a : b;
  const char* first_path = argv[second_first ? 1 : 0];
  const char* second_path = argv[second_first ? 0 : 1];
  tm_status st = obtain_signature(ctx, first_path, kind, first);
  if (st != TM_OK) return fail(ctx, st, first_path);
  if (ends_with(first_path, ".tms")) tm_signature_get_kind(ctx, *first, &kind);
  st = obtain_signature(ctx, second_path, kind, second);
  if (st != TM_OK) {
    tm_signature_destroy(*first);
    *first = nullptr;
    return fail(ctx, st, second_path);
  }
  return 0;
}

// The two positional arguments of distance and match (A B); --json is the only option.
int parse_pair(int argc, char** argv, const char* usage, std::vector<char*>& pair) {
  for (int i = 0; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) continue;
    if (argv[i][0] == '-' && argv[i][1]) return usage_error(std::string("unknown option ") + argv[i], usage);
    pair.push_back(argv[i]);
  }
  if (pair.size() != 2) return usage_error(pair.size() < 2 ? "" : "expected two inputs, A and B", usage);
  return 0;
}

int cmd_distance(tm_context* ctx, int argc, char** argv) {
  if (has_help(argc, argv)) {
    std::printf("%s", kDistanceUsage);
    return 0;
  }
  std::vector<char*> pair;
  if (const int rc = parse_pair(argc, argv, kDistanceUsage, pair)) return rc;
  argv = pair.data();
  const bool json = cli::json_mode();
  tm_signature *a = nullptr, *b = nullptr;
  tm_describe_options defaults;
  tm_describe_options_init(&defaults, sizeof defaults);
  if (const int rc = obtain_pair(ctx, argv, defaults.kind, &a, &b)) return rc;
  tm_status st = TM_OK;
  double d = 0;
  st = tm_signature_distance(ctx, a, b, nullptr, &d);
  tm_signature_destroy(a);
  tm_signature_destroy(b);
  if (st != TM_OK) return fail(ctx, st, "distance");
  if (json) {
    std::printf("{\"a\":%s,\"b\":%s,\"distance\":%.17g}\n", json_string(argv[0]).c_str(), json_string(argv[1]).c_str(),
                d);
  } else {
    std::printf("%.9g\n", d);
  }
  return 0;
}

int cmd_match(tm_context* ctx, int argc, char** argv) {
  if (has_help(argc, argv)) {
    std::printf("%s", kMatchUsage);
    return 0;
  }
  std::vector<char*> pair;
  if (const int rc = parse_pair(argc, argv, kMatchUsage, pair)) return rc;
  argv = pair.data();
  const bool json = cli::json_mode();
  tm_signature *a = nullptr, *b = nullptr;
  // Meshes are described as BDLA, the default kind with a correspondence.
  if (const int rc = obtain_pair(ctx, argv, TM_SIGNATURE_BDLA, &a, &b)) return rc;
  size_t n = 0, na = 0, nb = 0;
  double d = 0;
  tm_status st = tm_signature_match(ctx, a, b, nullptr, nullptr, 0, &n, &d);
  std::vector<tm_flow> flow(n);
  if (st == TM_OK) st = tm_signature_match(ctx, a, b, nullptr, flow.data(), flow.size(), &n, &d);
  if (st != TM_OK) {  // report before another call replaces the context's message
    const int rc = fail(ctx, st, "match");
    tm_signature_destroy(a);
    tm_signature_destroy(b);
    return rc;
  }
  tm_signature_kind sig_kind = TM_SIGNATURE_BDLA;
  tm_signature_get_kind(ctx, a, &sig_kind);
  tm_signature_feature_count(ctx, a, &na);
  tm_signature_feature_count(ctx, b, &nb);
  std::vector<tm_feature> fa(na), fb(nb);
  tm_signature_get_features(ctx, a, fa.data(), na);
  tm_signature_get_features(ctx, b, fb.data(), nb);
  tm_signature_destroy(a);
  tm_signature_destroy(b);
  auto kind = [](const tm_feature& f) { return f.kind == TM_FEATURE_RING ? "ring" : "point"; };
  if (json) {
    std::printf("{\"a\":%s,\"b\":%s,\"distance\":%.17g,\"flow\":[", json_string(argv[0]).c_str(),
                json_string(argv[1]).c_str(), d);
    for (size_t i = 0; i < n; ++i) {
      const tm_feature &x = fa[flow[i].from], &y = fb[flow[i].to];
      std::printf(
          "%s{\"from\":%u,\"from_kind\":\"%s\",\"from_vertex\":%u,\"to\":%u,\"to_kind\":\"%s\",\"to_vertex\":%u,"
          "\"mass\":%.9g,\"cost\":%.9g}",
          i ? "," : "", flow[i].from, kind(x), x.vertex, flow[i].to, kind(y), y.vertex, flow[i].mass, flow[i].cost);
    }
    std::printf("]}\n");
  } else {
    // Only BDLA's distance is an EMD; the other kinds' distances come from their own matchings.
    const char* what = sig_kind == TM_SIGNATURE_BDLA      ? "EMD"
                       : sig_kind == TM_SIGNATURE_MLSD    ? "MLSD distance (1 - Eq. 4.11)"
                       : sig_kind == TM_SIGNATURE_STRINGS ? "strings distance (Eq. 5)"
                       : sig_kind == TM_SIGNATURE_MRG     ? "MRG distance (1 - SIM)"
                       : sig_kind == TM_SIGNATURE_FUSED
                           ? "fused distance (EMD + w x strings distance; the flow is the EMD's)"
                           : "distance";
    std::printf("%s %.9g over %zu matched pairs (A: %zu features, B: %zu)\n", what, d, n, na, nb);
    std::printf("  %-22s    %-22s %8s %8s\n", "A feature", "B feature", "mass", "cost");
    for (size_t i = 0; i < n; ++i) {
      const tm_feature &x = fa[flow[i].from], &y = fb[flow[i].to];
      char l[64], r[64];
      // An MRG node is a region, not a vertex (vertex UINT32_MAX): its mu interval instead.
      auto label = [&](char* out, size_t size, uint32_t index, const tm_feature& f) {
        if (f.vertex == UINT32_MAX)
          std::snprintf(out, size, "#%u node mu[%u]", index, f.region);
        else
          std::snprintf(out, size, "#%u %s @v%u", index, kind(f), f.vertex);
      };
      label(l, sizeof l, flow[i].from, x);
      label(r, sizeof r, flow[i].to, y);
      std::printf("  %-22s -> %-22s %8.4f %8.4f\n", l, r, flow[i].mass, flow[i].cost);
    }
  }
  return 0;
}

int cmd_export_features(tm_context* ctx, int argc, char** argv) {
  if (has_help(argc, argv)) {
    std::printf("%s", kExportUsage);
    return 0;
  }
  std::string in, out;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-o" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--json") {
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option " + a, kExportUsage);
    } else if (!in.empty()) {
      return usage_error("one MESH only (got " + in + " and " + a + ")", kExportUsage);
    } else {
      in = a;
    }
  }
  if (in.empty() || out.empty()) return usage_error(in.empty() ? "" : "-o OUT.ply is missing", kExportUsage);
  if (ends_with(in, ".tms")) return usage_error("export-features needs a mesh, not a signature: " + in, kExportUsage);
  tm_signature* sig = nullptr;
  tm_mesh* mesh = nullptr;
  tm_status st = obtain_signature(ctx, in, TM_SIGNATURE_BDLA, &sig, &mesh);  // the kind with regions
  if (st != TM_OK || !mesh) {
    tm_signature_destroy(sig);
    return fail(ctx, st, in);
  }
  tm_mesh_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  tm_mesh_get_info(ctx, mesh, &info);
  std::vector<double> pos(3 * info.vertex_count);
  std::vector<uint32_t> idx(3 * info.face_count), region(info.vertex_count);
  tm_mesh_get_positions(ctx, mesh, pos.data(), pos.size());
  tm_mesh_get_indices(ctx, mesh, idx.data(), idx.size());
  st = tm_signature_get_vertex_regions(ctx, sig, region.data(), region.size());
  if (st != TM_OK) {  // report before another call replaces the context's message
    const int rc = fail(ctx, st, in);
    tm_signature_destroy(sig);
    tm_mesh_destroy(mesh);
    return rc;
  }
  size_t nf = 0;
  tm_signature_feature_count(ctx, sig, &nf);
  std::vector<tm_feature> features(nf);
  tm_signature_get_features(ctx, sig, features.data(), nf);
  tm_signature_destroy(sig);
  tm_mesh_destroy(mesh);
  // A ring vertex is one whose neighbour lies in another region; colour regions by a fixed palette.
  std::vector<char> ring(info.vertex_count, 0), tip(info.vertex_count, 0);
  for (size_t f = 0; f < info.face_count; ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t u = idx[3 * f + k], v = idx[3 * f + (k + 1) % 3];
      if (region[u] != region[v]) ring[u] = ring[v] = 1;
    }
  for (const tm_feature& f : features)
    if (f.kind == TM_FEATURE_POINT && f.vertex < info.vertex_count) tip[f.vertex] = 1;
  static const unsigned char palette[12][3] = {{230, 159, 0},   {86, 180, 233},  {0, 158, 115},   {240, 228, 66},
                                               {0, 114, 178},   {213, 94, 0},    {204, 121, 167}, {153, 153, 153},
                                               {166, 206, 227}, {178, 223, 138}, {251, 154, 153}, {202, 178, 214}};
  std::ostringstream ply;
  ply << "ply\nformat ascii 1.0\ncomment topomatch export-features: colour = bounded region, dark = ring, white = "
         "topological point\nelement vertex "
      << info.vertex_count << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int region\n"
      << "element face " << info.face_count << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t v = 0; v < info.vertex_count; ++v) {
    const unsigned char* c = palette[region[v] % 12];
    int r = c[0], g = c[1], b = c[2];
    if (ring[v]) r /= 4, g /= 4, b /= 4;
    if (tip[v]) r = g = b = 255;
    ply << static_cast<float>(pos[3 * v]) << ' ' << static_cast<float>(pos[3 * v + 1]) << ' '
        << static_cast<float>(pos[3 * v + 2]) << ' ' << r << ' ' << g << ' ' << b << ' ' << region[v] << '\n';
  }
  for (size_t f = 0; f < info.face_count; ++f)
    ply << "3 " << idx[3 * f] << ' ' << idx[3 * f + 1] << ' ' << idx[3 * f + 2] << '\n';
  std::ofstream file(out, std::ios::binary);
  file << ply.str();
  file.close();
  if (!file) return fail("cannot write " + out + ": " + std::strerror(errno));
  if (cli::json_mode()) {
    uint32_t regions = 0;
    size_t points = 0;
    for (uint32_t r : region) regions = std::max(regions, r + 1);
    for (const tm_feature& f : features) points += f.kind == TM_FEATURE_POINT;
    std::printf(
        "{\"input\":%s,\"output\":%s,\"vertices\":%llu,\"faces\":%llu,\"regions\":%u,\"points\":%zu,"
        "\"rings\":%zu,\"features\":[",
        json_string(in).c_str(), json_string(out).c_str(), (unsigned long long)info.vertex_count,
        (unsigned long long)info.face_count, regions, points, nf - points);
    for (size_t i = 0; i < nf; ++i) {
      const tm_feature& f = features[i];
      std::printf("%s{\"kind\":\"%s\",\"vertex\":%u,\"region\":%u,\"position\":[%.9g,%.9g,%.9g],\"weight\":%.9g}",
                  i ? "," : "", f.kind == TM_FEATURE_RING ? "ring" : "point", f.vertex, f.region, f.position[0],
                  f.position[1], f.position[2], f.weight);
    }
    std::printf("]}\n");
  } else {
    std::printf("wrote %s: %zu features, regions coloured\n", out.c_str(), nf);
  }
  return 0;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep))
    if (!cur.empty()) out.push_back(cur);
  return out;
}

// The curves of a pr.csv written by eval ("method,recall,precision", names quoted when needed),
// in the order they first appear; empty when the file cannot be read.
std::vector<topomatch::NamedCurve> read_curves_csv(const std::string& path) {
  std::vector<topomatch::NamedCurve> curves;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return curves;  // header
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::string name;
    size_t at = 0;
    if (!line.empty() && line[0] == '"') {
      for (at = 1; at < line.size(); ++at) {
        if (line[at] == '"' && at + 1 < line.size() && line[at + 1] == '"') {
          name += '"';
          ++at;
        } else if (line[at] == '"') {
          ++at;
          break;
        } else {
          name += line[at];
        }
      }
    } else {
      at = line.find(',');
      if (at == std::string::npos) continue;
      name = line.substr(0, at);
    }
    if (at >= line.size() || line[at] != ',') continue;
    const std::vector<std::string> values = split(line.substr(at + 1), ',');
    if (values.size() != 2) continue;
    if (curves.empty() || curves.back().name != name) {
      auto it =
          std::find_if(curves.begin(), curves.end(), [&](const topomatch::NamedCurve& c) { return c.name == name; });
      if (it == curves.end()) {
        curves.push_back({name, {}, {}});
      } else {
        std::rotate(it, it + 1, curves.end());  // keep appending to the last entry
      }
    }
    curves.back().recall.push_back(std::strtod(values[0].c_str(), nullptr));
    curves.back().precision.push_back(std::strtod(values[1].c_str(), nullptr));
  }
  return curves;
}

// A distance matrix written by eval --matrix (n rows of n comma-separated numbers); TM_OK, or
// TM_ERROR_IO if the file cannot be read and TM_ERROR_INVALID_ARGUMENT if it does not hold n x n
// numbers, with a message.
tm_status read_matrix(const std::string& path, size_t n, std::vector<double>& out, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot read " + path + ": " + std::strerror(errno);
    return TM_ERROR_IO;
  }
  out.assign(n * n, 0.0);
  std::string line;
  size_t row = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line == "\r") continue;
    if (row == n) {
      error = path + ": more than " + std::to_string(n) + " rows (one per model evaluated)";
      return TM_ERROR_INVALID_ARGUMENT;
    }
    const char* at = line.c_str();
    for (size_t j = 0; j < n; ++j) {
      char* end = nullptr;
      const double v = std::strtod(at, &end);
      const char next = end == at ? '?' : *end;
      if (end == at || (j + 1 < n ? next != ',' : (next != '\0' && next != '\r'))) {
        error = path + ":" + std::to_string(row + 1) + ": expected " + std::to_string(n) + " numbers";
        return TM_ERROR_INVALID_ARGUMENT;
      }
      out[row * n + j] = v;
      at = end + 1;
    }
    ++row;
  }
  if (row != n) {
    error = path + ": " + std::to_string(row) + " rows, expected " + std::to_string(n) + " (one per model evaluated)";
    return TM_ERROR_INVALID_ARGUMENT;
  }
  return TM_OK;
}

// The re-ranking's method and the settings it uses, as JSON members and as words.
std::string rerank_json(const topomatch::RerankOptions& r, double ms) {
  char buf[256];
  switch (r.method) {
    case topomatch::RerankMethod::kRlSim:
      std::snprintf(buf, sizeof buf,
                    "\"method\":\"rl-sim\",\"k\":%zu,\"iterations\":%zu,\"list_length\":%zu,\"ms\":%.3f", r.rl_sim.k,
                    r.rl_sim.iterations, r.rl_sim.list_length, ms);
      break;
    case topomatch::RerankMethod::kKReciprocal:
      std::snprintf(buf, sizeof buf, "\"method\":\"k-reciprocal\",\"k1\":%zu,\"k2\":%zu,\"lambda\":%.15g,\"ms\":%.3f",
                    r.k_reciprocal.k1, r.k_reciprocal.k2, r.k_reciprocal.lambda, ms);
      break;
    case topomatch::RerankMethod::kDiffusion:
      std::snprintf(buf, sizeof buf,
                    "\"method\":\"diffusion\",\"k\":%zu,\"alpha\":%.15g,\"tolerance\":%.15g,\"ms\":%.3f", r.diffusion.k,
                    r.diffusion.alpha, r.diffusion.tolerance, ms);
      break;
    default:
      std::snprintf(buf, sizeof buf, "\"method\":\"none\"");
  }
  return std::string("{") + buf + "}";
}
std::string rerank_words(const topomatch::RerankOptions& r) {
  char buf[160];
  switch (r.method) {
    case topomatch::RerankMethod::kRlSim:
      std::snprintf(
          buf, sizeof buf, "rl-sim (k %zu, %zu iterations, %s)", r.rl_sim.k, r.rl_sim.iterations,
          r.rl_sim.list_length ? ("lists of " + std::to_string(r.rl_sim.list_length)).c_str() : "whole lists");
      break;
    case topomatch::RerankMethod::kKReciprocal:
      std::snprintf(buf, sizeof buf, "k-reciprocal (k1 %zu, k2 %zu, lambda %g)", r.k_reciprocal.k1, r.k_reciprocal.k2,
                    r.k_reciprocal.lambda);
      break;
    case topomatch::RerankMethod::kDiffusion:
      std::snprintf(buf, sizeof buf, "diffusion (k %zu, alpha %g)", r.diffusion.k, r.diffusion.alpha);
      break;
    default:
      std::snprintf(buf, sizeof buf, "none");
  }
  return buf;
}

int cmd_eval(tm_context* ctx, int argc, char** argv) {
  if (has_help(argc, argv)) {
    std::printf("%s", kEvalUsage);
    return 0;
  }
  std::string dir, matrix_path, out_dir, baseline;
  std::vector<std::string> classes, curve_files;
  const bool json = cli::json_mode();
  tm_describe_options describe;
  tm_describe_options_init(&describe, sizeof describe);
  std::string method = cli::kind_name(describe.kind);  // the library's default kind
  tm_distance_options distance;
  tm_distance_options_init(&distance, sizeof distance);
  HeatFlags heat;
  std::string from_matrix, rerank_name = "none";
  topomatch::RerankOptions rerank;
  std::vector<std::string> rerank_flags;  // the --rerank-* options given, to check they apply
  for (int i = 0; i < argc; ++i) {
    int rc = 0;
    if (const int r = heat.parse(argc, argv, i, kEvalUsage, &rc)) {
      if (r < 0) return rc;
      continue;
    }
    const std::string a = argv[i];
    const bool value = i + 1 < argc;
    if (a == "--json") {
    } else if (a == "--matrix" && value) {
      matrix_path = argv[++i];
    } else if (a == "--classes" && value) {
      classes = split(argv[++i], ',');
    } else if (a == "--method" && value) {
      method = argv[++i];
    } else if (a == "--out" && value) {
      out_dir = argv[++i];
    } else if (a == "--baseline" && value) {
      baseline = argv[++i];
    } else if (a == "--curves" && value) {
      curve_files.push_back(argv[++i]);
    } else if (a == "--seeds" && value) {
      if (!parse_u32(argv[++i], describe.seed_count)) return bad_number(a, argv[i], kEvalUsage);
    } else if (a == "--exact-integral") {
      describe.strings_exact_integral = 1;
    } else if (a == "--alpha" && value) {
      if (!parse_real(argv[++i], distance.strings_alpha)) return bad_number(a, argv[i], kEvalUsage);
    } else if (a == "--heat-exponent" && value) {
      if (!parse_real(argv[++i], distance.fused_heat_exponent)) return bad_number(a, argv[i], kEvalUsage);
    } else if (a == "--spectrum-weight" && value) {
      if (!parse_real(argv[++i], distance.heat_spectrum_weight)) return bad_number(a, argv[i], kEvalUsage);
    } else if (a == "--mrg-resolution" && value) {
      if (!parse_u32(argv[++i], describe.mrg_resolution)) return bad_number(a, argv[i], kEvalUsage);
    } else if (a == "--spectrum" && value) {
      if (!parse_u32(argv[++i], describe.heat_spectrum)) return bad_number(a, argv[i], kEvalUsage);
    } else if (a == "--proxy" && value) {
      if (!parse_u32(argv[++i], describe.proxy_vertices)) return bad_number(a, argv[i], kEvalUsage);
    } else if (a == "--from-matrix" && value) {
      from_matrix = argv[++i];
    } else if (a == "--rerank" && value) {
      rerank_name = argv[++i];
    } else if ((a == "--rerank-k" || a == "--rerank-iterations" || a == "--rerank-list" || a == "--rerank-k2") &&
               value) {
      uint32_t v = 0;
      if (!parse_u32(argv[++i], v)) return bad_number(a, argv[i], kEvalUsage);
      if (a == "--rerank-k") rerank.rl_sim.k = rerank.k_reciprocal.k1 = rerank.diffusion.k = v;
      if (a == "--rerank-iterations") rerank.rl_sim.iterations = v;
      if (a == "--rerank-list") rerank.rl_sim.list_length = v;
      if (a == "--rerank-k2") rerank.k_reciprocal.k2 = v;
      rerank_flags.push_back(a);
    } else if (a == "--rerank-lambda" && value) {
      if (!parse_real(argv[++i], rerank.k_reciprocal.lambda)) return bad_number(a, argv[i], kEvalUsage);
      rerank_flags.push_back(a);
    } else if (a == "--rerank-alpha" && value) {
      if (!parse_real(argv[++i], rerank.diffusion.alpha)) return bad_number(a, argv[i], kEvalUsage);
      rerank_flags.push_back(a);
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option " + a, kEvalUsage);
    } else {
      dir = a;
    }
  }
  if (dir.empty()) return usage_error("", kEvalUsage);
  heat.chain(describe);
  if (!cli::parse_method(method, &describe.kind))
    return usage_error("unknown --method " + method + " (bdla, d2, mlsd, strings, mrg, fused or heat)", kEvalUsage);
  if (!topomatch::parse_rerank_method(rerank_name, &rerank.method))
    return usage_error("unknown --rerank " + rerank_name + " (none, rl-sim, k-reciprocal or diffusion)", kEvalUsage);
  for (const std::string& f : rerank_flags) {
    using topomatch::RerankMethod;
    const bool applies = f == "--rerank-k"                                    ? rerank.method != RerankMethod::kNone
                         : f == "--rerank-iterations" || f == "--rerank-list" ? rerank.method == RerankMethod::kRlSim
                         : f == "--rerank-k2" || f == "--rerank-lambda" ? rerank.method == RerankMethod::kKReciprocal
                                                                        : rerank.method == RerankMethod::kDiffusion;
    if (!applies) return usage_error(f + " does not apply to --rerank " + rerank_name, kEvalUsage);
  }
  std::vector<cli::LabelledModel> rows;
  std::string labels_error;
  if (!cli::read_labels(dir, rows, labels_error)) return fail(labels_error, TM_ERROR_INVALID_ARGUMENT);
  std::vector<std::string> paths, labels;
  for (const cli::LabelledModel& row : rows) {
    if (!classes.empty() && std::find(classes.begin(), classes.end(), row.label) == classes.end()) continue;
    paths.push_back(dir + "/" + row.path);
    labels.push_back(row.label);
  }
  if (paths.size() < 2) return fail("fewer than two models to evaluate in " + dir, TM_ERROR_INVALID_ARGUMENT);
  const size_t n = paths.size();
  try {  // before the models are described
    topomatch::check_rerank_options(rerank, n);
  } catch (const std::exception& e) {
    return fail(std::string("--rerank ") + rerank_name + ": " + e.what(), TM_ERROR_INVALID_ARGUMENT);
  }
  std::vector<double> dist(n * n, 0.0);
  std::vector<double> load_ms, describe_ms, compare_ms;
  double all_ms = 0;
  if (!from_matrix.empty()) {
    std::string error;
    if (const tm_status st = read_matrix(from_matrix, n, dist, error)) return fail(error, st);
  } else {
    Progress progress;
    std::vector<tm_signature*> sigs(paths.size(), nullptr);
    for (size_t i = 0; i < paths.size(); ++i) {
      progress.show(i, paths.size(), paths[i].substr(dir.size() + 1));
      tm_mesh* mesh = nullptr;
      auto t0 = Clock::now();
      tm_status st = tm_mesh_load(ctx, paths[i].c_str(), nullptr, &mesh);
      load_ms.push_back(ms_since(t0));
      t0 = Clock::now();
      if (st == TM_OK) st = tm_signature_compute(ctx, mesh, &describe, &sigs[i]);
      describe_ms.push_back(ms_since(t0));
      tm_mesh_destroy(mesh);
      if (st != TM_OK) {
        progress.interrupt();
        for (tm_signature* s : sigs) tm_signature_destroy(s);
        return fail(ctx, st, paths[i]);
      }
    }
    progress.show(paths.size(), paths.size(), "described");
    const auto t_all = Clock::now();
    for (size_t i = 0; i < n; ++i)
      for (size_t j = i + 1; j < n; ++j) {
        double d = 0;
        const auto t0 = Clock::now();
        const tm_status st = tm_signature_distance(ctx, sigs[i], sigs[j], &distance, &d);
        if (compare_ms.size() < 20000) compare_ms.push_back(ms_since(t0));
        if (st != TM_OK) {
          for (tm_signature* s : sigs) tm_signature_destroy(s);
          return fail(ctx, st, "distance");
        }
        dist[i * n + j] = dist[j * n + i] = d;
      }
    all_ms = ms_since(t_all);
    for (tm_signature* s : sigs) tm_signature_destroy(s);
  }

  // The figures rank the distances, or the re-ranking of the library against itself.
  std::vector<double> ranked;
  double rerank_ms = 0;
  if (rerank.method != topomatch::RerankMethod::kNone) {
    const auto t0 = Clock::now();
    try {
      ranked = topomatch::rerank(dist, rerank);
    } catch (const std::exception& e) {
      return fail(std::string("--rerank ") + rerank_name + ": " + e.what(), TM_ERROR_INVALID_ARGUMENT);
    }
    rerank_ms = ms_since(t0);
  }
  topomatch::RetrievalScores scores;
  try {
    scores = topomatch::evaluate_retrieval(ranked.empty() ? dist : ranked, labels);
  } catch (const std::exception& e) {
    return fail(std::string("evaluation failed: ") + e.what(), TM_ERROR_INVALID_ARGUMENT);
  }
  if (!matrix_path.empty()) {
    std::ofstream m(matrix_path);
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) m << (j ? "," : "") << dist[i * n + j];
      m << '\n';
    }
  }
  if (out_dir.empty()) out_dir = "eval-out/" + stem(dir);
  if (!cli::make_directories(out_dir)) return fail("cannot create folder " + out_dir + ": " + std::strerror(errno));
  const std::string curve_name =
      "topomatch " + method + (ranked.empty() ? "" : std::string(" + ") + rerank_method_name(rerank.method));
  std::vector<topomatch::NamedCurve> curves = {topomatch::precision_recall_curve(scores, curve_name)};
  if (!baseline.empty()) {
    try {
      for (auto& c : topomatch::read_baseline_curves(baseline)) curves.push_back(c);
    } catch (const std::exception& e) {
      cli::report("baseline " + baseline + ": " + e.what() + " (not plotted)", "TM_ERROR_IO");
    }
  }
  for (const std::string& f : curve_files) {
    const std::vector<topomatch::NamedCurve> more = read_curves_csv(f);
    if (more.empty()) cli::report("no curves read from " + f + " (not plotted)", "TM_ERROR_IO");
    for (const auto& c : more)  // a name already plotted is not drawn twice
      if (std::none_of(curves.begin(), curves.end(), [&](const topomatch::NamedCurve& x) { return x.name == c.name; }))
        curves.push_back(c);
  }
  std::ofstream(out_dir + "/pr.csv") << topomatch::precision_recall_csv(curves);
  std::ofstream(out_dir + "/pr.svg") << topomatch::precision_recall_svg(
      curves,
      "Precision-recall: " + stem(dir) + (classes.empty() ? "" : " (" + std::to_string(classes.size()) + " classes)"));
  const double med_load = median(load_ms), med_describe = median(describe_ms), med_compare = median(compare_ms);
  if (json) {
    std::printf(
        "{\"dataset\":%s,\"method\":%s,\"models\":%zu,\"nn\":%.6f,\"ft\":%.6f,\"st\":%.6f,\"e\":%.6f,\"dcg\":%.6f,",
        json_string(dir).c_str(), json_string(method).c_str(), n, scores.nn, scores.ft, scores.st, scores.e,
        scores.dcg);
    if (from_matrix.empty()) {
      std::printf("\"median_ms\":{\"load_repair\":%.3f,\"describe\":%.3f,\"compare\":%.5f},\"all_pairs_s\":%.3f,",
                  med_load, med_describe, med_compare, all_ms / 1000);
    } else {  // nothing was described or compared
      std::printf("\"from_matrix\":%s,\"median_ms\":null,\"all_pairs_s\":null,", json_string(from_matrix).c_str());
    }
    std::printf("\"rerank\":%s,\"pr\":[", rerank_json(rerank, rerank_ms).c_str());
    for (size_t i = 0; i < scores.recall.size(); ++i)
      std::printf("%s[%.4f,%.6f]", i ? "," : "", scores.recall[i], scores.precision[i]);
    std::printf("]}\n");
  } else {
    std::printf("%s: %zu models, %zu classes, method %s\n", dir.c_str(), n, scores.classes.size(), method.c_str());
    if (!ranked.empty()) std::printf("  re-ranked by %s in %.1f ms\n", rerank_words(rerank).c_str(), rerank_ms);
    std::printf("  NN %.3f  FT %.3f  ST %.3f  E %.3f  DCG %.3f\n", scores.nn, scores.ft, scores.st, scores.e,
                scores.dcg);
    if (from_matrix.empty()) {
      std::printf(
          "  median per mesh: load + repair %.1f ms, describe %.1f ms; per comparison %.4f ms (all %zu pairs: %.2f "
          "s)\n",
          med_load, med_describe, med_compare, n * (n - 1) / 2, all_ms / 1000);
    } else {
      std::printf("  distances read from %s\n", from_matrix.c_str());
    }
    std::printf("  precision-recall: %s/pr.csv, %s/pr.svg\n", out_dir.c_str(), out_dir.c_str());
  }
  return 0;
}

// The main job: a library of synthetic creatures (several poses of every class), each described
// once; then held-out poses query it and the ranked results are printed.
int demo_retrieval(tm_context* ctx, const InfoSettings& s) {
  const int poses = 6;
  struct Item {
    std::string name;
    tm_creature_class creature;
    tm_signature* sig = nullptr;
  };
  std::vector<Item> library;
  std::vector<double> describe_ms;
  auto make = [&](tm_creature_class c, uint64_t seed, tm_signature** out, double* ms) -> tm_status {
    tm_creature_options o;
    tm_creature_options_init(&o, sizeof o);
    o.creature = c;
    o.seed = seed;
    o.resolution = 64;
    tm_mesh* mesh = nullptr;
    tm_status st = tm_mesh_create_creature(ctx, &o, nullptr, &mesh);
    const auto t0 = Clock::now();
    if (st == TM_OK) st = tm_signature_compute(ctx, mesh, nullptr, out);
    *ms = ms_since(t0);
    tm_mesh_destroy(mesh);
    return st;
  };
  const bool json = cli::json_mode();
  if (!json) std::printf("Building a library of synthetic creatures (%d poses of each class)...\n", poses);
  Progress progress;
  const int classes = 6;
  for (tm_creature_class c = 0; c < classes; ++c)
    for (int p = 0; p < poses; ++p) {
      progress.show(library.size(), classes * poses, tm_creature_class_name(c));
      Item it;
      it.creature = c;
      it.name = std::string(tm_creature_class_name(c)) + "_" + std::to_string(p);
      double ms = 0;
      const tm_status st = make(c, 1000 + 17 * static_cast<uint64_t>(c) + static_cast<uint64_t>(p), &it.sig, &ms);
      if (st != TM_OK) {
        progress.interrupt();
        for (Item& done : library) tm_signature_destroy(done.sig);
        return fail(ctx, st, it.name);
      }
      describe_ms.push_back(ms);
      library.push_back(it);
    }
  progress.show(library.size(), library.size(), "library ready");
  if (json) {
    std::printf("{\"library\":{\"models\":%zu,\"poses_per_class\":%d,\"median_describe_ms\":%.3f},\"queries\":[",
                library.size(), poses, median(describe_ms));
  } else {
    std::printf("%zu models described, median %.0f ms each\n\n", library.size(), median(describe_ms));
  }
  // The library goes into the metric index (the default kind's, as the signatures are), and each
  // query is a k-nearest search: exact answers, with the distances evaluated counted.
  tm_index_options io;
  tm_index_options_init(&io, sizeof io);
  tm_index* index = nullptr;
  std::vector<uint64_t> ids;
  std::vector<const tm_signature*> sigs;
  for (size_t i = 0; i < library.size(); ++i) ids.push_back(i), sigs.push_back(library[i].sig);
  tm_status ist = tm_index_create(ctx, &io, &index);
  if (ist == TM_OK) ist = tm_index_add_batch(ctx, index, ids.data(), sigs.data(), sigs.size());
  if (ist != TM_OK) {
    if (json) std::printf("]}\n");
    tm_index_destroy(index);
    for (Item& it : library) tm_signature_destroy(it.sig);
    return fail(ctx, ist, "index");
  }
  int correct = 0;
  uint64_t evaluations = 0;
  for (tm_creature_class c = 0; c < classes; ++c) {
    tm_signature* q = nullptr;
    double ms = 0;
    tm_status st = make(c, 90000 + static_cast<uint64_t>(c), &q, &ms);
    tm_index_hit hits[5];
    size_t found = 0;
    tm_index_query_stats stats;
    std::memset(&stats, 0, sizeof stats);
    stats.struct_size = sizeof stats;
    if (st == TM_OK) st = tm_index_knn(ctx, index, q, 5, hits, 5, &found, &stats);
    if (st != TM_OK) {
      if (json) std::printf("]}\n");  // stdout stays one parseable object
      tm_signature_destroy(q);
      tm_index_destroy(index);
      for (Item& it : library) tm_signature_destroy(it.sig);
      return fail(ctx, st, "query");
    }
    evaluations += stats.exact_evaluations;
    correct += found > 0 && library[hits[0].id].creature == c;
    const std::string name = tm_creature_class_name(c);
    if (json) {
      std::printf("%s{\"class\":%s,\"describe_ms\":%.3f,\"exact_evaluations\":%llu,\"nearest\":[", c ? "," : "",
                  json_string(name).c_str(), ms, static_cast<unsigned long long>(stats.exact_evaluations));
      for (size_t r = 0; r < found; ++r) {
        const Item& it = library[hits[r].id];
        std::printf("%s{\"rank\":%zu,\"name\":%s,\"class\":%s,\"distance\":%.17g}", r ? "," : "", r + 1,
                    json_string(it.name).c_str(), json_string(tm_creature_class_name(it.creature)).c_str(),
                    hits[r].distance);
      }
      std::printf("]}");
    } else {
      const bool vowel = !name.empty() && std::strchr("aeiou", name[0]) != nullptr;
      std::printf("query: a new pose of %s %s (described in %.0f ms; %llu of %zu distances evaluated)\n",
                  vowel ? "an" : "a", name.c_str(), ms, static_cast<unsigned long long>(stats.exact_evaluations),
                  library.size());
      for (size_t r = 0; r < found; ++r) {
        const Item& it = library[hits[r].id];
        std::printf("  %zu. %-14s distance %.4f %s\n", r + 1, it.name.c_str(), hits[r].distance,
                    it.creature == c ? "" : "  <- other class");
      }
    }
    tm_signature_destroy(q);
  }
  tm_index_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  tm_index_get_info(ctx, index, &info);
  const char* kind_name = cli::kind_name(info.kind);
  if (json) {
    std::printf("],\"kind\":%s,\"nearest_in_class\":%d,\"query_count\":%d,\"exact_evaluations\":%llu}\n",
                json_string(kind_name).c_str(), correct, classes, static_cast<unsigned long long>(evaluations));
  } else {
    std::printf(
        "\nnearest neighbour in the query's class for %d of %d queries (%s signatures, index: %llu of %zu "
        "distances evaluated)\n",
        correct, classes, kind_name, static_cast<unsigned long long>(evaluations),
        static_cast<size_t>(classes) * library.size());
  }
  tm_index_destroy(index);
  for (Item& it : library) tm_signature_destroy(it.sig);
  (void)s;
  return 0;
}

int cmd_demo(tm_context* ctx, int argc, char** argv) {
  if (has_help(argc, argv)) {
    std::printf("%s", kDemoUsage);
    return 0;
  }
  InfoSettings s;
  std::vector<const char*> paths;
  if (const int rc = parse_info_args(argc, argv, s, paths)) return rc;
  if (paths.empty()) return demo_retrieval(ctx, s);
  int rc = 0;
  for (const char* p : paths) rc = std::max(rc, info_one(ctx, p, s));
  return rc;
}

}  // namespace

int cmd_index(tm_context* ctx, int argc, char** argv);  // cli_index.cpp
int cmd_query(tm_context* ctx, int argc, char** argv);

int main(int argc, char** argv) {
  cli::json_mode() = cli::json_requested(argc, argv, 1);
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    if (argc < 2) return usage_error("", kUsage);
    std::printf("%s", kUsage);
    return cli::kExitOk;
  }
  if (!std::strcmp(argv[1], "--version")) {
    if (cli::json_mode()) {
      std::printf("{\"version\":%s,\"header_version\":%u,\"library_version\":%u}\n",
                  json_string(tm_version_string()).c_str(), (unsigned)TOPOMATCH_VERSION, (unsigned)tm_version());
    } else {
      std::printf("topomatch %s\n", tm_version_string());
    }
    return cli::kExitOk;
  }
  if (tm_version() != TOPOMATCH_VERSION)
    return cli::fail(std::string("library version ") + tm_version_string() + " does not match the header",
                     TM_ERROR_VERSION_MISMATCH);
  tm_context* ctx = nullptr;
  if (const tm_status st = tm_context_create(nullptr, &ctx); st != TM_OK) return cli::fail(nullptr, st, "context");
  const std::string cmd = argv[1];
  int rc;
  if (cmd == "info") {
    rc = cmd_info(ctx, argc - 2, argv + 2);
  } else if (cmd == "generate") {
    rc = cmd_generate(ctx, argc - 2, argv + 2);
  } else if (cmd == "describe") {
    rc = cmd_describe(ctx, argc - 2, argv + 2);
  } else if (cmd == "distance") {
    rc = cmd_distance(ctx, argc - 2, argv + 2);
  } else if (cmd == "match") {
    rc = cmd_match(ctx, argc - 2, argv + 2);
  } else if (cmd == "export-features") {
    rc = cmd_export_features(ctx, argc - 2, argv + 2);
  } else if (cmd == "eval") {
    rc = cmd_eval(ctx, argc - 2, argv + 2);
  } else if (cmd == "index") {
    rc = cmd_index(ctx, argc - 2, argv + 2);
  } else if (cmd == "query") {
    rc = cmd_query(ctx, argc - 2, argv + 2);
  } else if (cmd == "demo") {
    rc = cmd_demo(ctx, argc - 2, argv + 2);
  } else if (cmd == "--json") {
    rc = usage_error("--json goes after the command", kUsage);
  } else {
    rc = usage_error("unknown command " + cmd, kUsage);
  }
  tm_context_destroy(ctx);
  return rc;
}
