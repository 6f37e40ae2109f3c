// Re-ranking (eval/rerank.h) on hand-made matrices whose answer is known: two well-separated
// clusters with one confusing cross-cluster pair, the query first, permutation equivariance, the
// degenerate settings that must give back the exact ranking, and option validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "eval/rerank.h"
#include "eval/retrieval_metrics.h"

namespace topomatch {
namespace {

constexpr size_t kCluster = 8;  // models per cluster; models 0..7 are A, 8..15 are B
constexpr size_t kN = 2 * kCluster;

// Within a cluster 1 + U[0, 0.5), across 3 + U[0, 0.5), symmetric; model 0 (A) and model 8 (B)
// at 0.5, nearer to each other than to anyone of their own cluster.
std::vector<double> confusing_pair_matrix(unsigned seed = 1) {
  std::vector<double> d(kN * kN, 0.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(0, 0.5);
  for (size_t i = 0; i < kN; ++i)
    for (size_t j = i + 1; j < kN; ++j)
      d[i * kN + j] = d[j * kN + i] = ((i < kCluster) == (j < kCluster) ? 1 : 3) + jitter(rng);
  d[0 * kN + kCluster] = d[kCluster * kN + 0] = 0.5;
  return d;
}

std::vector<std::string> cluster_labels() {
  std::vector<std::string> labels(kN, "A");
  std::fill(labels.begin() + kCluster, labels.end(), "B");
  return labels;
}

// Pairs (q, j) of the same cluster that q ranks after a model of the other cluster.
size_t misranked(const std::vector<double>& ranks) {
  size_t bad = 0;
  for (size_t q = 0; q < kN; ++q)
    for (size_t j = 0; j < kN; ++j)
      if (j != q && (q < kCluster) == (j < kCluster) && ranks[q * kN + j] > kCluster - 1) ++bad;
  return bad;
}

std::vector<double> random_matrix(size_t n, unsigned seed) {
  std::vector<double> d(n * n, 0.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.1, 2.0);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) d[i * n + j] = d[j * n + i] = u(rng) + (i % 3 == j % 3 ? 0 : 1);
  return d;
}

// The three methods at settings that see the clusters of confusing_pair_matrix (about a cluster).
std::vector<RerankOptions> methods() {
  RerankOptions rl, kr, df;
  rl.method = RerankMethod::kRlSim;
  rl.rl_sim.k = 8;
  kr.method = RerankMethod::kKReciprocal;
  kr.k_reciprocal.k1 = 7;
  kr.k_reciprocal.k2 = 1;
  df.method = RerankMethod::kDiffusion;
  df.diffusion.k = 7;
  df.diffusion.alpha = 0.9;
  return {rl, kr, df};
}

void expect_invalid(const std::vector<double>& d, const RerankOptions& o,
                    ErrorCode code = ErrorCode::kInvalidArgument) {
  try {
    rerank(d, o);
    ADD_FAILURE() << rerank_method_name(o.method) << ": no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << rerank_method_name(o.method) << ": " << e.what();
  }
}

TEST(Rerank, exact_ranking_gets_the_confusing_pair_wrong) {
  const std::vector<double> r = rerank(confusing_pair_matrix(), RerankOptions{});
  EXPECT_EQ(r[0 * kN + kCluster], 1);  // each of the pair is the other's first answer
  EXPECT_EQ(r[kCluster * kN + 0], 1);
  EXPECT_EQ(misranked(r), 2u);  // one same-cluster model pushed out of the first 7 in rows 0 and 8
}

TEST(Rerank, every_method_fixes_the_confusing_pair) {
  const std::vector<double> d = confusing_pair_matrix();
  const double exact_ft = evaluate_retrieval(d, cluster_labels()).ft;
  EXPECT_LT(exact_ft, 1.0);
  for (const RerankOptions& o : methods()) {
    const std::vector<double> r = rerank(d, o);
    EXPECT_EQ(misranked(r), 0u) << rerank_method_name(o.method);
    EXPECT_EQ(r[0 * kN + kCluster], kCluster) << rerank_method_name(o.method);  // first of the other cluster
    EXPECT_EQ(r[kCluster * kN + 0], kCluster) << rerank_method_name(o.method);
    EXPECT_DOUBLE_EQ(evaluate_retrieval(r, cluster_labels()).ft, 1.0) << rerank_method_name(o.method);
  }
}

TEST(Rerank, fixes_hold_for_other_jitters) {
  for (unsigned seed = 2; seed < 12; ++seed)
    for (const RerankOptions& o : methods())
      EXPECT_EQ(misranked(rerank(confusing_pair_matrix(seed), o)), 0u) << rerank_method_name(o.method) << " " << seed;
}

TEST(Rerank, query_stays_first_and_rows_are_permutations) {
  std::vector<double> d = random_matrix(30, 3);
  for (size_t q = 0; q < 30; ++q) d[q * 30 + q] = 5;  // the diagonal is ignored
  d[4 * 30 + 9] = d[9 * 30 + 4] = 0;                  // a duplicate: at distance 0 like the query itself
  std::vector<RerankOptions> all = methods();
  all.push_back(RerankOptions{});
  for (const RerankOptions& o : all) {
    const std::vector<double> r = rerank(d, o);
    ASSERT_EQ(r.size(), d.size());
    for (size_t q = 0; q < 30; ++q) {
      EXPECT_EQ(r[q * 30 + q], 0) << rerank_method_name(o.method) << " row " << q;
      std::vector<double> row(r.begin() + q * 30, r.begin() + (q + 1) * 30);
      std::sort(row.begin(), row.end());
      for (size_t p = 0; p < 30; ++p) ASSERT_EQ(row[p], double(p)) << rerank_method_name(o.method) << " row " << q;
    }
  }
}

TEST(Rerank, permuting_the_models_permutes_the_result) {
  const size_t n = 24;
  const std::vector<double> d = random_matrix(n, 5);
  std::vector<size_t> perm(n);
  std::iota(perm.begin(), perm.end(), size_t(0));
  std::shuffle(perm.begin(), perm.end(), std::mt19937(11));
  std::vector<double> dp(n * n);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) dp[i * n + j] = d[perm[i] * n + perm[j]];
  std::vector<RerankOptions> all = methods();
  all.push_back(RerankOptions{});
  all[2].diffusion.tolerance = 1e-12;  // solver noise far below the gaps between scores
  all.push_back(all[1]);
  all.back().k_reciprocal.lambda = 0;  // many exact Jaccard ties, decided by the original distance
  all.back().k_reciprocal.k2 = 3;
  for (const RerankOptions& o : all) {
    const std::vector<double> r = rerank(d, o), rp = rerank(dp, o);
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < n; ++j)
        ASSERT_EQ(rp[i * n + j], r[perm[i] * n + perm[j]]) << rerank_method_name(o.method) << " " << i << "," << j;
  }
}

