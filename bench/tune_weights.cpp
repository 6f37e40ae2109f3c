// Sweeps the ground-distance weights W1..W4 of Eq. 5.18 (step 0.1, summing to 1) and the
// point/ring kind penalty over labelled sets, describing each model once, and prints the
// retrieval figures of every setting, best first by NN + FT + ST + DCG summed over the sets.
// Options before the sets change how the models are described (the library's defaults
// otherwise), so the describe settings can be compared too; --weights evaluates one W only.
//
//   tune_weights [OPTIONS] SET_DIR[:class,class,...] ...      (e.g. build/data/tosca5k)
//     --seeds N  --angle DEG  --source-parent F  --min-final F  --centre-samples N
//     --distances dijkstra|fmm|heat  --heat-lsd  --weighting uniform|area  --min-component F
//     --curvature mean|normalized  --weights W1,W2,W3,W4  --kind-penalty P
#include "eval/retrieval_metrics.h"
#include "io/mesh_io.h"
#include "kinds/signature_distance.h"
#include "mesh/repair.h"
#include "kinds/describe.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace topomatch;

struct Set {
  std::string name;
  std::vector<Signature> sigs;
  std::vector<std::string> labels;
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr, "tune_weights: %s (see the comment at the top of bench/tune_weights.cpp)\n", why);
  std::exit(1);
}

// The value of a named choice (--distances fmm, ...); anything else is a usage error.
template <class T>
T pick(const std::string& value, std::initializer_list<std::pair<const char*, T>> choices, const char* why) {
  for (const auto& [name, v] : choices) {
    if (value == name) return v;
  }
  usage(why);
}

int main(int argc, char** argv) {
  std::vector<Set> sets;
  DescribeOptions describe;
  bool one_weight = false;
  GroundDistanceOptions fixed;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag.rfind("--", 0) == 0) {
      if (flag == "--heat-lsd") {
        describe.topology.heat_method_lsd = true;
        continue;
      }
      if (i + 1 >= argc) usage(("missing value after " + flag).c_str());
      const std::string value = argv[++i];
      const double x = std::atof(value.c_str());
      if (flag == "--seeds")
        describe.topology.seed_count = static_cast<uint32_t>(x);
      else if (flag == "--angle")
        describe.topology.normal_angle_threshold_deg = x;
      else if (flag == "--source-parent")
        describe.topology.source_parent_fraction = x;
      else if (flag == "--min-final")
        describe.topology.min_final_fraction = x;
      else if (flag == "--centre-samples")
        describe.features.centre_samples = static_cast<uint32_t>(x);
      else if (flag == "--min-component")
        describe.features.min_component_fraction = x;
      else if (flag == "--kind-penalty")
        fixed.kind_penalty = x;
      else if (flag == "--distances")
        describe.features.distances = pick<GeodesicSolver>(value,
                                                           {{"dijkstra", GeodesicSolver::kDijkstra},
                                                            {"fmm", GeodesicSolver::kFastMarching},
                                                            {"heat", GeodesicSolver::kHeatMethod}},
                                                           "--distances takes dijkstra, fmm or heat");
      else if (flag == "--weighting")
        describe.features.component_weighting = pick<ComponentWeighting>(
            value, {{"uniform", ComponentWeighting::kUniform}, {"area", ComponentWeighting::kArea}},
            "--weighting takes uniform or area");
      else if (flag == "--curvature")
        describe.features.curvature = pick<CurvatureAveraging>(
            value,
            {{"mean", CurvatureAveraging::kNormalizeMean}, {"normalized", CurvatureAveraging::kMeanOfNormalized}},
            "--curvature takes mean or normalized");
      else if (flag == "--weights") {
        if (std::sscanf(value.c_str(), "%lf,%lf,%lf,%lf", &fixed.w_geodesic, &fixed.w_curvature, &fixed.w_area,
                        &fixed.w_distance) != 4)
          usage("--weights takes W1,W2,W3,W4");
        one_weight = true;
      } else {
        usage(("unknown option " + flag).c_str());
      }
      continue;
    }
    std::string arg = argv[i], dir = arg, filter;
    const size_t colon = arg.find(':');
    if (colon != std::string::npos) dir = arg.substr(0, colon), filter = "," + arg.substr(colon + 1) + ",";
    std::ifstream in(dir + "/labels.csv");
    std::string line;
    std::getline(in, line);
    Set s;
    s.name = arg;
    while (std::getline(in, line)) {
      const size_t c = line.find(',');
      if (c == std::string::npos) continue;
      const std::string label = line.substr(c + 1);
      if (!filter.empty() && filter.find("," + label + ",") == std::string::npos) continue;
      const SurfaceMesh mesh = repair_mesh(read_mesh_file(dir + "/" + line.substr(0, c), MeshFormat::kAuto)).mesh;
      s.sigs.push_back(describe_mesh(mesh, describe));
      s.labels.push_back(label);
    }
    std::fprintf(stderr, "%s: %zu models described\n", arg.c_str(), s.sigs.size());
    sets.push_back(std::move(s));
  }
  struct Row {
    GroundDistanceOptions g;
    double score = 0;
    std::vector<RetrievalScores> scores;
  };
  std::vector<Row> rows;
  if (sets.empty()) usage("no labelled set given");
  std::vector<GroundDistanceOptions> grid;
  if (one_weight) {
    check_ground_distance_options(fixed);
    grid.push_back(fixed);
  } else {
    for (int a = 0; a <= 10; ++a)
      for (int b = 0; a + b <= 10; ++b)
        for (int c = 0; a + b + c <= 10; ++c)
          for (double kp : {0.0, 0.25}) {
            GroundDistanceOptions g;
            g.w_geodesic = a / 10.0;
            g.w_curvature = b / 10.0;
            g.w_area = c / 10.0;
            g.w_distance = (10 - a - b - c) / 10.0;
            g.kind_penalty = kp;
            grid.push_back(g);
          }
  }
  EmdSolver solver;
  for (const GroundDistanceOptions& g : grid) {
    Row r;
    r.g = g;
    for (const Set& s : sets) {
      const size_t n = s.sigs.size();
      std::vector<double> d(n * n, 0.0);
      for (size_t i = 0; i < n; ++i)
        for (size_t j = i + 1; j < n; ++j)
          d[i * n + j] = d[j * n + i] = signature_distance(s.sigs[i], s.sigs[j], r.g, &solver);
      r.scores.push_back(evaluate_retrieval(d, s.labels));
      const RetrievalScores& x = r.scores.back();
      r.score += x.nn + x.ft + x.st + x.dcg;
    }
    rows.push_back(r);
  }
  std::sort(rows.begin(), rows.end(), [](const Row& x, const Row& y) { return x.score > y.score; });
  for (size_t k = 0; k < std::min<size_t>(rows.size(), 15); ++k) {
    const Row& r = rows[k];
    std::printf("W=(%.1f %.1f %.1f %.1f) kind %.2f  score %.3f", r.g.w_geodesic, r.g.w_curvature, r.g.w_area,
                r.g.w_distance, r.g.kind_penalty, r.score);
    for (const auto& x : r.scores)
      std::printf(" | NN %.3f FT %.3f ST %.3f E %.3f DCG %.3f", x.nn, x.ft, x.st, x.e, x.dcg);
    std::printf("\n");
  }
  return 0;
}
