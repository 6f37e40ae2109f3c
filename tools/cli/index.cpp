// topomatch index build | add | info: the metric index from the command line, through the public C ABI.
#include "commands.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace cli {
namespace {

const char* kIndexUsage =
    "usage: topomatch index build INPUT... -o LIBRARY.tmi [--method heat|bdla|d2|treesha|fused] [--threads N] [--leaf "
    "N]\n"
    "                          [--json]\n"
    "       topomatch index add LIBRARY.tmi INPUT... [--first-id N] [--json]\n"
    "       topomatch index info LIBRARY.tmi [--verify] [--json]\n"
    "  INPUT is a mesh (.obj .off .ply .stl), a signature (.tms), or a folder: a dataset folder\n"
    "  with labels.csv (columns file or path, and class) gives its rows in order, any other\n"
    "  folder its mesh and .tms files in name order. Entries get ids 0, 1, 2, ... in input\n"
    "  order (add: after the largest id, or from --first-id) and their path as label. build\n"
    "  describes every mesh with the kind of --method (default heat, the library's default kind;\n"
    "  any kind whose distance is a metric: heat, bdla, d2, treesha, answered exactly; or fused, by\n"
    "  filter-and-refine: its heat part's 10 x K nearest re-ranked by the fused distance, which can\n"
    "  miss a neighbour) and its default options, then builds\n"
    "  the tree once (--threads for the build, default 1); .tms inputs must be of that kind. add\n"
    "  and query describe with the library's kind.\n"
    "  The library file is replaced atomically. info --verify recomputes every distance the tree\n"
    "  stores (for a library from an untrusted source: the checksum does not catch a forged file).\n"
    "  --json  one object: build {\"library\", \"entries\", \"ids\": [first, last]}; add the same\n"
    "          with \"added\"; info {\"path\", \"kind\", \"entries\", \"file_bytes\", \"tree_depth\", ...}\n";

using Bar = Progress;

bool has_suffix(const std::string& s, const char* suffix) {
  const size_t n = std::strlen(suffix);
  if (s.size() < n) return false;
  for (size_t i = 0; i < n; ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - n + i])) != suffix[i]) return false;
  return true;
}

bool is_input_file(const std::string& p) {
  for (const char* ext : {".obj", ".off", ".ply", ".stl", ".tms", ".gltf", ".glb", ".fbx", ".dae"})
    if (has_suffix(p, ext)) return true;
  return false;
}

bool is_directory(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// Inputs expanded: dataset rows, folder contents, or the file itself. False with `error` set for an
// unreadable folder or a bad labels.csv.
bool expand(const std::string& input, std::vector<std::string>& out, std::string& error) {
  if (!is_directory(input)) {
    out.push_back(input);
    return true;
  }
  std::ifstream labels(input + "/labels.csv");
  if (labels) {
    std::vector<cli::LabelledModel> rows;
    if (!cli::read_labels(input, rows, error)) return false;
    for (const cli::LabelledModel& row : rows) out.push_back(input + "/" + row.path);
    return true;
  }
  DIR* d = opendir(input.c_str());
  if (!d) {
    error = "cannot read folder " + input + ": " + std::strerror(errno);
    return false;
  }
  std::vector<std::string> files;
  while (dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (is_input_file(name)) files.push_back(input + "/" + name);
  }
  closedir(d);
  std::sort(files.begin(), files.end());
  out.insert(out.end(), files.begin(), files.end());
  return true;
}

int32_t build_progress(void* user, double fraction, const char*) {
  static_cast<const Bar*>(user)->show(static_cast<size_t>(fraction * 1000), 1000, "building tree");
  return 0;
}

}  // namespace

