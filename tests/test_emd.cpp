// Exact EMD: agreement with POT's network simplex (oracle script, skipped when POT is missing), feasibility
// of the returned flow, closed-form cases, metric properties and input validation.
#include "match/emd.h"

#include "core/error.h"

#include "support/missing.h"
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace topomatch {
namespace {

struct Problem {
  std::vector<double> a, b, cost;
  uint32_t n = 0, m = 0;
};

using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo = 0, double hi = 1) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
int uniform_int(Rng& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

// Random masses with about `zero_fraction` exact zeros (at least one positive), normalised to total 1.
std::vector<double> random_masses(Rng& rng, uint32_t count, double zero_fraction) {
  std::vector<double> w(count);
  double total = 0;
  for (double& x : w) {
    x = uniform(rng) < zero_fraction ? 0.0 : uniform(rng, 0.01, 1.0);
    total += x;
  }
  if (total == 0) {
    w[uniform_int(rng, 0, static_cast<int>(count) - 1)] = 1;
    total = 1;
  }
  for (double& x : w) x /= total;
  return w;
}

std::vector<double> random_points(Rng& rng, uint32_t count, int dim) {
  std::vector<double> p(static_cast<size_t>(count) * dim);
  for (double& x : p) x = uniform(rng, -1, 1);
  return p;
}

// Ground distance between point sets (metric): Euclidean (l1 == false) or L1.
std::vector<double> point_distances(const std::vector<double>& p, const std::vector<double>& q, int dim, bool l1) {
  const size_t n = p.size() / dim, m = q.size() / dim;
  std::vector<double> c(n * m);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < m; ++j) {
      double s = 0;
      for (int k = 0; k < dim; ++k) {
        const double d = p[i * dim + k] - q[j * dim + k];
        s += l1 ? std::fabs(d) : d * d;
      }
      c[i * m + j] = l1 ? s : std::sqrt(s);
    }
  }
  return c;
}

// Kinds: 0 Euclidean, 1 L1, 2 uniform non-metric, 3 small integers (many ties), 4 signed non-metric.
Problem random_problem(Rng& rng, int kind, uint32_t max_size = 60) {
  Problem p;
  p.n = static_cast<uint32_t>(uniform_int(rng, 1, static_cast<int>(max_size)));
  p.m = static_cast<uint32_t>(uniform_int(rng, 1, static_cast<int>(max_size)));
  const double zeros = uniform(rng) < 0.5 ? 0.0 : 0.3;
  p.a = random_masses(rng, p.n, zeros);
  p.b = random_masses(rng, p.m, zeros);
  if (kind <= 1) {
    const int dim = uniform_int(rng, 1, 5);
    p.cost = point_distances(random_points(rng, p.n, dim), random_points(rng, p.m, dim), dim, kind == 1);
  } else {
    p.cost.resize(static_cast<size_t>(p.n) * p.m);
    for (double& c : p.cost) {
      c = kind == 2 ? uniform(rng) : kind == 3 ? static_cast<double>(uniform_int(rng, 0, 3)) : uniform(rng, -1, 1);
    }
  }
  return p;
}

EmdResult solve(const Problem& p, bool flow = true) {
  EmdOptions o;
  o.compute_flow = flow;
  return earth_movers_distance(p.a.data(), p.n, p.b.data(), p.m, p.cost.data(), o);
}

double max_abs(const std::vector<double>& v) {
  double r = 0;
  for (double x : v) r = std::max(r, std::fabs(x));
  return r;
}

