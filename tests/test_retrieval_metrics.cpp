// Retrieval figures against the reference script (../shared/baselines/retrieval_metrics.py, run through
// tests/oracle/retrieval_metrics_oracle.py) and against hand-computed cases; PR curve CSV/SVG output
// and the baselines' JSON reader.
#include "support/missing.h"
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "eval/plot_svg.h"
#include "eval/retrieval_metrics.h"

namespace topomatch {
namespace {

std::string source_dir() {
  const std::string file = __FILE__;
  const size_t slash = file.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : file.substr(0, slash);
}
std::string oracle_script() {
  return source_dir() + "/oracle/retrieval_metrics_oracle.py";
}
std::string baselines_dir() {
  const char* env = std::getenv("TOPOMATCH_BASELINES_DIR");
  return env ? env : source_dir() + "/../../shared/baselines";
}
bool file_exists(const std::string& path) {
  return ::access(path.c_str(), R_OK) == 0;
}

template <typename F>
ErrorCode error_code_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.code();
  }
  return ErrorCode::kInternal;  // "did not throw": no test expects kInternal
}

// Labels for the given class sizes, shuffled so classes interleave in index order.
std::vector<std::string> shuffled_labels(const std::vector<size_t>& sizes, std::mt19937_64& rng) {
  std::vector<std::string> labels;
  for (size_t c = 0; c < sizes.size(); ++c) {
    for (size_t i = 0; i < sizes[c]; ++i) labels.push_back("class" + std::to_string(c));
  }
  std::shuffle(labels.begin(), labels.end(), rng);
  return labels;
}

// Uniform random distances, asymmetric, with no two equal entries in a row (so tie order is moot).
std::vector<double> random_distances(size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::vector<double> d(n * n);
  for (size_t r = 0; r < n; ++r) {
    std::set<double> seen;
    for (size_t c = 0; c < n; ++c) {
      double v;
      do v = u(rng);
      while (!seen.insert(v).second);
      d[r * n + c] = r == c ? 0.0 : v;
    }
  }
  return d;
}

std::vector<double> block_distances(const std::vector<std::string>& labels, double within, double across) {
  const size_t n = labels.size();
  std::vector<double> d(n * n);
  for (size_t r = 0; r < n; ++r) {
    for (size_t c = 0; c < n; ++c) d[r * n + c] = r == c ? 0.0 : labels[r] == labels[c] ? within : across;
  }
  return d;
}

struct OracleResult {
  std::map<std::string, double> figures;
  std::vector<double> levels, recall, precision, raw_recall, raw_precision;
};

// Runs the oracle; returns false with a reason when python3, numpy or the reference module is missing.
bool run_oracle(const std::vector<double>& d, const std::vector<std::string>& labels, const std::string& classes,
                OracleResult& out, std::string& why) {
  if (!file_exists("/usr/bin/python3")) return why = "/usr/bin/python3 is not installed", false;
  if (!file_exists(oracle_script())) return why = "oracle script not found at " + oracle_script(), false;
  char dir_template[] = "/tmp/topomatch_retrieval_XXXXXX";
  if (!::mkdtemp(dir_template)) return why = "cannot create a temporary directory", false;
  const std::string dir = dir_template, in_path = dir + "/matrix.txt", out_path = dir + "/out.txt",
                    err_path = dir + "/err.txt";
  {
    std::ofstream f(in_path);
    f << labels.size() << "\n";
    for (const std::string& l : labels) f << l << "\n";
    char buf[40];
    for (size_t r = 0; r < labels.size(); ++r) {
      for (size_t c = 0; c < labels.size(); ++c) {
        std::snprintf(buf, sizeof buf, "%.17g", d[r * labels.size() + c]);
        f << (c ? " " : "") << buf;
      }
      f << "\n";
    }
  }
  std::string cmd = "/usr/bin/python3 '" + oracle_script() + "' '" + in_path + "'";
  if (!classes.empty()) cmd += " --classes '" + classes + "'";
  cmd += " >'" + out_path + "' 2>'" + err_path + "'";
  const int status = std::system(cmd.c_str());
  std::ifstream err(err_path);
  const std::string err_text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  std::ifstream res(out_path);
  std::string line;
  while (std::getline(res, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "LEVEL" || key == "PR" || key == "RAWPR") {
      size_t j;
      std::string a, b;
      ls >> j >> a >> b;
      if (key == "LEVEL") {
        out.levels.push_back(std::strtod(a.c_str(), nullptr));
      } else {
        (key == "PR" ? out.recall : out.raw_recall).push_back(std::strtod(a.c_str(), nullptr));
        (key == "PR" ? out.precision : out.raw_precision).push_back(std::strtod(b.c_str(), nullptr));
      }
    } else if (!key.empty()) {
      std::string v;
      ls >> v;
      out.figures[key] = std::strtod(v.c_str(), nullptr);
    }
  }
  for (const std::string& p : {in_path, out_path, err_path}) std::remove(p.c_str());
  ::rmdir(dir.c_str());
  if (WIFEXITED(status) && WEXITSTATUS(status) == 77) return why = "oracle skipped: " + err_text, false;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    ADD_FAILURE() << "oracle failed (status " << status << "): " << err_text;
    return why = "oracle failed", false;
  }
  return true;
}

