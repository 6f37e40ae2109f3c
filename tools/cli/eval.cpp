// topomatch eval DATASET_DIR: retrieval figures (NN, FT, ST, E, DCG, precision-recall) on a labelled set.
#include "commands.h"

#include "core/error.h"
#include "eval/plot_svg.h"
#include "eval/rerank.h"
#include "eval/retrieval_metrics.h"
#include "report/html_report.h"
#include "report/model_pictures.h"
#include "report/thumbnail.h"

#include <unistd.h>

#include <fstream>
#include <sstream>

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

const char* kEvalUsage =
    "usage: topomatch eval DATASET_DIR [--json] [--matrix FILE] [--classes a,b,...]\n"
    "                      [--method heat|bdla|d2|mlsd|strings|mrg|fused|treesha]\n"
    "                      [--out DIR] [--baseline FILE.json] [--curves PR.csv]... [--seeds N]\n"
    "                      [--mrg-resolution R] [--spectrum N] [--spectrum-weight W] [--eigenpairs N]\n"
    "                      [--heat-times K] [--heat-min-time T] [--heat-max-time T] [--heat-quantiles Q]\n"
    "                      [--proxy N] [--from-matrix FILE] [--rerank rl-sim|k-reciprocal|diffusion]\n"
    "                      [--rerank-k K] [--rerank-iterations T] [--rerank-list L] [--rerank-k2 K2]\n"
    "                      [--rerank-lambda X] [--rerank-alpha A] [--html FILE] [--html-hits N]\n"
    "  Reads DATASET_DIR/labels.csv (a header, then a line per model: its columns named file or\n"
    "  path, and class; other columns ignored), describes every model, ranks every model\n"
    "  against all others and prints NN, FT, ST, E (first 32) and DCG with the Princeton Shape\n"
    "  Benchmark definitions, and the median time per stage.\n"
    "  --out DIR      write pr.csv and pr.svg (precision-recall) there (default: DATASET_DIR's name\n"
    "                 under ./eval-out)\n"
    "  --baseline F   add the curves of a baselines JSON file to the plot\n"
    "  --curves F     add the curves of an earlier eval's pr.csv to the plot (repeatable)\n"
    "  --matrix FILE  write the full distance matrix as CSV in the row order of labels.csv\n"
    "  --html FILE    write a self-contained page (no network): every model with thumbnails of it\n"
    "                 and of its --html-hits nearest others by distance (not re-ranked), their\n"
    "                 distances and classes, and for kinds with a flow and vertex regions (bdla,\n"
    "                 fused) the matched regions in the same colours on both (each mesh is loaded\n"
    "                 once more for them; with --from-matrix, for the thumbnails)\n"
    "  --html-hits N  hits per model on the page (default 5)\n"
    "  --method M     heat (heat kernel signature, Sun 2009; the default), bdla (thesis ch. 5),\n"
    "                 d2 (Osada 2001), mlsd (thesis ch. 4), strings (Hong & Kim), mrg (Hilaga\n"
    "                 2001), fused (bdla + strings + heat) or treesha (seed 004); see describe\n"
    "                 --help\n"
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
    "                 method and settings), the precision-recall curve and, with --html, \"html\"\n";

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

// --html: each model's `hits` nearest others by distance, nearest first (ties by index), as
// (model, hit) pairs grouped by model.
std::vector<std::pair<size_t, size_t>> page_pairs(const std::vector<double>& dist, size_t n, size_t hits) {
  std::vector<std::pair<size_t, size_t>> pairs;
  std::vector<size_t> order;
  for (size_t i = 0; i < n; ++i) {
    order.clear();
    for (size_t j = 0; j < n; ++j)
      if (j != i) order.push_back(j);
    const size_t k = std::min(hits, order.size());
    std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](size_t a, size_t b) {
      return dist[i * n + a] < dist[i * n + b] || (dist[i * n + a] == dist[i * n + b] && a < b);
    });
    for (size_t r = 0; r < k; ++r) pairs.push_back({i, order[r]});
  }
  return pairs;
}

// A model's mesh as arrays for the page's pictures; false when it cannot be loaded.
bool load_arrays(tm_context* ctx, const std::string& path, topomatch::MeshArrays& out) {
  tm_mesh* mesh = nullptr;
  if (tm_mesh_load(ctx, path.c_str(), nullptr, &mesh) != TM_OK) return false;
  try {
    out = topomatch::mesh_arrays(ctx, mesh);
  } catch (...) {
    tm_mesh_destroy(mesh);
    throw;
  }
  tm_mesh_destroy(mesh);
  return true;
}