// A .tms file as it is, or a mesh described with the given kind's default options.
tm_status signature_of(tm_context* ctx, const std::string& path, tm_signature_kind kind, tm_signature** out) {
  if (has_suffix(path, ".tms")) return tm_signature_load(ctx, path.c_str(), out);
  tm_mesh* mesh = nullptr;
  tm_status st = tm_mesh_load(ctx, path.c_str(), nullptr, &mesh);
  tm_describe_options d;
  if (st == TM_OK) st = tm_describe_options_init(&d, sizeof d);
  d.kind = kind;
  if (st == TM_OK) st = tm_signature_compute(ctx, mesh, &d, out);
  tm_mesh_destroy(mesh);
  return st;
}

// Whether an index of this kind answers exactly: its distance is a metric (fused is served by
// filter-and-refine).
bool exact_kind(tm_signature_kind kind) {
  tm_signature_kind_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  return tm_signature_kind_get_info(kind, &info) == TM_OK && info.is_metric;
}

tm_signature_kind kind_of(tm_context* ctx, const tm_index* index) {
  tm_index_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  tm_index_get_info(ctx, index, &info);
  return info.kind;
}

// Describes (or loads) every input and adds them with ids from first_id, labelled by path.

namespace {

int add_inputs(tm_context* ctx, tm_index* index, const std::vector<std::string>& inputs, uint64_t first_id) {
  const tm_signature_kind kind = kind_of(ctx, index);
  Bar bar;
  std::vector<tm_signature*> sigs;
  std::vector<uint64_t> ids;
  int rc = 0;
  for (size_t i = 0; i < inputs.size() && rc == 0; ++i) {
    bar.show(i, inputs.size(), "describing");
    tm_signature* s = nullptr;
    const tm_status st = signature_of(ctx, inputs[i], kind, &s);
    if (st != TM_OK) {
      bar.interrupt();
      rc = fail(ctx, st, inputs[i]);
      break;
    }
    sigs.push_back(s);
    ids.push_back(first_id + i);
  }
  if (rc == 0) {
    bar.show(inputs.size(), inputs.size(), "describing");
    const tm_status st = tm_index_add_batch(ctx, index, ids.data(), sigs.data(), sigs.size());
    if (st != TM_OK) rc = fail(ctx, st, "index build");
    for (size_t i = 0; rc == 0 && i < ids.size(); ++i) {
      const tm_status ls = tm_index_set_label(ctx, index, ids[i], inputs[i].c_str());
      if (ls != TM_OK) rc = fail(ctx, ls, inputs[i]);
    }
  }
  for (tm_signature* s : sigs) tm_signature_destroy(s);
  return rc;
}

}  // namespace

std::string label_of(tm_context* ctx, const tm_index* index, uint64_t id) {
  size_t need = 0;
  if (tm_index_get_label(ctx, index, id, nullptr, 0, &need) != TM_OK) return "";
  std::string s(need, '\0');
  if (tm_index_get_label(ctx, index, id, &s[0], s.size(), &need) != TM_OK) return "";
  s.resize(need ? need - 1 : 0);
  return s;
}

namespace {

int index_build(tm_context* ctx, int argc, char** argv) {
  std::vector<std::string> inputs;
  std::string expand_error;
  std::string out;
  tm_index_options o;
  tm_index_options_init(&o, sizeof o);
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-o" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--threads" && i + 1 < argc) {
      if (!parse_u32(argv[++i], o.num_threads)) return bad_number(a, argv[i], kIndexUsage);
    } else if (a == "--leaf" && i + 1 < argc) {
      if (!parse_u32(argv[++i], o.leaf_size)) return bad_number(a, argv[i], kIndexUsage);
    } else if (a == "--method" && i + 1 < argc) {
      const std::string m = argv[++i];
      if (!cli::parse_method(m, &o.kind)) return usage_error("unknown --method " + m, kIndexUsage);
    } else if (a == "--json") {
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option " + a, kIndexUsage);
    } else if (!expand(a, inputs, expand_error)) {
      return fail(expand_error);
    }
  }
  if (inputs.empty() || out.empty()) return usage_error(inputs.empty() ? "" : "-o LIBRARY.tmi is missing", kIndexUsage);
  Bar bar;
  if (bar.enabled) {
    o.progress = build_progress;
    o.progress_user_data = &bar;
  }
  tm_index* index = nullptr;
  tm_status st = tm_index_create(ctx, &o, &index);
  if (st != TM_OK) return fail(ctx, st, "index");
  int rc = add_inputs(ctx, index, inputs, 0);
  if (rc == 0) {
    st = tm_index_save(ctx, index, out.c_str());
    if (st != TM_OK)
      rc = fail(ctx, st, out);
    else if (json_mode())
      std::printf("{\"library\":%s,\"kind\":%s,\"entries\":%zu,\"ids\":[0,%zu]}\n", json_string(out).c_str(),
                  json_string(cli::kind_name(o.kind)).c_str(), inputs.size(), inputs.size() - 1);
    else
      std::printf("%s: %zu entries (%s signatures)\n", out.c_str(), inputs.size(), cli::kind_name(o.kind));
  }
  tm_index_destroy(index);
  return rc;
}