// Every figure and the PR curve, to 1e-12; the recall levels and the JSON-rounded PR exactly.
void expect_matches_oracle(const RetrievalScores& s, const OracleResult& o) {
  constexpr double kTol = 1e-12;
  ASSERT_EQ(o.figures.size(), 5u);
  EXPECT_NEAR(s.nn, o.figures.at("NN"), kTol);
  EXPECT_NEAR(s.ft, o.figures.at("FT"), kTol);
  EXPECT_NEAR(s.st, o.figures.at("ST"), kTol);
  EXPECT_NEAR(s.e, o.figures.at("E"), kTol);
  EXPECT_NEAR(s.dcg, o.figures.at("DCG"), kTol);
  EXPECT_EQ(precision_recall_levels(), o.levels);
  ASSERT_EQ(s.precision.size(), 20u);
  ASSERT_EQ(o.raw_precision.size(), 20u);
  ASSERT_EQ(o.precision.size(), 20u);
  for (size_t j = 0; j < 20; ++j) {
    EXPECT_NEAR(s.precision[j], o.raw_precision[j], kTol) << "PR point " << j;
    EXPECT_EQ(s.recall[j], o.recall[j]) << "PR point " << j;
    EXPECT_EQ(round_like_numpy(s.precision[j], 4), o.precision[j]) << "PR point " << j;
  }
}

TEST(RetrievalMetrics, random_matrices_match_reference_script) {
  std::mt19937_64 rng(20261212);
  // Class sizes of all kinds, a singleton among them; the large one exceeds the E cut of 32.
  const std::vector<std::vector<size_t>> sets = {
      {1, 2, 3, 5, 8}, {4, 4, 4}, {1, 1, 6, 9, 2}, {2, 40, 7, 1, 3}, {13, 11, 1, 20, 5, 2}};
  for (size_t t = 0; t < sets.size(); ++t) {
    SCOPED_TRACE("set " + std::to_string(t));
    const std::vector<std::string> labels = shuffled_labels(sets[t], rng);
    const std::vector<double> d = random_distances(labels.size(), rng);
    OracleResult o;
    std::string why;
    if (!run_oracle(d, labels, "", o, why)) TM_SKIP_IF_MISSING(why);
    expect_matches_oracle(evaluate_retrieval(d, labels), o);
  }
}

TEST(RetrievalMetrics, informative_matrix_matches_reference_script) {
  // Distances correlated with the classes, so the figures are far from both 0 and chance.
  std::mt19937_64 rng(7);
  const std::vector<std::string> labels = shuffled_labels({10, 9, 8, 6, 1, 35}, rng);
  std::vector<double> d = random_distances(labels.size(), rng);
  for (size_t r = 0; r < labels.size(); ++r) {
    for (size_t c = 0; c < labels.size(); ++c) {
      if (labels[r] == labels[c]) d[r * labels.size() + c] *= 0.15;
    }
  }
  OracleResult o;
  std::string why;
  if (!run_oracle(d, labels, "", o, why)) TM_SKIP_IF_MISSING(why);
  const RetrievalScores s = evaluate_retrieval(d, labels);
  EXPECT_GT(s.nn, 0.5);
  expect_matches_oracle(s, o);
}

TEST(RetrievalMetrics, class_restriction_matches_reference_script) {
  std::mt19937_64 rng(99);
  const std::vector<std::string> labels = shuffled_labels({5, 7, 1, 4, 9}, rng);
  const std::vector<double> d = random_distances(labels.size(), rng);
  OracleResult o;
  std::string why;
  if (!run_oracle(d, labels, "class1,class2,class4", o, why)) TM_SKIP_IF_MISSING(why);
  RetrievalOptions opt;
  opt.classes = {"class4", "class1", "class2"};
  const RetrievalScores s = evaluate_retrieval(d, labels, opt);
  EXPECT_EQ(s.queries, 17u);
  expect_matches_oracle(s, o);
}