// The flow is a transport plan of a onto b, and its cost is the reported distance.
void expect_feasible(const Problem& p, const EmdResult& r) {
  std::vector<double> out(p.n, 0.0), in(p.m, 0.0);
  double cost = 0, abs_cost = 0;
  for (size_t k = 0; k < r.flow.size(); ++k) {
    const EmdFlow& f = r.flow[k];
    ASSERT_LT(f.from, p.n);
    ASSERT_LT(f.to, p.m);
    ASSERT_GT(f.mass, 0.0);
    if (k > 0) {
      const EmdFlow& g = r.flow[k - 1];
      ASSERT_TRUE(g.from < f.from || (g.from == f.from && g.to < f.to)) << "flow not sorted";
    }
    out[f.from] += f.mass;
    in[f.to] += f.mass;
    const double c = f.mass * p.cost[static_cast<size_t>(f.from) * p.m + f.to];
    cost += c;
    abs_cost += std::fabs(c);
  }
  for (uint32_t i = 0; i < p.n; ++i) ASSERT_NEAR(out[i], p.a[i], 1e-12) << "row " << i;
  for (uint32_t j = 0; j < p.m; ++j) ASSERT_NEAR(in[j], p.b[j], 1e-12) << "column " << j;
  ASSERT_NEAR(cost, r.distance, 1e-13 * abs_cost + 1e-300);
  // A basic solution: at most n + m - 1 positive entries.
  ASSERT_LE(r.flow.size(), static_cast<size_t>(p.n + p.m - 1));
}

void write_u32(std::ofstream& f, uint32_t v) {
  f.write(reinterpret_cast<const char*>(&v), sizeof v);
}
void write_doubles(std::ofstream& f, const std::vector<double>& v) {
  f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(double)));
}

std::string oracle_script() {
#ifdef TOPOMATCH_SOURCE_DIR
  return std::string(TOPOMATCH_SOURCE_DIR) + "/tests/oracle/pot_emd.py";
#else
  std::string here = __FILE__;
  return here.substr(0, here.find_last_of('/') + 1) + "oracle/pot_emd.py";
#endif
}

