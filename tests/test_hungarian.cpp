// The project's Hungarian / assignment solver (match/hungarian.h): exact against brute force over
// all permutations for small sizes, against scipy.optimize.linear_sum_assignment (oracle script,
// skipped when scipy is missing) on larger ones, maximum-weight maximum-cardinality matching, and
// bad input.
#include "core/error.h"
#include "match/hungarian.h"

#include "support/missing.h"
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

namespace topomatch {
namespace {

// Minimal cost over every way to match the min(n, m) smaller side injectively into the other.
double brute_force(const std::vector<double>& c, uint32_t n, uint32_t m) {
  const bool rows_small = n <= m;
  const uint32_t small = rows_small ? n : m, big = rows_small ? m : n;
  std::vector<uint32_t> perm(big);
  std::iota(perm.begin(), perm.end(), 0u);
  double best = std::numeric_limits<double>::infinity();
  do {  // the first `small` entries of every permutation of the big side cover all injections
    double s = 0;
    for (uint32_t i = 0; i < small; ++i) s += rows_small ? c[i * m + perm[i]] : c[perm[i] * m + i];
    best = std::min(best, s);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

void expect_valid(const Assignment& a, const std::vector<double>& c, uint32_t n, uint32_t m) {
  ASSERT_EQ(a.row_to_col.size(), n);
  ASSERT_EQ(a.col_to_row.size(), m);
  uint32_t matched = 0;
  double sum = 0;
  for (uint32_t i = 0; i < n; ++i) {
    if (a.row_to_col[i] == UINT32_MAX) continue;
    ASSERT_LT(a.row_to_col[i], m);
    EXPECT_EQ(a.col_to_row[a.row_to_col[i]], i);
    sum += c[i * m + a.row_to_col[i]];
    ++matched;
  }
  uint32_t cols_matched = 0;
  for (uint32_t j = 0; j < m; ++j) cols_matched += a.col_to_row[j] != UINT32_MAX;
  EXPECT_EQ(matched, std::min(n, m));
  EXPECT_EQ(cols_matched, std::min(n, m));
  EXPECT_NEAR(sum, a.cost, 1e-12 * (1 + std::abs(sum)));
}

TEST(Hungarian, known_three_by_three_optimum) {
  // Rows 0, 1, 2 to columns 1, 0, 2: 1 + 2 + 2 = 5 (every other permutation costs more).
  const std::vector<double> c = {4, 1, 3, 2, 0, 5, 3, 2, 2};
  const Assignment a = solve_assignment(c.data(), 3, 3);
  expect_valid(a, c, 3, 3);
  EXPECT_DOUBLE_EQ(a.cost, 5.0);
  EXPECT_EQ(a.row_to_col, (std::vector<uint32_t>{1, 0, 2}));
}

TEST(Hungarian, matches_brute_force_on_every_small_shape) {
  std::mt19937_64 rng(11);
  size_t problems = 0;
  for (uint32_t n = 1; n <= 6; ++n)
    for (uint32_t m = 1; m <= 6; ++m)
      for (int trial = 0; trial < 25; ++trial, ++problems) {
        std::vector<double> c(n * m);
        // Half the trials with small integers (many ties), half continuous, some negative.
        for (double& x : c)
          x = trial % 2 ? static_cast<double>(rng() % 4) : static_cast<double>(rng() % 100000) / 1000.0 - 20.0;
        const Assignment a = solve_assignment(c.data(), n, m);
        expect_valid(a, c, n, m);
        EXPECT_NEAR(a.cost, brute_force(c, n, m), 1e-9) << n << "x" << m << " trial " << trial;
      }
  EXPECT_EQ(problems, 900u);
}

TEST(Hungarian, max_weight_matching_maximises_over_maximum_cardinality) {
  std::mt19937_64 rng(3);
  for (uint32_t n = 1; n <= 5; ++n)
    for (uint32_t m = 1; m <= 7; ++m) {
      std::vector<double> w(n * m), neg(n * m);
      for (size_t i = 0; i < w.size(); ++i) {
        w[i] = static_cast<double>(rng() % 1000) / 1000.0;
        neg[i] = -w[i];
      }
      const Assignment a = max_weight_matching(w.data(), n, m);
      uint32_t matched = 0;
      for (uint32_t i = 0; i < n; ++i) matched += a.row_to_col[i] != UINT32_MAX;
      EXPECT_EQ(matched, std::min(n, m));
      EXPECT_NEAR(a.cost, -brute_force(neg, n, m), 1e-12);
    }
}

TEST(Hungarian, empty_sides_match_nothing) {
  const Assignment a = solve_assignment(nullptr, 0, 5);
  EXPECT_EQ(a.cost, 0.0);
  EXPECT_TRUE(a.row_to_col.empty());
  EXPECT_EQ(a.col_to_row, std::vector<uint32_t>(5, UINT32_MAX));
}

TEST(Hungarian, rejects_bad_input) {
  std::vector<double> c = {1, 2, 3, std::numeric_limits<double>::quiet_NaN()};
  try {
    solve_assignment(c.data(), 2, 2);
    FAIL() << "NaN accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos);
  }
  c[3] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(max_weight_matching(c.data(), 2, 2), Error);
  EXPECT_THROW(solve_assignment(nullptr, 2, 2), Error);
  EXPECT_THROW(solve_assignment(c.data(), kMaxAssignmentSide + 1, 0), Error);
}

std::string oracle_script() {
  const std::string here = __FILE__;
  return here.substr(0, here.find_last_of('/') + 1) + "oracle/linear_sum_assignment.py";
}

TEST(Hungarian, agrees_with_scipy_linear_sum_assignment) {
  if (access("/usr/bin/python3", X_OK) != 0) TM_SKIP_IF_MISSING("/usr/bin/python3 not found: scipy oracle skipped");
  std::mt19937_64 rng(29);
  const std::string base = ::testing::TempDir() + "topomatch_lsap_" + std::to_string(getpid());
  const std::string in = base + ".in", out = base + ".out";
  std::vector<double> ours;
  {
    std::ofstream f(in, std::ios::binary);
    const uint32_t count = 200;
    f.write(reinterpret_cast<const char*>(&count), 4);
    for (uint32_t p = 0; p < count; ++p) {
      const uint32_t n = 1 + static_cast<uint32_t>(rng() % 60), m = 1 + static_cast<uint32_t>(rng() % 80);
      std::vector<double> c(n * m);
      for (double& x : c) x = p % 3 == 0 ? static_cast<double>(rng() % 5) : static_cast<double>(rng() % 1000000) / 1e4;
      f.write(reinterpret_cast<const char*>(&n), 4);
      f.write(reinterpret_cast<const char*>(&m), 4);
      f.write(reinterpret_cast<const char*>(c.data()), static_cast<std::streamsize>(8 * c.size()));
      const Assignment a = solve_assignment(c.data(), n, m);
      expect_valid(a, c, n, m);
      ours.push_back(a.cost);
    }
  }
  const int rc = std::system(("/usr/bin/python3 " + oracle_script() + " " + in + " " + out + " 2>/dev/null").c_str());
  std::remove(in.c_str());
  if (rc != 0) TM_SKIP_IF_MISSING("scipy oracle unavailable (python3-scipy); exit " << rc);
  std::ifstream r(out, std::ios::binary);
  for (size_t i = 0; i < ours.size(); ++i) {
    double theirs = 0;
    r.read(reinterpret_cast<char*>(&theirs), 8);
    ASSERT_TRUE(r) << "oracle output too short";
    EXPECT_NEAR(ours[i], theirs, 1e-9 * (1 + std::abs(theirs))) << "problem " << i;
  }
  std::remove(out.c_str());
}

}  // namespace
}  // namespace topomatch