int index_add(tm_context* ctx, int argc, char** argv) {
  std::string library;
  std::vector<std::string> inputs;
  std::string expand_error;
  bool have_first = false;
  uint64_t first = 0;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--first-id" && i + 1 < argc) {
      if (!parse_u64(argv[++i], first)) return bad_number(a, argv[i], kIndexUsage);
      have_first = true;
    } else if (a == "--json") {
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option " + a, kIndexUsage);
    } else if (library.empty()) {
      library = a;
    } else if (!expand(a, inputs, expand_error)) {
      return fail(expand_error);
    }
  }
  if (library.empty()) return usage_error("", kIndexUsage);
  if (inputs.empty()) return usage_error("no INPUT to add", kIndexUsage);
  tm_index* index = nullptr;
  tm_status st = tm_index_load(ctx, library.c_str(), &index);
  if (st != TM_OK) return fail(ctx, st, library);
  if (!have_first) {
    size_t n = 0;
    tm_index_ids(ctx, index, nullptr, 0, &n);
    std::vector<uint64_t> ids(n);
    if (n) tm_index_ids(ctx, index, ids.data(), ids.size(), &n);
    first = n ? ids.back() + 1 : 0;
  }
  int rc = add_inputs(ctx, index, inputs, first);
  if (rc == 0) {
    st = tm_index_save(ctx, index, library.c_str());
    if (st != TM_OK)
      rc = fail(ctx, st, library);
    else {
      size_t n = 0;
      tm_index_size(ctx, index, &n);
      if (json_mode())
        std::printf("{\"library\":%s,\"added\":%zu,\"ids\":[%llu,%llu],\"entries\":%zu}\n",
                    json_string(library).c_str(), inputs.size(), (unsigned long long)first,
                    (unsigned long long)(first + inputs.size() - 1), n);
      else
        std::printf("%s: added %zu entries (ids %llu..%llu), %zu in all\n", library.c_str(), inputs.size(),
                    (unsigned long long)first, (unsigned long long)(first + inputs.size() - 1), n);
    }
  }
  tm_index_destroy(index);
  return rc;
}