TEST(Emd, emd_matches_pot_network_simplex_on_random_problems) {
  const char* python = "/usr/bin/python3";
  const std::string script = oracle_script();
  if (access(python, X_OK) != 0) TM_SKIP_IF_MISSING(python << " not found: POT oracle skipped");
  if (access(script.c_str(), R_OK) != 0) TM_SKIP_IF_MISSING(script << " not found: POT oracle skipped");

  Rng rng(20001);
  std::vector<Problem> problems;
  for (int k = 0; k < 2000; ++k) problems.push_back(random_problem(rng, k % 5));
  // Cost scales far from 1 (the tolerances must follow the scale).
  for (int k = 0; k < 100; ++k) {
    Problem p = random_problem(rng, k % 5);
    const double scale = k % 2 == 0 ? 1e-8 : 1e8;
    for (double& c : p.cost) c *= scale;
    problems.push_back(p);
  }

  const std::string base = ::testing::TempDir() + "topomatch_emd_oracle_" + std::to_string(getpid());
  const std::string in_path = base + ".in", out_path = base + ".out";
  {
    std::ofstream f(in_path, std::ios::binary);
    write_u32(f, static_cast<uint32_t>(problems.size()));
    for (const Problem& p : problems) {
      write_u32(f, p.n);
      write_u32(f, p.m);
      write_doubles(f, p.a);
      write_doubles(f, p.b);
      write_doubles(f, p.cost);
    }
    ASSERT_TRUE(f.good());
  }
  const std::string command = std::string(python) + " " + script + " " + in_path + " " + out_path;
  const int status = std::system(command.c_str());
  std::remove(in_path.c_str());
  if (WIFEXITED(status) && WEXITSTATUS(status) == 3) {
    std::remove(out_path.c_str());
    TM_SKIP_IF_MISSING("python3-pot (module ot) is not installed: POT oracle skipped");
  }
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command << " failed with status " << status;
  std::vector<double> expected(problems.size());
  {
    std::ifstream f(out_path, std::ios::binary);
    f.read(reinterpret_cast<char*>(expected.data()), static_cast<std::streamsize>(expected.size() * sizeof(double)));
    ASSERT_EQ(f.gcount(), static_cast<std::streamsize>(expected.size() * sizeof(double)));
  }
  std::remove(out_path.c_str());

  double worst = 0;
  for (size_t k = 0; k < problems.size(); ++k) {
    const Problem& p = problems[k];
    ASSERT_TRUE(std::isfinite(expected[k])) << "POT failed on problem " << k;
    const EmdResult r = solve(p);
    expect_feasible(p, r);
    if (HasFatalFailure()) FAIL() << "problem " << k << " (" << p.n << "x" << p.m << ")";
    // Relative to the distance; distances that cancel to ~0 (signed costs) are compared to the cost scale.
    const double scale = std::max(std::fabs(expected[k]), 1e-6 * max_abs(p.cost));
    const double error = std::fabs(r.distance - expected[k]) / scale;
    worst = std::max(worst, error);
    ASSERT_LE(error, 1e-9) << "problem " << k << " (" << p.n << "x" << p.m << ", kind " << k % 5 << "): ours "
                           << r.distance << " POT " << expected[k];
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", worst);
  RecordProperty("worst_relative_error", text);
}

TEST(Emd, emd_flow_is_a_feasible_transport_plan) {
  Rng rng(7);
  for (int k = 0; k < 500; ++k) {
    const Problem p = random_problem(rng, k % 5);
    expect_feasible(p, solve(p));
    if (HasFatalFailure()) FAIL() << "problem " << k;
  }
}

// In 1D with |x - y| cost the EMD is the L1 distance between the cumulative distributions.
TEST(Emd, emd_on_a_line_equals_area_between_cumulative_distributions) {
  Rng rng(11);
  for (int k = 0; k < 300; ++k) {
    const uint32_t n = static_cast<uint32_t>(uniform_int(rng, 1, 40)),
                   m = static_cast<uint32_t>(uniform_int(rng, 1, 40));
    const std::vector<double> x = random_points(rng, n, 1), y = random_points(rng, m, 1);
    const std::vector<double> a = random_masses(rng, n, 0.2), b = random_masses(rng, m, 0.2);
    const std::vector<double> cost = point_distances(x, y, 1, true);
    std::vector<std::pair<double, double>> events;  // position, signed mass
    for (uint32_t i = 0; i < n; ++i) events.push_back({x[i], a[i]});
    for (uint32_t j = 0; j < m; ++j) events.push_back({y[j], -b[j]});
    std::sort(events.begin(), events.end());
    double cdf = 0, area = 0;
    for (size_t e = 0; e + 1 < events.size(); ++e) {
      cdf += events[e].second;
      area += std::fabs(cdf) * (events[e + 1].first - events[e].first);
    }
    const double d = earth_movers_distance(a.data(), n, b.data(), m, cost.data()).distance;
    ASSERT_NEAR(d, area, 1e-12 + 1e-10 * area) << "problem " << k;
  }
}

TEST(Emd, emd_on_a_line_is_exact_for_rows_longer_than_a_pricing_segment) {
  // Rows of 90 to 300 arcs (the pricing works on row segments of at most 64) and the transposed shape, on
  // the 1-D closed form above; masses with zeros, so the compacted row length is not the input's.
  Rng rng(12);
  for (int k = 0; k < 40; ++k) {
    uint32_t n = static_cast<uint32_t>(uniform_int(rng, 2, 12)), m = static_cast<uint32_t>(uniform_int(rng, 90, 300));
    if (k % 2 == 1) std::swap(n, m);
    const std::vector<double> x = random_points(rng, n, 1), y = random_points(rng, m, 1);
    const std::vector<double> a = random_masses(rng, n, 0.2), b = random_masses(rng, m, 0.2);
    const std::vector<double> cost = point_distances(x, y, 1, true);
    std::vector<std::pair<double, double>> events;  // position, signed mass
    for (uint32_t i = 0; i < n; ++i) events.push_back({x[i], a[i]});
    for (uint32_t j = 0; j < m; ++j) events.push_back({y[j], -b[j]});
    std::sort(events.begin(), events.end());
    double cdf = 0, area = 0;
    for (size_t e = 0; e + 1 < events.size(); ++e) {
      cdf += events[e].second;
      area += std::fabs(cdf) * (events[e + 1].first - events[e].first);
    }
    const double d = earth_movers_distance(a.data(), n, b.data(), m, cost.data()).distance;
    ASSERT_NEAR(d, area, 1e-12 + 1e-10 * area) << "problem " << k << " (" << n << " x " << m << ")";
  }
}

// 1-D closed form (area between the cumulative distributions) for |x - y| cost.
double line_emd(const std::vector<double>& x, const std::vector<double>& a, const std::vector<double>& y,
                const std::vector<double>& b) {
  std::vector<std::pair<double, double>> events;  // position, signed mass
  for (size_t i = 0; i < x.size(); ++i) events.push_back({x[i], a[i]});
  for (size_t j = 0; j < y.size(); ++j) events.push_back({y[j], -b[j]});
  std::sort(events.begin(), events.end());
  double cdf = 0, area = 0;
  for (size_t e = 0; e + 1 < events.size(); ++e) {
    cdf += events[e].second;
    area += std::fabs(cdf) * (events[e + 1].first - events[e].first);
  }
  return area;
}

TEST(Emd, emd_is_exact_on_both_sides_of_the_greedy_row_set_limit) {
  // The initial basis tracks, per column, the set of rows holding their minimum there as a 64-bit word when
  // at most 64 rows have mass, and falls back to refreshing stale row minima lazily above that. Sizes 63 to
  // 66 (after dropping zero masses) in both orientations: the 1-D closed form, the transposed problem
  // (which takes the other path when only one side fits), a feasible flow, and degenerate ties.
  Rng rng(21);
  for (int k = 0; k < 64; ++k) {
    const uint32_t n = 63 + static_cast<uint32_t>(k % 4), m = static_cast<uint32_t>(uniform_int(rng, 2, 130));
    const bool zeros = k % 8 >= 4;  // pad with zero masses: the compacted row count is still n
    const uint32_t pad = zeros ? 5 : 0;
    Problem p;
    p.n = n + pad;
    p.m = m;
    std::vector<double> x = random_points(rng, p.n, 1), y = random_points(rng, m, 1);
    p.a = random_masses(rng, n, 0.0);
    for (uint32_t z = 0; z < pad; ++z) p.a.insert(p.a.begin() + uniform_int(rng, 0, static_cast<int>(p.a.size())), 0.0);
    p.b = random_masses(rng, m, 0.0);
    if (k % 3 == 0) {
      // Points on a coarse lattice: many equal costs and equal masses, so greedy and pivots tie.
      for (double& v : x) v = std::round(v * 4) / 4;
      for (double& v : y) v = std::round(v * 4) / 4;
      std::fill(p.a.begin(), p.a.end(), 0.0);
      for (uint32_t i = 0; i < p.n; i += (zeros ? 2 : 1)) p.a[i] = 1.0;
      double total = 0;
      for (double v : p.a) total += v;
      for (double& v : p.a) v /= total;
      std::fill(p.b.begin(), p.b.end(), 1.0 / m);
    }
    p.cost = point_distances(x, y, 1, true);
    const EmdResult r = solve(p);
    const double area = line_emd(x, p.a, y, p.b);
    ASSERT_NEAR(r.distance, area, 1e-12 + 1e-10 * area) << "problem " << k << " (" << p.n << " x " << m << ")";
    expect_feasible(p, r);
    std::vector<double> transposed(p.cost.size());
    for (uint32_t i = 0; i < p.n; ++i) {
      for (uint32_t j = 0; j < m; ++j) transposed[static_cast<size_t>(j) * p.n + i] = p.cost[i * m + j];
    }
    const double ba = earth_movers_distance(p.b.data(), m, p.a.data(), p.n, transposed.data()).distance;
    ASSERT_NEAR(ba, area, 1e-12 + 1e-10 * area) << "transposed problem " << k;
  }
}

TEST(Emd, emd_of_a_histogram_with_itself_is_zero) {
  Rng rng(3);
  for (int k = 0; k < 200; ++k) {
    const uint32_t n = static_cast<uint32_t>(uniform_int(rng, 1, 60));
    const int dim = uniform_int(rng, 1, 4);
    const std::vector<double> pts = random_points(rng, n, dim);
    const std::vector<double> cost = point_distances(pts, pts, dim, k % 2 == 1);
    const std::vector<double> a = random_masses(rng, n, 0.3);
    const EmdResult r = earth_movers_distance(a.data(), n, a.data(), n, cost.data());
    ASSERT_LE(std::fabs(r.distance), 1e-15) << "problem " << k;
  }
}

TEST(Emd, emd_is_symmetric_under_transposed_cost) {
  Rng rng(5);
  for (int k = 0; k < 300; ++k) {
    const Problem p = random_problem(rng, k % 5);
    std::vector<double> transposed(p.cost.size());
    for (uint32_t i = 0; i < p.n; ++i) {
      for (uint32_t j = 0; j < p.m; ++j) transposed[static_cast<size_t>(j) * p.n + i] = p.cost[i * p.m + j];
    }
    const double ab = earth_movers_distance(p.a.data(), p.n, p.b.data(), p.m, p.cost.data()).distance;
    const double ba = earth_movers_distance(p.b.data(), p.m, p.a.data(), p.n, transposed.data()).distance;
    ASSERT_NEAR(ab, ba, 1e-12 * max_abs(p.cost)) << "problem " << k;
  }
}

// Histograms over one shared point set with a metric ground distance: EMD is a metric. Every triple of a
// pool is checked (4 pools of 36 histograms: 4 * 36^3 = 186,624 ordered triples from 2,520 EMDs).
TEST(Emd, emd_satisfies_the_triangle_inequality) {
  Rng rng(13);
  EmdSolver solver;
  size_t triples = 0;
  for (int pool = 0; pool < 4; ++pool) {
    const uint32_t points = static_cast<uint32_t>(uniform_int(rng, 8, 30));
    const int dim = uniform_int(rng, 2, 4);
    const std::vector<double> pts = random_points(rng, points, dim);
    const std::vector<double> cost = point_distances(pts, pts, dim, pool % 2 == 1);
    const int count = 36;
    std::vector<std::vector<double>> h;
    for (int k = 0; k < count; ++k) h.push_back(random_masses(rng, points, k % 3 == 0 ? 0.5 : 0.0));
    std::vector<double> d(static_cast<size_t>(count) * count, 0.0);
    for (int x = 0; x < count; ++x) {
      for (int y = x + 1; y < count; ++y) {
        const double e = solver.solve(h[x].data(), points, h[y].data(), points, cost.data()).distance;
        d[x * count + y] = d[y * count + x] = e;
      }
    }
    for (int x = 0; x < count; ++x) {
      for (int y = 0; y < count; ++y) {
        for (int z = 0; z < count; ++z) {
          ASSERT_LE(d[x * count + z], d[x * count + y] + d[y * count + z] + 1e-12)
              << "pool " << pool << " triple " << x << " " << y << " " << z;
          ++triples;
        }
      }
    }
  }
  EXPECT_GE(triples, 10000u);
}

TEST(Emd, emd_of_single_bins_is_their_cost) {
  const double a = 1, b = 1, cost = 2.5;
  EmdOptions o;
  o.compute_flow = true;
  const EmdResult r = earth_movers_distance(&a, 1, &b, 1, &cost, o);
  EXPECT_EQ(r.distance, 2.5);
  ASSERT_EQ(r.flow.size(), 1u);
  EXPECT_EQ(r.flow[0].from, 0u);
  EXPECT_EQ(r.flow[0].to, 0u);
  EXPECT_EQ(r.flow[0].mass, 1.0);
}

TEST(Emd, emd_from_one_bin_is_the_mass_weighted_cost) {
  const std::vector<double> b = {0.1, 0.0, 0.6, 0.3};
  const std::vector<double> cost = {1.0, 7.0, 2.0, 4.0};
  const double one = 1;
  const double expected = 0.1 * 1.0 + 0.6 * 2.0 + 0.3 * 4.0;
  EXPECT_NEAR(earth_movers_distance(&one, 1, b.data(), 4, cost.data()).distance, expected, 1e-15);
  // m x 1: the same cost column.
  EXPECT_NEAR(earth_movers_distance(b.data(), 4, &one, 1, cost.data()).distance, expected, 1e-15);
  Problem p;
  p.n = 1;
  p.m = 4;
  p.a = {1.0};
  p.b = b;
  p.cost = cost;
  expect_feasible(p, solve(p));
}

TEST(Emd, emd_ignores_zero_mass_entries) {
  Rng rng(17);
  for (int k = 0; k < 100; ++k) {
    const Problem p = random_problem(rng, k % 5, 30);
    // Insert a zero-mass row and column with arbitrary costs at the front.
    Problem q;
    q.n = p.n + 1;
    q.m = p.m + 1;
    q.a = p.a;
    q.a.insert(q.a.begin(), 0.0);
    q.b = p.b;
    q.b.insert(q.b.begin(), 0.0);
    q.cost.assign(static_cast<size_t>(q.n) * q.m, -5.0);
    for (uint32_t i = 0; i < p.n; ++i) {
      for (uint32_t j = 0; j < p.m; ++j) q.cost[(i + 1) * q.m + j + 1] = p.cost[i * p.m + j];
    }
    const EmdResult rp = solve(p), rq = solve(q);
    ASSERT_EQ(rp.distance, rq.distance) << "problem " << k;
    expect_feasible(q, rq);
    for (const EmdFlow& f : rq.flow) ASSERT_TRUE(f.from > 0 && f.to > 0);
  }
}

TEST(Emd, emd_handles_degenerate_ties) {
  // Uniform masses, a permutation is optimal at cost 0 and many bases tie.
  const uint32_t n = 40;
  std::vector<double> a(n, 1.0 / n), cost(n * n);
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t j = 0; j < n; ++j) cost[i * n + j] = static_cast<double>((i + j) % n == 0 ? 0 : 1 + (i + j) % 2);
  }
  // Each row i has exactly one zero-cost column (n - i) % n: a permutation, optimum 0.
  EXPECT_EQ(earth_movers_distance(a.data(), n, a.data(), n, cost.data()).distance, 0.0);
  // All costs equal: every plan is optimal.
  std::fill(cost.begin(), cost.end(), 3.0);
  EXPECT_NEAR(earth_movers_distance(a.data(), n, a.data(), n, cost.data()).distance, 3.0, 1e-14);
}