TEST(RetrievalMetrics, perfect_matrix_scores_one) {
  std::mt19937_64 rng(3);
  const std::vector<std::string> labels = shuffled_labels({3, 4, 5, 2}, rng);
  const RetrievalScores s = evaluate_retrieval(block_distances(labels, 0.1, 1.0), labels);
  EXPECT_DOUBLE_EQ(s.nn, 1.0);
  EXPECT_DOUBLE_EQ(s.ft, 1.0);
  EXPECT_DOUBLE_EQ(s.st, 1.0);
  EXPECT_DOUBLE_EQ(s.dcg, 1.0);
  for (double p : s.precision) EXPECT_DOUBLE_EQ(p, 1.0);
  // E with all K-1 relevant in the first 32: P = (K-1)/32, R = 1, F = 2(K-1)/(32+K-1).
  double e = 0;
  for (size_t k : {3, 4, 5, 2}) e += double(k) * 2.0 * double(k - 1) / (32.0 + double(k - 1));
  EXPECT_NEAR(s.e, e / 14.0, 1e-15);
  EXPECT_EQ(s.unanswerable, 0u);
}

TEST(RetrievalMetrics, reversed_matrix_scores_low) {
  // Three classes of three: every query sees its 6 strangers before its 2 kin (ranks 7 and 8).
  const std::vector<std::string> labels = {"a", "b", "c", "a", "b", "c", "a", "b", "c"};
  const RetrievalScores s = evaluate_retrieval(block_distances(labels, 1.0, 0.1), labels);
  EXPECT_EQ(s.nn, 0.0);
  EXPECT_EQ(s.ft, 0.0);
  EXPECT_EQ(s.st, 0.0);
  EXPECT_NEAR(s.e, 2.0 / 17.0, 1e-15);  // P = 2/32, R = 1
  EXPECT_NEAR(s.dcg, (1.0 / std::log2(7.0) + 1.0 / 3.0) / 2.0, 1e-15);
  for (size_t j = 0; j < 20; ++j) {
    // Recall <= 0.5 needs 1 kin (found at rank 7), above needs 2 (rank 8).
    EXPECT_NEAR(s.precision[j], s.recall[j] <= 0.5 ? 1.0 / 7.0 : 2.0 / 8.0, 1e-15) << s.recall[j];
  }
}

TEST(RetrievalMetrics, hand_computed_four_models) {
  const std::vector<std::string> labels = {"a", "a", "b", "b"};
  const std::vector<double> d = {0.0, 0.3, 0.1, 0.5,   //
                                 0.3, 0.0, 0.2, 0.4,   //
                                 0.1, 0.2, 0.0, 0.05,  //
                                 0.5, 0.4, 0.6, 0.0};
  // Rankings: q0 -> b a b, q1 -> b a b, q2 -> b a a, q3 -> a a b.
  const RetrievalScores s = evaluate_retrieval(d, labels);
  EXPECT_DOUBLE_EQ(s.nn, 0.25);
  EXPECT_DOUBLE_EQ(s.ft, 0.25);
  EXPECT_DOUBLE_EQ(s.st, 0.75);
  EXPECT_DOUBLE_EQ(s.e, 2.0 / 33.0);
  // Rank 2 weighs 1/log2(2) = 1 like rank 1, so q0 and q1 still get DCG 1.
  EXPECT_DOUBLE_EQ(s.dcg, (3.0 + 1.0 / std::log2(3.0)) / 4.0);
  for (double p : s.precision) EXPECT_DOUBLE_EQ(p, (0.5 + 0.5 + 1.0 + 1.0 / 3.0) / 4.0);
  ASSERT_EQ(s.classes, (std::vector<std::string>{"a", "b"}));
  const ClassScores& a = s.per_class[0];
  const ClassScores& b = s.per_class[1];
  EXPECT_EQ(a.size, 2u);
  EXPECT_DOUBLE_EQ(a.nn, 0.0);
  EXPECT_DOUBLE_EQ(a.st, 1.0);
  EXPECT_DOUBLE_EQ(a.dcg, 1.0);
  EXPECT_DOUBLE_EQ(b.nn, 0.5);
  EXPECT_DOUBLE_EQ(b.ft, 0.5);
  EXPECT_DOUBLE_EQ(b.st, 0.5);
  EXPECT_DOUBLE_EQ(b.dcg, (1.0 + 1.0 / std::log2(3.0)) / 2.0);
  EXPECT_DOUBLE_EQ(b.precision[0], 2.0 / 3.0);
}