TEST(Rerank, is_deterministic_and_breaks_ties_by_index) {
  const std::vector<double> d = random_matrix(20, 7);
  for (const RerankOptions& o : methods()) EXPECT_EQ(rerank(d, o), rerank(d, o)) << rerank_method_name(o.method);
  // All distances equal: the exact lists are in index order, and RL-Sim's scores, which then favour
  // the lower indices (their lists share more with everyone's), keep that order.
  const size_t n = 10;
  std::vector<double> flat(n * n, 1.0), expected(n * n);
  for (size_t q = 0; q < n; ++q)
    for (size_t j = 0; j < n; ++j) expected[q * n + j] = j == q ? 0 : double(j < q ? j + 1 : j);
  EXPECT_EQ(rerank(flat, RerankOptions{}), expected);
  RlSimOptions rl;
  rl.k = 4;
  EXPECT_EQ(rerank_rl_sim(flat, rl), expected);
}

TEST(Rerank, degenerate_settings_give_the_exact_ranking) {
  const std::vector<double> d = random_matrix(25, 9);
  const std::vector<double> exact = rerank(d, RerankOptions{});
  RlSimOptions rl;
  rl.list_length = 1;  // nothing after the query is re-sorted
  EXPECT_EQ(rerank_rl_sim(d, rl), exact);
  KReciprocalOptions kr;
  kr.k1 = 5;
  kr.lambda = 1;  // the original distance alone (rows scaled by their largest keep their order)
  EXPECT_EQ(rerank_k_reciprocal(d, kr), exact);
}

TEST(Rerank, rl_sim_scores_ranked_list_overlap) {
  // Lists (asymmetric distances): 0: 0 1 2 3; 1: 1 3 2 0; 2: 2 0 1 3; 3: 3 1 0 2. With k = 3,
  // k psi sums the overlaps of the first 1, 2, 3 entries. Row 0: with 1: 0 + 1 + 2 = 3, with 2:
  // 0 + 1 + 3 = 4, with 3: 0 + 1 + 2 = 3, so 2 moves ahead of 1 and 3 stays last (tie with 1, which
  // was ahead). Row 1: with 3: 0 + 2 + 2 = 4, with 2: 0 + 0 + 2 = 2, with 0: 0 + 1 + 2 = 3.
  const std::vector<double> d = {0, 1, 2, 3,  //
                                 3, 0, 2, 1,  //
                                 1, 2, 0, 3,  //
                                 2, 1, 3, 0};
  RlSimOptions o;
  o.k = 3;
  o.iterations = 1;
  const std::vector<double> r = rerank_rl_sim(d, o);
  EXPECT_EQ(std::vector<double>(r.begin(), r.begin() + 4), (std::vector<double>{0, 2, 1, 3}));      // 0 2 1 3
  EXPECT_EQ(std::vector<double>(r.begin() + 4, r.begin() + 8), (std::vector<double>{2, 0, 3, 1}));  // 1 3 0 2
}

