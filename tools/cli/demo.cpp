// topomatch demo [MESH...]: the main job, a retrieval over a generated library of creatures.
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

const char* kDemoUsage =
    "usage: topomatch demo [MESH...] [--json]\n"
    "  Without meshes: builds a library of synthetic articulated creatures (six poses of each\n"
    "  of six classes), describes every one, then queries it with a new pose of each class and\n"
    "  prints the ranked results. With meshes: the same as `topomatch info`.\n"
    "  --json  one object: the library, each query's five nearest models and the count of\n"
    "          correct nearest neighbours (with meshes: one object per mesh per line, as info)\n";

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

}  // namespace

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

}  // namespace cli
