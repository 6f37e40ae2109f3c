// Sweeps the ground-distance weights W1..W4 of Eq. 5.18 (step 0.1, summing to 1) and the
// point/ring kind penalty over labelled sets, describing each model once, and prints the
// retrieval figures of every setting, best first by NN + FT + ST + DCG summed over the sets.
//
//   tune_weights SET_DIR[:class,class,...] ...      (e.g. build/data/tosca5k)
#include "eval/retrieval_metrics.h"
#include "io/mesh_io.h"
#include "match/signature_distance.h"
#include "mesh/repair.h"
#include "signature/describe.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace topomatch;

struct Set {
  std::string name;
  std::vector<Signature> sigs;
  std::vector<std::string> labels;
};

int main(int argc, char** argv) {
  std::vector<Set> sets;
  for (int i = 1; i < argc; ++i) {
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
      s.sigs.push_back(describe_mesh(mesh));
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
  EmdSolver solver;
  for (int a = 0; a <= 10; ++a)
    for (int b = 0; a + b <= 10; ++b)
      for (int c = 0; a + b + c <= 10; ++c)
        for (double kp : {0.0, 0.25}) {
          Row r;
          r.g.w_geodesic = a / 10.0;
          r.g.w_curvature = b / 10.0;
          r.g.w_area = c / 10.0;
          r.g.w_distance = (10 - a - b - c) / 10.0;
          r.g.kind_penalty = kp;
          for (const Set& s : sets) {
            const size_t n = s.sigs.size();
            std::vector<double> d(n * n, 0.0);
            for (size_t i = 0; i < n; ++i)
              for (size_t j = i + 1; j < n; ++j) d[i * n + j] = d[j * n + i] = signature_distance(s.sigs[i], s.sigs[j], r.g, &solver);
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
    for (const auto& x : r.scores) std::printf(" | NN %.3f FT %.3f ST %.3f E %.3f DCG %.3f", x.nn, x.ft, x.st, x.e, x.dcg);
    std::printf("\n");
  }
  return 0;
}