TEST(Emd, emd_with_zero_cost_is_zero) {
  Rng rng(19);
  const std::vector<double> a = random_masses(rng, 25, 0.2), b = random_masses(rng, 33, 0.2);
  const std::vector<double> cost(25 * 33, 0.0);
  Problem p{a, b, cost, 25, 33};
  const EmdResult r = solve(p);
  EXPECT_EQ(r.distance, 0.0);
  expect_feasible(p, r);
}

TEST(Emd, emd_scales_linearly_with_cost_from_tiny_to_huge) {
  Rng rng(23);
  for (int k = 0; k < 200; ++k) {
    const Problem p = random_problem(rng, k % 5);
    const double base = solve(p, false).distance;
    for (const double scale : {1e-8, 1e8}) {
      Problem q = p;
      for (double& c : q.cost) c *= scale;
      const EmdResult r = solve(q);
      expect_feasible(q, r);
      const double tolerance = 1e-9 * std::max(std::fabs(base), 1e-6 * max_abs(p.cost)) * scale;
      ASSERT_NEAR(r.distance, base * scale, tolerance) << "problem " << k << " scale " << scale;
    }
  }
}

TEST(Emd, emd_accepts_totals_equal_within_tolerance) {
  const std::vector<double> a = {0.5, 0.5}, b = {0.25, 0.75 + 1e-12};
  const std::vector<double> cost = {0.0, 1.0, 1.0, 0.0};
  EXPECT_NEAR(earth_movers_distance(a.data(), 2, b.data(), 2, cost.data()).distance, 0.25, 1e-11);
}

