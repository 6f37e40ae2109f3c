// topomatch distance A B and topomatch match A B: the distance between two signatures or meshes,
// and the correspondence behind it.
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

}  // namespace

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

}  // namespace cli
