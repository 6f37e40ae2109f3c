// topomatch query LIBRARY.tmi INPUT: the nearest entries of a saved index to a mesh or signature.
#include "commands.h"

#include "core/error.h"
#include "report/html_report.h"
#include "report/model_pictures.h"
#include "report/thumbnail.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace cli {
namespace {

const char* kQueryUsage =
    "usage: topomatch query LIBRARY.tmi INPUT [-k K] [--radius R] [--html FILE] [--json]\n"
    "  The K (default 10) nearest entries of the library to a mesh or .tms signature, nearest\n"
    "  first, with id, label and distance (the library's kind: a mesh is described with it); or,\n"
    "  with --radius, every entry within R. Also prints how many exact distance evaluations the\n"
    "  search needed out of the library's size. A fused library answers by filter-and-refine (not\n"
    "  exact, no --radius).\n"
    "  --html FILE  also write a self-contained page (no network) with thumbnails of the query\n"
    "          and of each hit whose label names a mesh file, the distances, the classes known\n"
    "          from a labels.csv beside the files and, for kinds with a flow and vertex regions\n"
    "          (bdla, fused), the matched regions in the same colours on both (each such hit is\n"
    "          described again for its regions)\n"
    "  --json  {\"query\", \"entries\", \"exact_evaluations\", \"exact\", \"hits\": [{\"rank\", \"id\",\n"
    "          \"label\", \"distance\"}]} (and \"html\": FILE with --html)\n";

// The class of a model file from the labels.csv of its folder; "" when unknown. Folders are read once.
struct ClassLookup {
  std::map<std::string, std::vector<LabelledModel>> folders;
  std::string of(const std::string& path) {
    const size_t slash = path.rfind('/');
    const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
    const std::string file = slash == std::string::npos ? path : path.substr(slash + 1);
    auto it = folders.find(dir);
    if (it == folders.end()) {
      std::vector<LabelledModel> rows;
      std::string error;
      if (!read_labels(dir, rows, error)) rows.clear();  // no labels.csv (or a bad one): classes unknown
      it = folders.emplace(dir, rows).first;
    }
    for (const LabelledModel& row : it->second)
      if (row.path == file || dir + "/" + row.path == path) return row.label;
    return "";
  }
};

bool is_mesh_file(const std::string& path) {
  struct stat st;
  return !ends_with(path, ".tms") && ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// --html: the page of the query and its hits (tools/report). query_mesh is null for a .tms input.
void write_query_page(tm_context* ctx, const std::string& page, const std::string& library, const std::string& input,
                      const tm_mesh* query_mesh, const tm_signature* q, const tm_index* index,
                      const std::vector<tm_index_hit>& hits) {
  using namespace topomatch;
  const tm_signature_kind kind = kind_of(ctx, index);
  tm_distance_options distance;  // the flow of the index's own distance
  tm_distance_options_init(&distance, sizeof distance);
  tm_index_get_distance_options(ctx, index, &distance);
  ClassLookup classes;
  Report report;
  report.title = "topomatch query " + input;
  report.notes = {"library " + library + ", kind " + kind_name(kind) + ", " + std::to_string(hits.size()) + " hits" +
                  (exact_kind(kind) ? "" : " (filter-and-refine, not exact)")};
  MeshArrays query_arrays;
  if (query_mesh) query_arrays = mesh_arrays(ctx, query_mesh);
  ReportRow row;
  row.query = {input, classes.of(input), query_mesh ? render_thumbnail(query_arrays.raster()) : std::vector<uint8_t>{}};
  const bool regions = query_mesh && !signature_vertex_regions(ctx, q).empty();
  for (size_t i = 0; i < hits.size(); ++i) {
    const std::string label = label_of(ctx, index, hits[i].id);
    ReportHit hit;
    hit.rank = static_cast<uint32_t>(i + 1);
    hit.model = {label, classes.of(label), {}};
    hit.distance = hits[i].distance;
    if (is_mesh_file(label)) {  // else "no picture": the label is not a path to a mesh here
      tm_mesh* mesh = nullptr;
      tm_signature* s = nullptr;
      const tm_status st =
          regions ? obtain_signature(ctx, label, kind, &s, &mesh) : tm_mesh_load(ctx, label.c_str(), nullptr, &mesh);
      const std::unique_ptr<tm_mesh, void (*)(tm_mesh*)> mesh_owner(mesh, tm_mesh_destroy);
      const std::unique_ptr<tm_signature, void (*)(tm_signature*)> signature_owner(s, tm_signature_destroy);
      if (st == TM_OK && mesh) {
        const MeshArrays arrays = mesh_arrays(ctx, mesh);
        hit.model.thumbnail_png = render_thumbnail(arrays.raster());
        if (s) {
          const std::vector<RegionPictures> pictures = region_pictures(
              ctx, {{0, 1}}, {q, s},
              [&](size_t model, MeshArrays& out) {
                out = model ? arrays : query_arrays;
                return true;
              },
              &distance);
          hit.query_regions_png = pictures[0].a_png;
          hit.hit_regions_png = pictures[0].b_png;
        }
      }
    }
    row.hits.push_back(hit);
  }
  report.rows.push_back(row);
  write_html_report(page, report);
}

}  // namespace

int cmd_query(tm_context* ctx, int argc, char** argv) {
  if (has_help(argc, argv)) {
    std::printf("%s", kQueryUsage);
    return 0;
  }
  std::vector<std::string> pos;
  std::string html;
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
    } else if (a == "--html" && i + 1 < argc) {
      html = argv[++i];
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
  tm_mesh* query_mesh = nullptr;  // kept for --html's thumbnail
  st = html.empty() ? signature_of(ctx, pos[1], kind_of(ctx, index), &q)
                    : obtain_signature(ctx, pos[1], kind_of(ctx, index), &q, &query_mesh);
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
    if (!html.empty()) {  // before the results, so a failure leaves stdout empty
      try {
        write_query_page(ctx, html, pos[0], pos[1], query_mesh, q, index, hits);
      } catch (const topomatch::Error& e) {
        rc = fail("--html " + html + ": " + e.what(), static_cast<tm_status>(e.code()));
      } catch (const std::exception& e) {
        rc = fail("--html " + html + ": " + e.what(), TM_ERROR_INTERNAL);
      }
    }
  }
  if (rc == 0 && st == TM_OK) {
    if (json) {
      std::printf("{\"query\":%s,\"entries\":%llu,\"exact_evaluations\":%llu,\"exact\":%s,\"hits\":[",
                  json_string(pos[1]).c_str(), (unsigned long long)stats.entries,
                  (unsigned long long)stats.exact_evaluations, exact_kind(kind_of(ctx, index)) ? "true" : "false");
      for (size_t i = 0; i < hits.size(); ++i)
        std::printf("%s{\"rank\":%zu,\"id\":%llu,\"label\":%s,\"distance\":%.17g}", i ? "," : "", i + 1,
                    (unsigned long long)hits[i].id, json_string(label_of(ctx, index, hits[i].id)).c_str(),
                    hits[i].distance);
      std::printf("]%s}\n", html.empty() ? "" : (",\"html\":" + json_string(html)).c_str());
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
      if (!html.empty()) std::printf("page: %s\n", html.c_str());
    }
  }
  tm_mesh_destroy(query_mesh);
  tm_signature_destroy(q);
  tm_index_destroy(index);
  return rc;
}

}  // namespace cli