void expect_invalid(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& cost) {
  try {
    earth_movers_distance(a.data(), static_cast<uint32_t>(a.size()), b.data(), static_cast<uint32_t>(b.size()),
                          cost.data());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument) << e.what();
  }
}

TEST(Emd, emd_rejects_invalid_input) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<double> half = {0.5, 0.5}, cost = {0, 1, 1, 0};
  expect_invalid({nan, 0.5}, half, cost);
  expect_invalid(half, {0.5, inf}, cost);
  expect_invalid({1.5, -0.5}, half, cost);
  expect_invalid(half, {0.5, 0.6}, cost);
  expect_invalid({0.0, 0.0}, half, cost);
  expect_invalid(half, half, {0, nan, 1, 0});
  expect_invalid(half, half, {0, 1, -inf, 0});
  expect_invalid({}, half, {});
  expect_invalid(half, {}, {});
  try {
    earth_movers_distance(half.data(), 2, nullptr, 2, cost.data());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
  }
}

TEST(Emd, emd_terminates_on_adversarial_degenerate_problem) {
  // Uniform masses with costs in {0, 1}: almost every pivot is degenerate and reduced costs tie.
  const uint32_t n = 60;
  std::vector<double> a(n, 1.0 / n), cost(n * n);
  Rng rng(29);
  for (double& c : cost) c = uniform(rng) < 0.9 ? 1.0 : 0.0;
  EmdSolver solver;
  EmdOptions o;
  o.compute_flow = true;
  const EmdResult r = solver.solve(a.data(), n, a.data(), n, cost.data(), o);
  Problem p{a, a, cost, n, n};
  expect_feasible(p, r);
  EXPECT_LT(r.iterations, 100000u);
  EXPECT_GE(r.distance, 0.0);
  EXPECT_LE(r.distance, 1.0);
}