// The page of eval --html: a row per model with its nearest others (tools/report).
topomatch::Report eval_page(const std::string& dir, const std::string& method, const topomatch::RetrievalScores& scores,
                            const std::vector<std::string>& paths, const std::vector<std::string>& labels,
                            const std::vector<double>& dist, const std::vector<std::vector<uint8_t>>& thumbnails,
                            const std::vector<std::pair<size_t, size_t>>& pairs,
                            const std::vector<topomatch::RegionPictures>& pictures) {
  const size_t n = paths.size();
  topomatch::Report report;
  report.title = "topomatch eval " + dir;
  char figures[160];
  std::snprintf(figures, sizeof figures, "%zu models, method %s: NN %.3f, FT %.3f, ST %.3f, E %.3f, DCG %.3f", n,
                method.c_str(), scores.nn, scores.ft, scores.st, scores.e, scores.dcg);
  report.notes = {figures};
  const auto name = [&](size_t i) { return paths[i].substr(dir.size() + 1); };
  for (size_t i = 0; i < n; ++i) report.rows.push_back({{name(i), labels[i], thumbnails[i]}, {}});
  for (size_t p = 0; p < pairs.size(); ++p) {
    const auto [i, j] = pairs[p];
    topomatch::ReportHit hit;
    hit.rank = static_cast<uint32_t>(report.rows[i].hits.size() + 1);
    hit.model = {name(j), labels[j], thumbnails[j]};
    hit.distance = dist[i * n + j];
    if (p < pictures.size()) hit.query_regions_png = pictures[p].a_png, hit.hit_regions_png = pictures[p].b_png;
    report.rows[i].hits.push_back(hit);
  }
  return report;
}
}  // namespace

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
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
  std::string from_matrix, rerank_name = "none", html;
  uint32_t html_hits = 5;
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
    } else if (a == "--html" && value) {
      html = argv[++i];
    } else if (a == "--html-hits" && value) {
      if (!parse_u32(argv[++i], html_hits)) return bad_number(a, argv[i], kEvalUsage);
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
  // --html: every model's thumbnail, and the matched-region pictures of each (model, hit) pair.
  std::vector<std::vector<uint8_t>> thumbnails(html.empty() ? 0 : n);
  std::vector<std::pair<size_t, size_t>> pairs;
  std::vector<topomatch::RegionPictures> pictures;
  const auto thumbnail_of = [&](const tm_mesh* mesh, size_t i) {
    try {
      thumbnails[i] = topomatch::render_thumbnail(topomatch::mesh_arrays(ctx, mesh).raster());
    } catch (const topomatch::Error& e) {
      return fail("--html " + html + ": " + paths[i] + ": " + e.what(), static_cast<tm_status>(e.code()));
    }
    return 0;
  };
  if (!from_matrix.empty()) {
    std::string error;
    if (const tm_status st = read_matrix(from_matrix, n, dist, error)) return fail(error, st);
    for (size_t i = 0; i < thumbnails.size(); ++i) {  // nothing was loaded: load for the pictures alone
      tm_mesh* mesh = nullptr;
      if (tm_mesh_load(ctx, paths[i].c_str(), nullptr, &mesh) != TM_OK) continue;  // "no picture"
      const int rc = thumbnail_of(mesh, i);
      tm_mesh_destroy(mesh);
      if (rc) return rc;
    }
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
      const int rc = st == TM_OK && !html.empty() ? thumbnail_of(mesh, i) : 0;
      tm_mesh_destroy(mesh);
      if (st != TM_OK || rc) {
        progress.interrupt();
        for (tm_signature* s : sigs) tm_signature_destroy(s);
        return rc ? rc : fail(ctx, st, paths[i]);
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
    if (!html.empty()) {  // the flows need the signatures, described here with their vertex regions
      pairs = page_pairs(dist, n, html_hits);
      try {
        pictures = topomatch::region_pictures(
            ctx, pairs, std::vector<const tm_signature*>(sigs.begin(), sigs.end()),
            [&](size_t m, topomatch::MeshArrays& out) { return load_arrays(ctx, paths[m], out); }, &distance);
      } catch (const topomatch::Error& e) {
        for (tm_signature* s : sigs) tm_signature_destroy(s);
        return fail("--html " + html + ": " + e.what(), static_cast<tm_status>(e.code()));
      }
    }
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
  if (!html.empty()) {
    if (pairs.empty()) pairs = page_pairs(dist, n, html_hits);  // --from-matrix
    try {
      topomatch::write_html_report(html,
                                   eval_page(dir, method, scores, paths, labels, dist, thumbnails, pairs, pictures));
    } catch (const topomatch::Error& e) {
      return fail("--html " + html + ": " + e.what(), static_cast<tm_status>(e.code()));
    }
  }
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
    if (!html.empty()) std::printf("\"html\":%s,", json_string(html).c_str());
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
    if (!html.empty()) std::printf("  page: %s\n", html.c_str());
  }
  return 0;
}

}  // namespace cli
