// topomatch describe MESH... -o OUT: meshes to signature files.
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

const char* kDescribeUsage =
    "usage: topomatch describe MESH... -o OUT [--method heat|bdla|d2|mlsd|strings|mrg|fused|treesha] [--seeds N]\n"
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
    "              lambda_1..lambda_20, L1 of the quantiles + 0.008 x ShapeDNA's L2;\n"
    "              treesha: TreeSha (seed 004), the tree of heat-kernel maxima across 10\n"
    "              scales compared by a graph kernel (a metric)\n"
    "  --seeds N   Modified LSD seeds (bdla; default 4: the farthest pair and two more)\n"
    "  --exact-integral  strings: the exact integral geodesic (one field per vertex, slow)\n"
    "                    instead of Hilaga's approximation from 128 base vertices\n"
    "  --mrg-resolution R  2^R mu intervals at the finest level (mrg; 1..10, default 6)\n"
    "  --spectrum N  heat and fused: eigenvalues kept beside the quantiles (0..59, default 20;\n"
    "              0 writes the format version 1 descriptor)\n" TM_CLI_HEAT_USAGE
    "  --json      one object per input, one per line: {\"input\", \"output\", \"method\",\n"
    "              \"features\", \"ms\"}; a failed input is an error object on stderr\n";

}  // namespace

std::string stem(const std::string& path) {
  std::string b = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  const size_t dot = b.find_last_of('.');
  return dot == std::string::npos ? b : b.substr(0, dot);
}

// A signature from a .tms file, or by describing a mesh with the kind's default options.
tm_status obtain_signature(tm_context* ctx, const std::string& path, tm_signature_kind kind, tm_signature** out,
                           tm_mesh** mesh_out) {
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

}  // namespace cli