TEST(Emd, emd_reports_internal_error_at_the_iteration_limit) {
  Rng rng(31);
  Problem p = random_problem(rng, 0);
  p.n = p.m = 30;
  p.a = random_masses(rng, 30, 0);
  p.b = random_masses(rng, 30, 0);
  p.cost = point_distances(random_points(rng, 30, 3), random_points(rng, 30, 3), 3, false);
  EmdOptions o;
  o.max_iterations = 3;
  try {
    earth_movers_distance(p.a.data(), p.n, p.b.data(), p.m, p.cost.data(), o);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInternal);
  }
}

TEST(Emd, emd_solver_reuse_is_deterministic) {
  Rng rng(37);
  std::vector<Problem> problems;
  for (int k = 0; k < 50; ++k) problems.push_back(random_problem(rng, k % 5));
  std::vector<EmdResult> first;
  for (const Problem& p : problems) first.push_back(solve(p));
  EmdSolver solver;
  EmdOptions with_flow;
  with_flow.compute_flow = true;
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t k = 0; k < problems.size(); ++k) {
      const Problem& p = problems[k];
      const EmdResult r = solver.solve(p.a.data(), p.n, p.b.data(), p.m, p.cost.data(), with_flow);
      ASSERT_EQ(r.distance, first[k].distance);  // bit-identical
      ASSERT_EQ(r.iterations, first[k].iterations);
      ASSERT_EQ(r.flow.size(), first[k].flow.size());
      for (size_t f = 0; f < r.flow.size(); ++f) ASSERT_EQ(r.flow[f].mass, first[k].flow[f].mass);
      // Without the flow the distance is the same bits.
      ASSERT_EQ(solver.solve(p.a.data(), p.n, p.b.data(), p.m, p.cost.data()).distance, first[k].distance);
    }
  }
}

