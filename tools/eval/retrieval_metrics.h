// Retrieval accuracy of a distance matrix over a labelled set: the Princeton Shape Benchmark figures
// (Shilane et al. 2004) computed exactly as the reference script ../shared/baselines/retrieval_metrics.py
// computes them, so our numbers can stand beside the D2 / ShapeDNA baseline figures.
//
// Every model queries all the others (itself excluded), ranked by ascending distance; equal distances
// keep index order (numpy argsort kind="stable", which the reference uses). With K-1 relevant models
// for a query (K = its class size): NN = first result relevant; FT / ST = relevant fraction found in
// the first K-1 / 2(K-1) results; E = F-measure of the first e_cut (32) results; DCG = discounted
// cumulative gain (weights 1, 1/log2(2), 1/log2(3), ...) over the ideal DCG.
//
// As in the reference, a query with no relevant model (a class of one) scores 0 on everything but is
// still counted in the mean: all figures are sums over queries divided by the number of models.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "eval/plot_svg.h"

namespace topomatch {

struct RetrievalOptions {
  // Evaluate only models of these classes (empty = all); rows and columns of the others are dropped
  // before ranking, as the reference's --classes does. A name not among the labels is an error.
  std::vector<std::string> classes;
  size_t e_cut = 32;  // E-measure over the first e_cut results (PSB: 32)
};

// The same figures for the models of one class (means over the class's models).
struct ClassScores {
  std::string label;
  size_t size = 0;  // models in the class; a class of 1 has no relevant model and scores 0
  double nn = 0, ft = 0, st = 0, e = 0, dcg = 0;
  std::vector<double> precision;  // at RetrievalScores::recall
};

struct RetrievalScores {
  double nn = 0, ft = 0, st = 0, e = 0, dcg = 0;
  // Mean interpolated precision at recall 0.05, 0.10, ..., 1.00 (the reference's sampling): at each
  // level r, the precision where ceil(r (K-1)) relevant models have been retrieved. Unrounded (the
  // reference's JSON rounds recall to 2 and precision to 4 decimals: see round_like_numpy).
  std::vector<double> recall, precision;
  std::vector<std::string> classes;    // sorted, after the class restriction
  std::vector<ClassScores> per_class;  // parallel to classes
  size_t queries = 0;                  // models evaluated (the divisor of every mean)
  size_t unanswerable = 0;             // of which had no relevant model (classes of one)
};

// distances: row-major n x n with n = labels.size(); row q holds the distances from query q (need not
// be symmetric). The diagonal is ignored. +-Inf is allowed (ranks last/first), NaN off the diagonal
// is kNonFinite. kInvalidArgument for a size mismatch, no models, e_cut == 0, an unknown class.
RetrievalScores evaluate_retrieval(const std::vector<double>& distances, const std::vector<std::string>& labels,
                                   const RetrievalOptions& options = {});

// The recall levels the reference samples, bit-identical to numpy.linspace(0.05, 1.0, 20).
std::vector<double> precision_recall_levels();

// numpy's x.round(decimals) (rint(x * 10^d) / 10^d, halves to even), to write figures exactly as the
// reference's JSON does.
double round_like_numpy(double x, int decimals);

// The scores as a curve (recall rounded to 2 decimals as in the baselines' JSON, precision unrounded).
NamedCurve precision_recall_curve(const RetrievalScores& scores, const std::string& name);

// One method's figures from a baselines JSON file.
struct BaselineScores {
  std::string method;
  double nn = 0, ft = 0, st = 0, e = 0, dcg = 0;
  NamedCurve curve;  // curve.name == method
};

// Reads /work/shared/baselines/base_*.json: a top-level object whose members that are objects with a
// "PR" array of [recall, precision] pairs are methods (also holding "NN", "FT", "ST", "E", "DCG");
// other members ("n", "seconds_per_mesh") are skipped. kIo if unreadable, kMalformed for bad JSON or
// no method in it, kLimitExceeded above 64 MiB or 256 nesting levels.
std::vector<BaselineScores> read_baseline_scores(const std::string& json_path);
std::vector<BaselineScores> parse_baseline_scores(const std::string& json_text);
std::vector<NamedCurve> read_baseline_curves(const std::string& json_path);

}  // namespace topomatch