int index_info(tm_context* ctx, int argc, char** argv) {
  std::vector<const char*> pos;
  bool verify = false;
  for (int i = 0; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) continue;
    if (!std::strcmp(argv[i], "--verify")) {
      verify = true;
      continue;
    }
    if (argv[i][0] == '-') return usage_error(std::string("unknown option ") + argv[i], kIndexUsage);
    pos.push_back(argv[i]);
  }
  if (pos.size() != 1) return usage_error(pos.empty() ? "" : "index info takes one LIBRARY.tmi", kIndexUsage);
  argv[0] = const_cast<char*>(pos[0]);
  const bool json = json_mode();
  tm_index* index = nullptr;
  tm_status st = tm_index_load(ctx, argv[0], &index);
  if (st != TM_OK) return fail(ctx, st, argv[0]);
  tm_index_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  st = tm_index_get_info(ctx, index, &info);
  tm_distance_options w;
  if (st == TM_OK) st = tm_distance_options_init(&w, sizeof w);
  if (st == TM_OK) st = tm_index_get_distance_options(ctx, index, &w);
  if (st == TM_OK && verify) st = tm_index_verify(ctx, index);
  if (st != TM_OK) {
    tm_index_destroy(index);
    return fail(ctx, st, argv[0]);
  }
  struct stat fst;
  const long long file_bytes = ::stat(argv[0], &fst) == 0 ? static_cast<long long>(fst.st_size) : -1;
  const double per = info.entries ? 1.0 / static_cast<double>(info.entries) : 0.0;
  const bool bdla = info.kind == TM_SIGNATURE_BDLA;
  const char* prefilter = !bdla ? "none" : info.uses_flann ? "flann" : "scan";
  char distance[160];
  if (bdla)
    std::snprintf(distance, sizeof distance, "Eq. 5.18 weights W1..W4 = %.3g %.3g %.3g %.3g", w.w_geodesic,
                  w.w_curvature, w.w_area, w.w_distance);
  else if (info.kind == TM_SIGNATURE_HEAT)
    std::snprintf(distance, sizeof distance, "mean |quantile difference| + %.3g x ShapeDNA L2", w.heat_spectrum_weight);
  else if (info.kind == TM_SIGNATURE_FUSED)
    std::snprintf(distance, sizeof distance,
                  "(EMD + %.3g x strings) x heat^%.3g, by filter-and-refine over the heat part (not exact)",
                  w.fused_strings_weight, w.fused_heat_exponent);
  else
    std::snprintf(distance, sizeof distance, "L1 between the histograms");
  if (json) {
    std::printf(
        "{\"path\":%s,\"kind\":%s,\"entries\":%llu,\"file_bytes\":%lld,\"tree_depth\":%llu,\"leaf_size\":%u,"
        "\"signature_bytes\":%llu,\"index_bytes\":%llu,\"prefilter\":\"%s\","
        "\"weights\":[%.9g,%.9g,%.9g,%.9g],\"heat_spectrum_weight\":%.9g,\"exact\":%s,\"verified\":%s}\n",
        json_string(argv[0]).c_str(), json_string(cli::kind_name(info.kind)).c_str(), (unsigned long long)info.entries,
        file_bytes, (unsigned long long)info.tree_depth, info.leaf_size, (unsigned long long)info.signature_bytes,
        (unsigned long long)info.index_bytes, prefilter, w.w_geodesic, w.w_curvature, w.w_area, w.w_distance,
        w.heat_spectrum_weight, exact_kind(info.kind) ? "true" : "false", verify ? "true" : "false");
  } else {
    std::printf(
        "%s\n  kind         %s\n  entries      %llu (file %lld bytes)\n  tree         depth %llu, leaves of up to %u\n"
        "  memory       signatures %.0f B/entry, index %.1f B/entry beyond them\n"
        "  prefilter    %s\n  distance     %s\n%s",
        argv[0], cli::kind_name(info.kind), (unsigned long long)info.entries, file_bytes,
        (unsigned long long)info.tree_depth, info.leaf_size, info.signature_bytes * per, info.index_bytes * per,
        !bdla             ? "none (per-entry group sums bound the distance)"
        : info.uses_flann ? "FLANN kd-tree over the centroids"
                          : "scan of the 16-bit centroid codes",
        distance, verify ? "  verified     every stored tree distance matches the signatures\n" : "");
  }
  tm_index_destroy(index);
  return 0;
}

}  // namespace

int cmd_index(tm_context* ctx, int argc, char** argv) {
  if (has_help(argc, argv)) {
    std::printf("%s", kIndexUsage);
    return kExitOk;
  }
  if (argc < 1) return usage_error("", kIndexUsage);
  const std::string sub = argv[0];
  if (sub == "build") return index_build(ctx, argc - 1, argv + 1);
  if (sub == "add") return index_add(ctx, argc - 1, argv + 1);
  if (sub == "info") return index_info(ctx, argc - 1, argv + 1);
  return usage_error("unknown index command " + sub, kIndexUsage);
}

}  // namespace cli