TEST(Emd, state_free_pricing_takes_the_same_pivots_as_pricing_with_states) {
  // The block search prices without the arc states and falls back to the states only if a tree arc wins;
  // both rules must choose the same entering arcs, so the iterations and the flow are identical, on every
  // kind of problem (ties and non-metric costs included) and on signature-sized ones past a row segment.
  Rng rng(41);
  EmdSolver fast, with_states;
  EmdOptions f, s;
  f.compute_flow = s.compute_flow = true;
  s.price_with_states = true;
  for (int k = 0; k < 600; ++k) {
    const Problem p = random_problem(rng, k % 5, k < 500 ? 60 : 150);
    const EmdResult a = fast.solve(p.a.data(), p.n, p.b.data(), p.m, p.cost.data(), f);
    const EmdResult b = with_states.solve(p.a.data(), p.n, p.b.data(), p.m, p.cost.data(), s);
    ASSERT_EQ(a.iterations, b.iterations) << "problem " << k << " (" << p.n << " x " << p.m << ")";
    ASSERT_EQ(a.distance, b.distance) << "problem " << k;
    ASSERT_EQ(a.flow.size(), b.flow.size()) << "problem " << k;
    for (size_t e = 0; e < a.flow.size(); ++e) {
      ASSERT_EQ(a.flow[e].from, b.flow[e].from);
      ASSERT_EQ(a.flow[e].to, b.flow[e].to);
      ASSERT_EQ(a.flow[e].mass, b.flow[e].mass);
    }
    expect_feasible(p, b);
  }
}