TEST(Rerank, options_are_validated) {
  const std::vector<double> d = random_matrix(10, 1);
  RerankOptions o;
  o.method = RerankMethod::kRlSim;
  for (size_t k : {size_t(0), size_t(11)}) {
    o.rl_sim.k = k;
    expect_invalid(d, o);
  }
  o.rl_sim.k = 10;  // the whole list is allowed
  EXPECT_NO_THROW(rerank(d, o));
  o.rl_sim.iterations = 0;
  expect_invalid(d, o);

  o.method = RerankMethod::kKReciprocal;
  for (size_t k1 : {size_t(0), size_t(10)}) {
    o.k_reciprocal.k1 = k1;
    expect_invalid(d, o);
  }
  o.k_reciprocal.k1 = 9;
  for (size_t k2 : {size_t(0), size_t(11)}) {
    o.k_reciprocal.k2 = k2;
    expect_invalid(d, o);
  }
  o.k_reciprocal.k2 = 10;
  EXPECT_NO_THROW(rerank(d, o));
  for (double lambda : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    o.k_reciprocal.lambda = lambda;
    expect_invalid(d, o);
  }

  o.method = RerankMethod::kDiffusion;
  for (size_t k : {size_t(0), size_t(10)}) {
    o.diffusion.k = k;
    expect_invalid(d, o);
  }
  o.diffusion.k = 3;
  for (double alpha : {0.0, 1.0, -0.5, std::numeric_limits<double>::quiet_NaN()}) {
    o.diffusion.alpha = alpha;
    expect_invalid(d, o);
  }
  o.diffusion.alpha = 0.5;
  for (double tolerance : {0.0, 0.5}) {
    o.diffusion.tolerance = tolerance;
    expect_invalid(d, o);
  }
}

TEST(Rerank, options_are_checked_without_a_matrix) {
  RerankOptions o;
  EXPECT_NO_THROW(check_rerank_options(o, 1));
  o.method = RerankMethod::kRlSim;
  o.rl_sim.k = 20;
  EXPECT_NO_THROW(check_rerank_options(o, 20));
  EXPECT_THROW(check_rerank_options(o, 19), Error);
  o.method = RerankMethod::kKReciprocal;
  o.k_reciprocal.k1 = 20;
  EXPECT_THROW(check_rerank_options(o, 20), Error);
  EXPECT_NO_THROW(check_rerank_options(o, 21));
  o.method = RerankMethod::kDiffusion;
  o.diffusion.k = 5;
  EXPECT_THROW(check_rerank_options(o, 1), Error);
  EXPECT_NO_THROW(check_rerank_options(o, 6));
}

TEST(Rerank, matrices_are_validated) {
  RerankOptions o;
  for (RerankMethod m :
       {RerankMethod::kNone, RerankMethod::kRlSim, RerankMethod::kKReciprocal, RerankMethod::kDiffusion}) {
    o.method = m;
    o.rl_sim.k = o.k_reciprocal.k1 = o.diffusion.k = 2;
    o.k_reciprocal.k2 = 1;
    expect_invalid({}, o);
    expect_invalid(std::vector<double>(12, 1.0), o);  // not square
    std::vector<double> d = random_matrix(5, 2);
    d[1 * 5 + 3] = std::numeric_limits<double>::quiet_NaN();
    expect_invalid(d, o, ErrorCode::kNonFinite);
    d[1 * 5 + 3] = std::numeric_limits<double>::infinity();
    expect_invalid(d, o, ErrorCode::kNonFinite);
    d[1 * 5 + 3] = -1;
    expect_invalid(d, o);
    d[1 * 5 + 3] = 1;
    d[2 * 5 + 2] = std::numeric_limits<double>::quiet_NaN();  // the diagonal is not read
    EXPECT_NO_THROW(rerank(d, o)) << rerank_method_name(m);
  }
}

TEST(Rerank, method_names_round_trip) {
  for (RerankMethod m :
       {RerankMethod::kNone, RerankMethod::kRlSim, RerankMethod::kKReciprocal, RerankMethod::kDiffusion}) {
    RerankMethod back = RerankMethod::kNone;
    ASSERT_TRUE(parse_rerank_method(rerank_method_name(m), &back));
    EXPECT_EQ(back, m);
  }
  RerankMethod m = RerankMethod::kRlSim;
  EXPECT_FALSE(parse_rerank_method("rlsim", &m));
  EXPECT_EQ(m, RerankMethod::kRlSim);
}

}  // namespace
}  // namespace topomatch