TEST(RetrievalMetrics, ties_keep_index_order_and_singletons_count_as_zero) {
  // All distances equal: each query ranks the others by index. "b" is alone in its class.
  const std::vector<std::string> labels = {"a", "b", "a"};
  const std::vector<double> d(9, 1.0);
  const RetrievalScores s = evaluate_retrieval(d, labels);
  // q0 sees b then a (NN 0); q2 sees a first (NN 1); q1 has no kin, scores 0 but divides: 1/3.
  EXPECT_DOUBLE_EQ(s.nn, 1.0 / 3.0);
  EXPECT_EQ(s.queries, 3u);
  EXPECT_EQ(s.unanswerable, 1u);
  ASSERT_EQ(s.per_class.size(), 2u);
  EXPECT_EQ(s.per_class[1].label, "b");
  EXPECT_EQ(s.per_class[1].size, 1u);
  EXPECT_EQ(s.per_class[1].nn, 0.0);
  EXPECT_EQ(s.per_class[1].dcg, 0.0);
  EXPECT_DOUBLE_EQ(s.per_class[0].nn, 0.5);
}

TEST(RetrievalMetrics, overall_is_size_weighted_mean_of_classes) {
  std::mt19937_64 rng(5);
  const std::vector<std::string> labels = shuffled_labels({6, 1, 3, 12, 2}, rng);
  const RetrievalScores s = evaluate_retrieval(random_distances(labels.size(), rng), labels);
  double nn = 0, ft = 0, st = 0, e = 0, dcg = 0, p7 = 0;
  for (const ClassScores& c : s.per_class) {
    const double w = double(c.size) / double(s.queries);
    nn += w * c.nn, ft += w * c.ft, st += w * c.st, e += w * c.e, dcg += w * c.dcg, p7 += w * c.precision[7];
  }
  EXPECT_NEAR(nn, s.nn, 1e-12);
  EXPECT_NEAR(ft, s.ft, 1e-12);
  EXPECT_NEAR(st, s.st, 1e-12);
  EXPECT_NEAR(e, s.e, 1e-12);
  EXPECT_NEAR(dcg, s.dcg, 1e-12);
  EXPECT_NEAR(p7, s.precision[7], 1e-12);
}

TEST(RetrievalMetrics, class_restriction_equals_evaluating_the_submatrix) {
  std::mt19937_64 rng(11);
  const std::vector<std::string> labels = shuffled_labels({4, 5, 6}, rng);
  const std::vector<double> d = random_distances(labels.size(), rng);
  std::vector<size_t> keep;
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != "class1") keep.push_back(i);
  }
  std::vector<double> sub;
  std::vector<std::string> sub_labels;
  for (size_t r : keep) {
    sub_labels.push_back(labels[r]);
    for (size_t c : keep) sub.push_back(d[r * labels.size() + c]);
  }
  RetrievalOptions opt;
  opt.classes = {"class0", "class2"};
  const RetrievalScores restricted = evaluate_retrieval(d, labels, opt);
  const RetrievalScores direct = evaluate_retrieval(sub, sub_labels);
  EXPECT_EQ(restricted.queries, 10u);
  EXPECT_EQ(restricted.classes, (std::vector<std::string>{"class0", "class2"}));
  EXPECT_EQ(restricted.nn, direct.nn);
  EXPECT_EQ(restricted.ft, direct.ft);
  EXPECT_EQ(restricted.st, direct.st);
  EXPECT_EQ(restricted.e, direct.e);
  EXPECT_EQ(restricted.dcg, direct.dcg);
  EXPECT_EQ(restricted.precision, direct.precision);
  EXPECT_NE(restricted.dcg, evaluate_retrieval(d, labels).dcg);

  opt.classes = {"class0", "no_such_class"};
  EXPECT_EQ(error_code_of([&] { evaluate_retrieval(d, labels, opt); }), ErrorCode::kInvalidArgument);
}