TEST(Emd, centred_start_takes_fewer_pivots_to_the_same_optimum) {
  // The greedy start ranks arcs by cost less the row and column means. The optimum must not depend on the
  // start (any kind of problem, ties and negative costs included), and on signature-like problems (points
  // of R^3, Euclidean costs, 30 x 30, as bench_emd) the pivots must drop: measured 38 against 56.
  Rng rng(43);
  EmdSolver centred, raw;
  EmdOptions c, r;
  c.compute_flow = r.compute_flow = true;
  r.centred_start = false;
  for (int k = 0; k < 500; ++k) {
    const Problem p = random_problem(rng, k % 5, k < 400 ? 60 : 150);
    const EmdResult a = centred.solve(p.a.data(), p.n, p.b.data(), p.m, p.cost.data(), c);
    const EmdResult b = raw.solve(p.a.data(), p.n, p.b.data(), p.m, p.cost.data(), r);
    expect_feasible(p, a);
    ASSERT_NEAR(a.distance, b.distance, 1e-12 * (1 + max_abs(p.cost))) << "problem " << k;
  }
  uint64_t centred_pivots = 0, raw_pivots = 0;
  for (int k = 0; k < 200; ++k) {
    Problem p;
    p.n = p.m = 30;
    p.a = random_masses(rng, 30, 0.0);
    p.b = random_masses(rng, 30, 0.0);
    p.cost = point_distances(random_points(rng, 30, 3), random_points(rng, 30, 3), 3, false);
    const EmdResult a = centred.solve(p.a.data(), p.n, p.b.data(), p.m, p.cost.data(), c);
    const EmdResult b = raw.solve(p.a.data(), p.n, p.b.data(), p.m, p.cost.data(), r);
    ASSERT_NEAR(a.distance, b.distance, 1e-12) << "problem " << k;
    centred_pivots += a.iterations;
    raw_pivots += b.iterations;
  }
  EXPECT_LT(static_cast<double>(centred_pivots), 0.8 * static_cast<double>(raw_pivots))
      << centred_pivots / 200.0 << " pivots per problem centred, " << raw_pivots / 200.0 << " raw";
}

TEST(Emd, emd_is_exact_for_costs_near_the_largest_double) {
  // Centred costs could overflow (up to 3 max |cost|), and big-M is twice the largest cost: the solver must
  // stay exact, or refuse, up to the largest finite double.
  Rng rng(47);
  for (int k = 0; k < 100; ++k) {
    const Problem p = random_problem(rng, k % 5, 40);
    const double scale_of_one = max_abs(p.cost);
    if (scale_of_one == 0) continue;
    const double base = solve(p, false).distance / scale_of_one;
    for (const double top : {1e300, std::numeric_limits<double>::max() / 5, std::numeric_limits<double>::max() / 3,
                             std::numeric_limits<double>::max() * 0.9}) {
      Problem q = p;
      for (double& x : q.cost) x = x / scale_of_one * top;
      const EmdResult r = solve(q);
      expect_feasible(q, r);
      ASSERT_NEAR(r.distance / top, base, 1e-9) << "problem " << k << " largest cost " << top;
    }
  }
}

}  // namespace
}  // namespace topomatch
