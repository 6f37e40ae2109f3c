// topomatch query LIBRARY.tmi INPUT: the nearest entries of a saved index to a mesh or signature.
#include "commands.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace cli {
namespace {

const char* kQueryUsage =
    "usage: topomatch query LIBRARY.tmi INPUT [-k K] [--radius R] [--json]\n"
    "  The K (default 10) nearest entries of the library to a mesh or .tms signature, nearest\n"
    "  first, with id, label and distance (the library's kind: a mesh is described with it); or,\n"
    "  with --radius, every entry within R. Also prints how many exact distance evaluations the\n"
    "  search needed out of the library's size. A fused library answers by filter-and-refine (not\n"
    "  exact, no --radius).\n"
    "  --json  {\"query\", \"entries\", \"exact_evaluations\", \"exact\", \"hits\": [{\"rank\", \"id\",\n"
    "          \"label\", \"distance\"}]}\n";

}  // namespace

int cmd_query(tm_context* ctx, int argc, char** argv) {
  if (has_help(argc, argv)) {
    std::printf("%s", kQueryUsage);
    return 0;
  }
  std::vector<std::string> pos;
  size_t k = 10;
  double radius = -1;
  const bool json = json_mode();
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-k" && i + 1 < argc) {
      uint64_t n = 0;
      if (!parse_u64(argv[++i], n)) return bad_number(a, argv[i], kQueryUsage);
      k = static_cast<size_t>(n);
    } else if (a == "--radius" && i + 1 < argc) {
      if (!parse_real(argv[++i], radius)) return bad_number(a, argv[i], kQueryUsage);
      if (!(radius >= 0)) return usage_error("--radius must be a non-negative number", kQueryUsage);
    } else if (a == "--json") {
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option " + a, kQueryUsage);
    } else {
      pos.push_back(a);
    }
  }
  if (pos.size() != 2) return usage_error(pos.size() < 2 ? "" : "query takes LIBRARY.tmi and one INPUT", kQueryUsage);
  tm_index* index = nullptr;
  tm_status st = tm_index_load(ctx, pos[0].c_str(), &index);
  if (st != TM_OK) return fail(ctx, st, pos[0]);
  tm_signature* q = nullptr;
  st = signature_of(ctx, pos[1], kind_of(ctx, index), &q);
  if (st != TM_OK) {
    tm_index_destroy(index);
    return fail(ctx, st, pos[1]);
  }
  tm_index_query_stats stats;
  std::memset(&stats, 0, sizeof stats);
  stats.struct_size = sizeof stats;
  std::vector<tm_index_hit> hits;
  size_t count = 0;
  if (radius >= 0) {
    st = tm_index_range(ctx, index, q, radius, nullptr, 0, &count, nullptr);
    hits.resize(count);
    if (st == TM_OK) st = tm_index_range(ctx, index, q, radius, hits.data(), hits.size(), &count, &stats);
  } else {
    hits.resize(k);
    st = tm_index_knn(ctx, index, q, k, hits.data(), hits.size(), &count, &stats);
  }
  int rc = 0;
  if (st != TM_OK) {
    rc = fail(ctx, st, "query");
  } else {
    hits.resize(count);
    if (json) {
      std::printf("{\"query\":%s,\"entries\":%llu,\"exact_evaluations\":%llu,\"exact\":%s,\"hits\":[",
                  json_string(pos[1]).c_str(), (unsigned long long)stats.entries,
                  (unsigned long long)stats.exact_evaluations, exact_kind(kind_of(ctx, index)) ? "true" : "false");
      for (size_t i = 0; i < hits.size(); ++i)
        std::printf("%s{\"rank\":%zu,\"id\":%llu,\"label\":%s,\"distance\":%.17g}", i ? "," : "", i + 1,
                    (unsigned long long)hits[i].id, json_string(label_of(ctx, index, hits[i].id)).c_str(),
                    hits[i].distance);
      std::printf("]}\n");
    } else {
      std::printf("%4s %8s %12s  %s\n", "rank", "id", "distance", "label");
      for (size_t i = 0; i < hits.size(); ++i)
        std::printf("%4zu %8llu %12.6f  %s\n", i + 1, (unsigned long long)hits[i].id, hits[i].distance,
                    label_of(ctx, index, hits[i].id).c_str());
      std::printf("%llu exact distance evaluations for %llu entries (%.1f%%)\n",
                  (unsigned long long)stats.exact_evaluations, (unsigned long long)stats.entries,
                  stats.entries ? 100.0 * stats.exact_evaluations / stats.entries : 0.0);
      if (!exact_kind(kind_of(ctx, index)))
        std::printf("filter-and-refine: the heat part's nearest re-ranked by the fused distance (not exact)\n");
    }
  }
  tm_signature_destroy(q);
  tm_index_destroy(index);
  return rc;
}

}  // namespace cli