TEST(RetrievalMetrics, rejects_bad_inputs) {
  const std::vector<std::string> labels = {"a", "a", "b"};
  std::vector<double> d(9, 1.0);
  EXPECT_EQ(error_code_of([&] { evaluate_retrieval(std::vector<double>(8, 1.0), labels); }),
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(error_code_of([&] { evaluate_retrieval({}, {}); }), ErrorCode::kInvalidArgument);
  RetrievalOptions zero_cut;
  zero_cut.e_cut = 0;
  EXPECT_EQ(error_code_of([&] { evaluate_retrieval(d, labels, zero_cut); }), ErrorCode::kInvalidArgument);
  d[4] = std::nan("");  // diagonal: ignored
  EXPECT_NO_THROW(evaluate_retrieval(d, labels));
  d[5] = std::nan("");
  EXPECT_EQ(error_code_of([&] { evaluate_retrieval(d, labels); }), ErrorCode::kNonFinite);
  d[5] = HUGE_VAL;  // infinite distances rank last
  d[1] = -HUGE_VAL;
  EXPECT_NEAR(evaluate_retrieval(d, labels).nn, 2.0 / 3.0, 1e-15);
}

TEST(RetrievalMetrics, recall_levels_and_numpy_rounding) {
  const std::vector<double> levels = precision_recall_levels();
  ASSERT_EQ(levels.size(), 20u);
  EXPECT_EQ(levels.front(), 0.05);
  EXPECT_EQ(levels.back(), 1.0);
  EXPECT_EQ(levels[7], 0.39999999999999997);  // numpy.linspace(0.05, 1.0, 20)[7], not 0.4
  EXPECT_EQ(round_like_numpy(levels[7], 2), 0.4);
  EXPECT_EQ(round_like_numpy(2.5, 0), 2.0);  // halves to even, like numpy.rint
  EXPECT_EQ(round_like_numpy(0.5404761904761904, 4), 0.5405);
}

TEST(RetrievalMetrics, reads_baseline_json) {
  const std::string path = baselines_dir() + "/base_tosca.json";
  if (!file_exists(path)) TM_SKIP_IF_MISSING("baselines not found at " << path);
  const std::vector<BaselineScores> b = read_baseline_scores(path);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].method, "D2");
  EXPECT_EQ(b[1].method, "ShapeDNA");
  EXPECT_EQ(b[0].nn, 0.4567901234567901);
  EXPECT_EQ(b[1].nn, 1.0);
  EXPECT_EQ(b[1].dcg, 0.9800876731785547);
  ASSERT_EQ(b[0].curve.precision.size(), 20u);
  EXPECT_EQ(b[0].curve.precision[0], 0.6053);
  EXPECT_EQ(b[1].curve.precision[19], 0.8465);
  // Same sampling as our curves, so they can be drawn and compared point by point.
  EXPECT_EQ(b[0].curve.recall, evaluate_retrieval(std::vector<double>(4, 1.0), {"x", "x"}).recall);
  const std::vector<NamedCurve> curves = read_baseline_curves(path);
  ASSERT_EQ(curves.size(), 2u);
  EXPECT_EQ(curves[1].name, "ShapeDNA");
}

TEST(RetrievalMetrics, baseline_json_reader_rejects_malformed_input) {
  const std::string good = R"({"n": 3, "M": {"NN": 0.5, "PR": [[0.05, 1.0], [1.0, 0.25e0]]}, "t": {"M": 1}})";
  const std::vector<BaselineScores> ok = parse_baseline_scores(good);
  ASSERT_EQ(ok.size(), 1u);
  EXPECT_EQ(ok[0].curve.precision[1], 0.25);
  EXPECT_TRUE(std::isnan(ok[0].ft));  // absent figure
  // Every proper prefix is incomplete JSON.
  for (size_t len = 0; len < good.size(); ++len) {
    EXPECT_EQ(error_code_of([&] { parse_baseline_scores(good.substr(0, len)); }), ErrorCode::kMalformed) << len;
  }
  for (const std::string bad :
       {R"([1, 2])", R"({"n": 3})", R"({"M": {"PR": 5}})", R"({"M": {"PR": [[0.1]]}})",
        R"({"M": {"PR": [[0.1, "x"]]}})", R"({"M": {"NN": "a", "PR": []}})", R"({"M": {"PR": []}} x)",
        R"({"M": {"PR": [[01, 2]]}})", R"({"M": {"PR": [[1., 2]]}})", R"({"M\q": {"PR": []}})",
        R"({"M\u12": {"PR": []}})", R"({"M": {"PR": [[-, 2]]}})", "{\"M\x01\": {\"PR\": []}}", "Infinity",
        R"({"M": {"PR": [[1, 2],]}})", R"({"M" {"PR": []}})"}) {
    EXPECT_EQ(error_code_of([&] { parse_baseline_scores(bad); }), ErrorCode::kMalformed) << bad;
  }
  EXPECT_EQ(error_code_of([&] { parse_baseline_scores(std::string(100000, '[')); }), ErrorCode::kLimitExceeded);
  EXPECT_EQ(error_code_of([&] { read_baseline_scores("/nonexistent/base.json"); }), ErrorCode::kIo);
}

