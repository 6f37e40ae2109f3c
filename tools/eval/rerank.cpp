#include "eval/rerank.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include "core/error.h"

namespace topomatch {

namespace {

// n of an n x n matrix, after checking the entries off the diagonal.
size_t checked_size(const std::vector<double>& d) {
  const size_t n = static_cast<size_t>(std::llround(std::sqrt(static_cast<double>(d.size()))));
  if (d.empty() || n * n != d.size())
    fail(ErrorCode::kInvalidArgument,
         "re-ranking needs a non-empty n x n matrix, not " + std::to_string(d.size()) + " entries");
  for (size_t q = 0; q < n; ++q)
    for (size_t j = 0; j < n; ++j) {
      if (j == q) continue;
      const double x = d[q * n + j];
      if (!std::isfinite(x)) fail(ErrorCode::kNonFinite, "re-ranking: a distance is not finite");
      if (x < 0) fail(ErrorCode::kInvalidArgument, "re-ranking: a distance is negative");
    }
  return n;
}

void check_range(size_t value, size_t lo, size_t hi, const char* name) {
  if (value < lo || value > hi)
    fail(ErrorCode::kInvalidArgument, std::string(name) + " = " + std::to_string(value) + " is outside " +
                                          std::to_string(lo) + " .. " + std::to_string(hi));
}

// Each row's list: q first, then the others by ascending (score[q n + j], tie[q n + j], j); tie
// may be null (then by score, then j).
std::vector<uint32_t> sorted_lists(const std::vector<double>& score, const std::vector<double>* tie, size_t n) {
  std::vector<uint32_t> lists(n * n);
  for (size_t q = 0; q < n; ++q) {
    uint32_t* row = &lists[q * n];
    row[0] = static_cast<uint32_t>(q);
    for (size_t j = 0, p = 1; j < n; ++j)
      if (j != q) row[p++] = static_cast<uint32_t>(j);
    const double* s = &score[q * n];
    const double* t = tie ? &(*tie)[q * n] : nullptr;
    std::sort(row + 1, row + n, [s, t](uint32_t a, uint32_t b) {
      if (s[a] != s[b]) return s[a] < s[b];
      if (t && t[a] != t[b]) return t[a] < t[b];
      return a < b;
    });
  }
  return lists;
}

// Each query's ranked list by the original distance, q first.
std::vector<uint32_t> ranked_lists(const std::vector<double>& key, size_t n) {
  return sorted_lists(key, nullptr, n);
}

// The rank matrix of a set of lists: out[q n + lists[q n + p]] = p.
std::vector<double> positions(const std::vector<uint32_t>& lists, size_t n) {
  std::vector<double> out(n * n);
  for (size_t q = 0; q < n; ++q)
    for (size_t p = 0; p < n; ++p) out[q * n + lists[q * n + p]] = static_cast<double>(p);
  return out;
}

// The rank matrix ordering row q by ascending (score[q n + j], tie[q n + j], j), q first.
std::vector<double> ranks_by(const std::vector<double>& score, const std::vector<double>& tie, size_t n) {
  return positions(sorted_lists(score, &tie, n), n);
}

void check(const RlSimOptions& o, size_t n) {
  check_range(o.k, 1, n, "rl-sim k");
  check_range(o.iterations, 1, 1000, "rl-sim iterations");
}

void check(const KReciprocalOptions& o, size_t n) {
  if (n < 2) fail(ErrorCode::kInvalidArgument, "k-reciprocal re-ranking needs at least two models");
  check_range(o.k1, 1, n - 1, "k-reciprocal k1");
  check_range(o.k2, 1, n, "k-reciprocal k2");
  if (!(o.lambda >= 0 && o.lambda <= 1)) fail(ErrorCode::kInvalidArgument, "k-reciprocal lambda must be in 0 .. 1");
}

void check(const DiffusionOptions& o, size_t n) {
  if (n < 2) fail(ErrorCode::kInvalidArgument, "diffusion re-ranking needs at least two models");
  check_range(o.k, 1, n - 1, "diffusion k");
  if (!(o.alpha > 0 && o.alpha < 1)) fail(ErrorCode::kInvalidArgument, "diffusion alpha must be in (0, 1)");
  if (!(o.tolerance > 0 && o.tolerance <= 0.1))
    fail(ErrorCode::kInvalidArgument, "diffusion tolerance must be in (0, 0.1]");
}

}  // namespace

std::vector<double> rerank_rl_sim(const std::vector<double>& distances, const RlSimOptions& options) {
  const size_t n = checked_size(distances);
  check(options, n);
  const size_t length = options.list_length == 0 ? n : std::min(options.list_length, n);

  std::vector<uint32_t> lists = ranked_lists(distances, n), next(n * n);
  // Membership stamps: x is in the current prefix of list a (b) iff in_a[x] (in_b[x]) == stamp.
  std::vector<uint64_t> in_a(n, 0), in_b(n, 0);
  uint64_t stamp = 0;
  std::vector<std::pair<size_t, size_t>> scored;  // (psi x k, previous position)
  for (size_t t = 0; t < options.iterations; ++t) {
    const size_t k = std::min(options.k + t, n);
    next = lists;
    for (size_t q = 0; q < n; ++q) {
      const uint32_t* a = &lists[q * n];
      scored.clear();
      for (size_t p = 1; p < length; ++p) {
        const uint32_t* b = &lists[size_t(a[p]) * n];
        ++stamp;
        size_t common = 0, sum = 0;  // |a[0..d) intersect b[0..d)| and its sum over d = 1..k
        for (size_t d = 0; d < k; ++d) {
          in_a[a[d]] = stamp;
          if (in_b[a[d]] == stamp) ++common;
          in_b[b[d]] = stamp;
          if (in_a[b[d]] == stamp) ++common;
          sum += common;
        }
        scored.emplace_back(sum, p);
      }
      std::sort(scored.begin(), scored.end(), [](const auto& x, const auto& y) {
        return x.first > y.first || (x.first == y.first && x.second < y.second);
      });
      for (size_t r = 0; r < scored.size(); ++r) next[q * n + 1 + r] = a[scored[r].second];
    }
    lists.swap(next);
  }
  return positions(lists, n);
}

std::vector<double> rerank_k_reciprocal(const std::vector<double>& distances, const KReciprocalOptions& options) {
  const size_t n = checked_size(distances);
  check(options, n);

  // d~: each row divided by its largest entry (the diagonal taken as 0).
  std::vector<double> dn(n * n, 0.0);
  for (size_t q = 0; q < n; ++q) {
    double top = 0;
    for (size_t j = 0; j < n; ++j)
      if (j != q) top = std::max(top, distances[q * n + j]);
    for (size_t j = 0; j < n; ++j)
      if (j != q && top > 0) dn[q * n + j] = distances[q * n + j] / top;
  }
  const std::vector<uint32_t> lists = ranked_lists(distances, n);
  std::vector<uint32_t> pos(n * n);  // pos[q n + j]: position of j in q's list
  for (size_t q = 0; q < n; ++q)
    for (size_t p = 0; p < n; ++p) pos[q * n + lists[q * n + p]] = static_cast<uint32_t>(p);
  // R(q, k): the first k + 1 of q's list that have q among their first k + 1; in list order.
  auto reciprocal = [&](size_t q, size_t k, std::vector<uint32_t>& out) {
    out.clear();
    for (size_t p = 0; p <= k; ++p) {
      const uint32_t g = lists[q * n + p];
      if (pos[size_t(g) * n + q] <= k) out.push_back(g);
    }
  };

  // V (dense, row q = V_q) on the expanded sets R*(q).
  const size_t half = (options.k1 + 1) / 2;
  std::vector<double> v(n * n, 0.0);
  std::vector<uint32_t> r, c;
  std::vector<uint64_t> in_r(n, 0), in_star(n, 0);
  uint64_t stamp = 0;
  std::vector<uint32_t> star;
  for (size_t q = 0; q < n; ++q) {
    ++stamp;
    reciprocal(q, options.k1, r);
    star.clear();
    for (uint32_t g : r) {
      in_r[g] = in_star[g] = stamp;
      star.push_back(g);
    }
    for (uint32_t g : r) {
      reciprocal(g, half, c);
      size_t shared = 0;
      for (uint32_t x : c) shared += in_r[x] == stamp;
      if (3 * shared < 2 * c.size()) continue;
      for (uint32_t x : c)
        if (in_star[x] != stamp) {
          in_star[x] = stamp;
          star.push_back(x);
        }
    }
    double total = 0;
    for (uint32_t g : star) total += v[q * n + g] = std::exp(-dn[q * n + g]);
    for (uint32_t g : star) v[q * n + g] /= total;
  }
  // Local query expansion: V_q <- mean of V_g over the first k2 of q's list.
  std::vector<double> vq(n * n, 0.0);
  for (size_t q = 0; q < n; ++q) {
    double* out = &vq[q * n];
    for (size_t p = 0; p < options.k2; ++p) {
      const double* in = &v[size_t(lists[q * n + p]) * n];
      for (size_t i = 0; i < n; ++i) out[i] += in[i];
    }
    for (size_t i = 0; i < n; ++i) out[i] /= static_cast<double>(options.k2);
  }
  // Jaccard sums through an inverted index: support[i] = the (g, V_g[i]) with V_g[i] > 0.
  std::vector<std::vector<std::pair<uint32_t, double>>> support(n);
  for (size_t g = 0; g < n; ++g)
    for (size_t i = 0; i < n; ++i)
      if (vq[g * n + i] > 0) support[i].emplace_back(static_cast<uint32_t>(g), vq[g * n + i]);
  std::vector<double> score(n * n), min_sum(n);
  for (size_t q = 0; q < n; ++q) {
    std::fill(min_sum.begin(), min_sum.end(), 0.0);
    for (size_t i = 0; i < n; ++i) {
      const double x = vq[q * n + i];
      if (x <= 0) continue;
      for (const auto& [g, y] : support[i]) min_sum[g] += std::min(x, y);
    }
    for (size_t g = 0; g < n; ++g) {
      // Both vectors sum to 1, so sum max = 2 - sum min.
      const double jaccard = 1 - min_sum[g] / (2 - min_sum[g]);
      // To 2^-40: sums equal but for their order tie, and the original distance decides them.
      score[q * n + g] = std::nearbyint(((1 - options.lambda) * jaccard + options.lambda * dn[q * n + g]) * 0x1p40);
    }
  }
  return ranks_by(score, distances, n);
}

std::vector<double> rerank_diffusion(const std::vector<double>& distances, const DiffusionOptions& options) {
  const size_t n = checked_size(distances);
  check(options, n);

  std::vector<double> ds(n * n, 0.0);
  for (size_t q = 0; q < n; ++q)
    for (size_t j = 0; j < n; ++j)
      if (j != q) ds[q * n + j] = 0.5 * (distances[q * n + j] + distances[j * n + q]);
  const std::vector<uint32_t> lists = ranked_lists(ds, n);
  std::vector<double> sigma(n);
  double smallest = std::numeric_limits<double>::infinity();
  for (size_t q = 0; q < n; ++q) {
    sigma[q] = ds[q * n + lists[q * n + options.k]];
    if (sigma[q] > 0) smallest = std::min(smallest, sigma[q]);
  }
  for (double& s : sigma)
    if (!(s > 0)) s = std::isfinite(smallest) ? smallest : 1.0;

  // The k-NN graph, symmetrised (an edge where either end lists the other).
  std::vector<std::vector<uint32_t>> adjacent(n);
  for (size_t q = 0; q < n; ++q)
    for (size_t p = 1; p <= options.k; ++p) {
      const uint32_t j = lists[q * n + p];
      adjacent[q].push_back(j);
      adjacent[j].push_back(static_cast<uint32_t>(q));
    }
  std::vector<double> degree(n, 0.0);
  std::vector<std::vector<std::pair<uint32_t, double>>> weights(n);
  for (size_t q = 0; q < n; ++q) {
    std::vector<uint32_t>& a = adjacent[q];
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    for (uint32_t j : a) {
      const double x = ds[q * n + j];
      const double w = std::exp(-x * x / (sigma[q] * sigma[j]));
      weights[q].emplace_back(j, w);
      degree[q] += w;
    }
  }
  // A = I - alpha D^-1/2 W D^-1/2 (a node whose weights all underflowed keeps only its diagonal).
  std::vector<Eigen::Triplet<double>> triplets;
  for (size_t q = 0; q < n; ++q) {
    triplets.emplace_back(int(q), int(q), 1.0);
    for (const auto& [j, w] : weights[q])
      if (degree[q] > 0 && degree[j] > 0)
        triplets.emplace_back(int(q), int(j), -options.alpha * w / std::sqrt(degree[q] * degree[j]));
  }
  const int size = static_cast<int>(n);
  Eigen::SparseMatrix<double> a(size, size);
  a.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(options.tolerance);
  cg.setMaxIterations(std::max(1000, 2 * size));
  cg.compute(a);
  // Row q ranks by -F[:, q] (F is symmetric up to the solver's tolerance).
  std::vector<double> score(n * n);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(size), f;
  for (size_t q = 0; q < n; ++q) {
    e[int(q)] = 1;
    f = cg.solve(e);
    e[int(q)] = 0;
    for (size_t j = 0; j < n; ++j) score[q * n + j] = -f[int(j)];
  }
  return ranks_by(score, distances, n);
}

std::vector<double> rerank(const std::vector<double>& distances, const RerankOptions& options) {
  switch (options.method) {
    case RerankMethod::kNone: {
      const size_t n = checked_size(distances);
      return positions(ranked_lists(distances, n), n);
    }
    case RerankMethod::kRlSim:
      return rerank_rl_sim(distances, options.rl_sim);
    case RerankMethod::kKReciprocal:
      return rerank_k_reciprocal(distances, options.k_reciprocal);
    case RerankMethod::kDiffusion:
      return rerank_diffusion(distances, options.diffusion);
  }
  fail(ErrorCode::kInvalidArgument, "unknown re-ranking method");
}

void check_rerank_options(const RerankOptions& options, size_t n) {
  switch (options.method) {
    case RerankMethod::kNone:
      return;
    case RerankMethod::kRlSim:
      return check(options.rl_sim, n);
    case RerankMethod::kKReciprocal:
      return check(options.k_reciprocal, n);
    case RerankMethod::kDiffusion:
      return check(options.diffusion, n);
  }
  fail(ErrorCode::kInvalidArgument, "unknown re-ranking method");
}

const char* rerank_method_name(RerankMethod method) {
  switch (method) {
    case RerankMethod::kNone:
      return "none";
    case RerankMethod::kRlSim:
      return "rl-sim";
    case RerankMethod::kKReciprocal:
      return "k-reciprocal";
    case RerankMethod::kDiffusion:
      return "diffusion";
  }
  return "unknown";
}

bool parse_rerank_method(const std::string& name, RerankMethod* method) {
  for (RerankMethod m :
       {RerankMethod::kNone, RerankMethod::kRlSim, RerankMethod::kKReciprocal, RerankMethod::kDiffusion})
    if (name == rerank_method_name(m)) {
      *method = m;
      return true;
    }
  return false;
}

}  // namespace topomatch