// Tags open and close in order (a tiny XML well-formedness check: no comments/CDATA in our output).
bool tags_balanced(const std::string& xml, std::string& why) {
  std::vector<std::string> stack;
  size_t i = 0;
  while ((i = xml.find('<', i)) != std::string::npos) {
    const size_t end = xml.find('>', i);
    if (end == std::string::npos) return why = "unterminated tag", false;
    const std::string tag = xml.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.empty()) return why = "empty tag", false;
    if (tag[0] == '?') continue;
    if (tag[0] == '/') {
      if (stack.empty() || stack.back() != tag.substr(1)) return why = "unexpected </" + tag.substr(1) + ">", false;
      stack.pop_back();
    } else if (tag.back() != '/') {
      stack.push_back(tag.substr(0, tag.find(' ')));
    }
    if (tag.find('<') != std::string::npos) return why = "'<' inside a tag", false;
  }
  if (!stack.empty()) return why = "<" + stack.back() + "> not closed", false;
  return true;
}

TEST(PlotSvg, svg_is_well_formed_and_names_every_curve) {
  std::mt19937_64 rng(1);
  const std::vector<std::string> labels = shuffled_labels({4, 6, 5}, rng);
  const RetrievalScores s = evaluate_retrieval(random_distances(labels.size(), rng), labels);
  std::vector<NamedCurve> curves;
  for (int k = 0; k < 9; ++k) curves.push_back(precision_recall_curve(s, "method " + std::to_string(k)));
  curves.push_back({"A<&>B", {0.0, 0.5, 1.0}, {1.0, std::nan(""), 0.2}});
  const std::string svg = precision_recall_svg(curves, "PR on \"tosca\" & co");
  std::string why;
  EXPECT_TRUE(tags_balanced(svg, why)) << why;
  EXPECT_EQ(svg.rfind("<svg ", 0), std::string::npos);  // starts with the XML declaration
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  for (int k = 0; k < 9; ++k) EXPECT_NE(svg.find(">method " + std::to_string(k) + "<"), std::string::npos) << k;
  EXPECT_NE(svg.find("A&lt;&amp;&gt;B"), std::string::npos);
  EXPECT_NE(svg.find("PR on &quot;tosca&quot; &amp; co"), std::string::npos);
  EXPECT_NE(svg.find(">Recall<"), std::string::npos);
  EXPECT_NE(svg.find(">Precision<"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);  // colours ran out: dashes take over
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("<script"), std::string::npos);
  EXPECT_EQ(svg.find("href"), std::string::npos);
  EXPECT_EQ(svg.find("@import"), std::string::npos);
  EXPECT_EQ(error_code_of([&] { precision_recall_svg({{"bad", {0.1}, {}}}, "t"); }), ErrorCode::kInvalidArgument);
  // Optional: TOPOMATCH_WRITE_SVG=path writes the picture for a look.
  if (const char* out = std::getenv("TOPOMATCH_WRITE_SVG")) {
    std::vector<NamedCurve> shown = {precision_recall_curve(s, "random matrix")};
    const std::string json = baselines_dir() + "/base_tosca.json";
    if (file_exists(json)) {
      for (NamedCurve& c : read_baseline_curves(json)) shown.push_back(std::move(c));
    }
    std::ofstream(out) << precision_recall_svg(shown, "tosca5k: precision-recall");
  }
}

TEST(PlotSvg, csv_lists_every_point_and_quotes_names) {
  const std::vector<NamedCurve> curves = {{"D2", {0.05, 1.0}, {0.6053, 0.1919}}, {"ours, \"v2\"", {0.05}, {0.1 + 0.2}}};
  EXPECT_EQ(precision_recall_csv(curves),
            "method,recall,precision\n"
            "D2,0.05,0.6053\n"
            "D2,1,0.1919\n"
            "\"ours, \"\"v2\"\"\",0.05,0.30000000000000004\n");
  EXPECT_EQ(error_code_of([&] { precision_recall_csv({{"bad", {0.1, 0.2}, {0.3}}}); }), ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace topomatch
