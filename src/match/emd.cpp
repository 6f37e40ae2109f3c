// Primal network simplex for the transportation problem behind the EMD. Supply node i carries a[i],
// demand node n + j carries -b[j], and real arc i -> n + j costs cost[i][j] and is uncapacitated. As in
// LEMON's NetworkSimplex the spanning tree hangs from an artificial root (up arcs of cost 0, down arcs of
// cost M > max |cost|), the entering arc comes from block search and the leaving arc is the first blocking
// arc on the source side, the last on the target side, which keeps the tree strongly feasible and rules
// out cycling on the many degenerate pivots of a transportation basis. Unlike LEMON the start is a
// greedy basis: the matrix-minimum rule on the costs less their row and column means (on the bench's
// 30 x 30 problems 38 pivots follow it, 56 the rule on raw costs). The hot loops (pricing,
// row minima) are SSE2-vectorised with a scalar fallback and no integer division is left on the pivot path;
// arcs are addressed by (row, column) where it matters.
#include "match/emd.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace topomatch {
namespace {

constexpr int kUp = 1;     // tree arc points from the node to its parent
constexpr int kDown = -1;  // tree arc points from the parent to the node

// Mass totals must agree to this relative tolerance (the signatures are normalised to 1).
constexpr double kMassTolerance = 1e-9;
// An arc enters when its reduced cost is below -kReducedCostTolerance * (cost scale): a few hundred
// ulps of the potentials, whose magnitude is bounded by a small multiple of big-M.
constexpr double kReducedCostTolerance = 1e-13;
// Arc indices are int; n * m plus the artificial arcs must fit.
constexpr uint64_t kMaxArcs = static_cast<uint64_t>(std::numeric_limits<int>::max()) / 2;

void validate_masses(const double* w, uint32_t count, const char* name, double* total) {
  double sum = 0;
  for (uint32_t i = 0; i < count; ++i) {
    // !(w >= 0) also rejects NaN.
    if (!(w[i] >= 0) || !std::isfinite(w[i])) {
      fail(ErrorCode::kInvalidArgument,
           std::string("emd: mass ") + name + "[" + std::to_string(i) + "] is negative or not finite");
    }
    sum += w[i];
  }
  if (!std::isfinite(sum)) fail(ErrorCode::kInvalidArgument, std::string("emd: total mass of ") + name + " overflows");
  *total = sum;
}

// Index of the lowest set bit of a non-zero word.
inline int lowest_bit(uint64_t mask) {
#if defined(__GNUC__) || defined(__clang__)
  return __builtin_ctzll(mask);
#else
  int k = 0;
  while ((mask & 1) == 0) {
    mask >>= 1;
    ++k;
  }
  return k;
#endif
}

// First k < len with x[k] + add[k] == target (add == nullptr: x[k] == target), which must exist. The
// equality bits of up to 64 entries are gathered into one word before anything branches on them: the
// position of a minimum is random, and an exit test per pair costs a branch miss nearly every call.
inline int first_equal(const double* x, const double* add, int len, double target) {
  for (int base = 0;; base += 64) {
    const int end = std::min(len, base + 64);
    uint64_t mask = 0;
    int k = base;
#if defined(__SSE2__)
    // Four entries a step: the low halves of the two comparisons' lanes, gathered by one shuffle, give
    // four mask bits in one movemask.
    const __m128d vt = _mm_set1_pd(target);
    const auto bits4 = [&vt](__m128d v0, __m128d v1) {
      return static_cast<uint64_t>(_mm_movemask_ps(_mm_shuffle_ps(
          _mm_castpd_ps(_mm_cmpeq_pd(v0, vt)), _mm_castpd_ps(_mm_cmpeq_pd(v1, vt)), _MM_SHUFFLE(2, 0, 2, 0))));
    };
    if (add != nullptr) {
      for (; k + 4 <= end; k += 4) {
        const __m128d v0 = _mm_add_pd(_mm_loadu_pd(x + k), _mm_loadu_pd(add + k));
        const __m128d v1 = _mm_add_pd(_mm_loadu_pd(x + k + 2), _mm_loadu_pd(add + k + 2));
        mask |= bits4(v0, v1) << (k - base);
      }
      if (k + 2 <= end) {
        const __m128d v = _mm_add_pd(_mm_loadu_pd(x + k), _mm_loadu_pd(add + k));
        mask |= static_cast<uint64_t>(_mm_movemask_pd(_mm_cmpeq_pd(v, vt))) << (k - base);
        k += 2;
      }
    } else {
      for (; k + 4 <= end; k += 4) mask |= bits4(_mm_loadu_pd(x + k), _mm_loadu_pd(x + k + 2)) << (k - base);
      if (k + 2 <= end) {
        mask |= static_cast<uint64_t>(_mm_movemask_pd(_mm_cmpeq_pd(_mm_loadu_pd(x + k), vt))) << (k - base);
        k += 2;
      }
    }
#endif
    for (; k < end; ++k) {
      const double v = add != nullptr ? x[k] + add[k] : x[k];
      mask |= static_cast<uint64_t>(v == target) << (k - base);
    }
    if (mask != 0 || end == len) return mask != 0 ? base + lowest_bit(mask) : len - 1;
  }
}

// Position of the first minimum of x[k] + add[k] over k < len (len >= 1), its value in *value: the minimum
// vectorised, then its first position. Used on the greedy start's row minima (add: +inf on dead columns).
inline int first_min_sum(const double* x, const double* add, int len, double* value) {
  int k = 0;
  double best = std::numeric_limits<double>::infinity();
#if defined(__SSE2__)
  __m128d m0 = _mm_set1_pd(best), m1 = m0;
  for (; k + 4 <= len; k += 4) {
    m0 = _mm_min_pd(m0, _mm_add_pd(_mm_loadu_pd(x + k), _mm_loadu_pd(add + k)));
    m1 = _mm_min_pd(m1, _mm_add_pd(_mm_loadu_pd(x + k + 2), _mm_loadu_pd(add + k + 2)));
  }
  m0 = _mm_min_pd(m0, m1);
  m0 = _mm_min_sd(m0, _mm_unpackhi_pd(m0, m0));
  best = _mm_cvtsd_f64(m0);
#endif
  for (; k < len; ++k) best = std::min(best, x[k] + add[k]);
  *value = best;
  return first_equal(x, add, len, best);
}

// Position of the first minimum of x[k] over k < len (len >= 1): the minimum vectorised, then its position.
inline int first_min(const double* x, int len) {
  int k = 0;
  double best = std::numeric_limits<double>::infinity();
#if defined(__SSE2__)
  __m128d m0 = _mm_set1_pd(best), m1 = m0;
  for (; k + 4 <= len; k += 4) {
    m0 = _mm_min_pd(m0, _mm_loadu_pd(x + k));
    m1 = _mm_min_pd(m1, _mm_loadu_pd(x + k + 2));
  }
  m0 = _mm_min_pd(m0, m1);
  m0 = _mm_min_sd(m0, _mm_unpackhi_pd(m0, m0));
  best = _mm_cvtsd_f64(m0);
#endif
  for (; k < len; ++k) best = std::min(best, x[k]);
  return first_equal(x, nullptr, len, best);
}

// True when every x[k] is finite: x - x is 0 for a finite x and NaN otherwise, summed vectorised.
inline bool all_finite(const double* x, uint64_t count) {
  uint64_t k = 0;
  double rest = 0;
#if defined(__SSE2__)
  __m128d acc0 = _mm_setzero_pd(), acc1 = acc0;
  for (; k + 4 <= count; k += 4) {
    const __m128d x0 = _mm_loadu_pd(x + k), x1 = _mm_loadu_pd(x + k + 2);
    acc0 = _mm_add_pd(acc0, _mm_sub_pd(x0, x0));
    acc1 = _mm_add_pd(acc1, _mm_sub_pd(x1, x1));
  }
  acc0 = _mm_add_pd(acc0, acc1);
  rest = _mm_cvtsd_f64(_mm_add_sd(acc0, _mm_unpackhi_pd(acc0, acc0)));
#endif
  for (; k < count; ++k) rest += x[k] - x[k];
  return rest == 0;
}

// Largest |x[k]| of finite values, vectorised (the sign bit masked off).
inline double max_abs(const double* x, size_t count) {
  size_t k = 0;
  double best = 0;
#if defined(__SSE2__)
  const __m128d magnitude = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  __m128d m0 = _mm_setzero_pd(), m1 = m0;
  for (; k + 4 <= count; k += 4) {
    m0 = _mm_max_pd(m0, _mm_and_pd(_mm_loadu_pd(x + k), magnitude));
    m1 = _mm_max_pd(m1, _mm_and_pd(_mm_loadu_pd(x + k + 2), magnitude));
  }
  m0 = _mm_max_pd(m0, m1);
  best = _mm_cvtsd_f64(_mm_max_sd(m0, _mm_unpackhi_pd(m0, m0)));
#endif
  for (; k < count; ++k) best = std::max(best, std::fabs(x[k]));
  return best;
}

// Mean of x[0 .. len) (len >= 1), summed vectorised; each term is scaled first, so the sum cannot
// overflow when the entries do not.
inline double row_mean(const double* x, int len) {
  const double scale = 1.0 / len;
  int k = 0;
  double sum = 0;
#if defined(__SSE2__)
  const __m128d vs = _mm_set1_pd(scale);
  __m128d s0 = _mm_setzero_pd(), s1 = s0;
  for (; k + 4 <= len; k += 4) {
    s0 = _mm_add_pd(s0, _mm_mul_pd(_mm_loadu_pd(x + k), vs));
    s1 = _mm_add_pd(s1, _mm_mul_pd(_mm_loadu_pd(x + k + 2), vs));
  }
  s0 = _mm_add_pd(s0, s1);
  sum = _mm_cvtsd_f64(_mm_add_sd(s0, _mm_unpackhi_pd(s0, s0)));
#endif
  for (; k < len; ++k) sum += x[k] * scale;
  return sum;
}

// Minus the column means of a row-major n x m matrix into out[m], accumulated row by row (scaled terms,
// as above; the greedy adds them to the costs).
inline void negated_column_means(const double* x, int n, int m, double* out) {
  const double scale = -1.0 / n;
  std::fill(out, out + m, 0.0);
  for (int i = 0; i < n; ++i) {
    const double* row = x + static_cast<size_t>(i) * m;
    int k = 0;
#if defined(__SSE2__)
    const __m128d vs = _mm_set1_pd(scale);
    for (; k + 2 <= m; k += 2) {
      _mm_storeu_pd(out + k, _mm_add_pd(_mm_loadu_pd(out + k), _mm_mul_pd(_mm_loadu_pd(row + k), vs)));
    }
#endif
    for (; k < m; ++k) out[k] += row[k] * scale;
  }
}

// Largest cost solved unscaled (2^900): potentials stay below (nodes + 2) times this, far from overflow.
constexpr double kLargeCost = 0x1p900;

// Block-search block length as a multiple of sqrt(arcs).
constexpr double kBlockFactor = 3.0;

// Longest row segment priced in one go (the reduced costs are kept on the stack).
constexpr int kSegment = 64;

// A real arc's reduced cost cost + pi_s - pi_t, or with kState its product with the arc's state (1 at the
// lower bound, 0 in the tree), which makes a tree arc's exactly 0. The same expression in every lane and in
// the scalar tail, so a value found by one function is found again by the other.
#if defined(__SSE2__)
template <bool kState>
inline __m128d reduced_pair(const double* c, const double* st, const double* pt, __m128d vps, int k) {
  const __m128d r = _mm_sub_pd(_mm_add_pd(_mm_loadu_pd(c + k), vps), _mm_loadu_pd(pt + k));
  if constexpr (kState) return _mm_mul_pd(_mm_loadu_pd(st + k), r);
  return r;
}
#endif

template <bool kState>
inline double reduced_one(const double* c, const double* st, const double* pt, double ps, int k) {
  if constexpr (kState) return st[k] * (c[k] + ps - pt[k]);
  return c[k] + ps - pt[k];
}

// Smallest reduced cost over one row segment (len <= kSegment). Nothing is stored: only the winning row of a
// block is priced again, by segment_position.
template <bool kState>
inline double price_segment(const double* c, const double* st, const double* pt, double ps, int len) {
  int k = 0;
  double best = std::numeric_limits<double>::infinity();
#if defined(__SSE2__)
  const __m128d vps = _mm_set1_pd(ps);
  __m128d m0 = _mm_set1_pd(best), m1 = m0;
  for (; k + 4 <= len; k += 4) {
    m0 = _mm_min_pd(m0, reduced_pair<kState>(c, st, pt, vps, k));
    m1 = _mm_min_pd(m1, reduced_pair<kState>(c, st, pt, vps, k + 2));
  }
  if (k + 2 <= len) {
    m0 = _mm_min_pd(m0, reduced_pair<kState>(c, st, pt, vps, k));
    k += 2;
  }
  m0 = _mm_min_pd(m0, m1);
  m0 = _mm_min_sd(m0, _mm_unpackhi_pd(m0, m0));
  best = _mm_cvtsd_f64(m0);
#endif
  for (; k < len; ++k) best = std::min(best, reduced_one<kState>(c, st, pt, ps, k));
  return best;
}

// First position in a segment (len <= kSegment <= 64) whose reduced cost, computed exactly as in
// price_segment, equals target (which must occur); the equality bits are gathered into one word.
template <bool kState>
inline int segment_position(const double* c, const double* st, const double* pt, double ps, int len, double target) {
  uint64_t mask = 0;
  int k = 0;
#if defined(__SSE2__)
  const __m128d vps = _mm_set1_pd(ps), vt = _mm_set1_pd(target);
  for (; k + 2 <= len; k += 2) {
    mask |= static_cast<uint64_t>(_mm_movemask_pd(_mm_cmpeq_pd(reduced_pair<kState>(c, st, pt, vps, k), vt))) << k;
  }
#endif
  for (; k < len; ++k) mask |= static_cast<uint64_t>(reduced_one<kState>(c, st, pt, ps, k) == target) << k;
  return mask != 0 ? lowest_bit(mask) : 0;
}

}  // namespace

EmdResult earth_movers_distance(const double* a, uint32_t n, const double* b, uint32_t m, const double* cost,
                                const EmdOptions& options) {
  EmdSolver solver;
  return solver.solve(a, n, b, m, cost, options);
}

EmdResult EmdSolver::solve(const double* a, uint32_t n, const double* b, uint32_t m, const double* cost,
                           const EmdOptions& options) {
  if (n == 0 || m == 0) fail(ErrorCode::kInvalidArgument, "emd: a histogram is empty");
  if (a == nullptr || b == nullptr || cost == nullptr) fail(ErrorCode::kInvalidArgument, "emd: null pointer");
  const uint64_t full_arcs = static_cast<uint64_t>(n) * m;
  if (full_arcs + n + m + 1 > kMaxArcs) fail(ErrorCode::kLimitExceeded, "emd: n * m is too large");

  double total_a = 0, total_b = 0;
  validate_masses(a, n, "a", &total_a);
  validate_masses(b, m, "b", &total_b);
  if (std::fabs(total_a - total_b) > kMassTolerance * std::max(total_a, total_b)) {
    fail(ErrorCode::kInvalidArgument, "emd: the histograms have different total masses");
  }
  if (!all_finite(cost, full_arcs)) fail(ErrorCode::kInvalidArgument, "emd: cost is not finite");

  // Zero-mass entries carry no flow: dropping them shrinks the problem and its degeneracy.
  rows_.clear();
  cols_.clear();
  for (uint32_t i = 0; i < n; ++i) {
    if (a[i] > 0) rows_.push_back(i);
  }
  for (uint32_t j = 0; j < m; ++j) {
    if (b[j] > 0) cols_.push_back(j);
  }

  EmdResult result;
  if (rows_.empty() || cols_.empty()) return result;  // both totals are zero (checked above)

  // One source or one sink: the only feasible flow.
  if (rows_.size() == 1 || cols_.size() == 1) {
    const bool one_row = rows_.size() == 1;
    const size_t count = one_row ? cols_.size() : rows_.size();
    for (size_t k = 0; k < count; ++k) {
      const uint32_t i = one_row ? rows_[0] : rows_[k];
      const uint32_t j = one_row ? cols_[k] : cols_[0];
      const double mass = one_row ? b[j] : a[i];
      result.distance += mass * cost[static_cast<uint64_t>(i) * m + j];
      if (options.compute_flow) result.flow.push_back({i, j, mass});
    }
    return result;
  }

  n_ = static_cast<int>(rows_.size());
  m_ = static_cast<int>(cols_.size());
  node_num_ = n_ + m_;
  arc_num_ = n_ * m_;
  // Blocks of about 3 sqrt(arcs) arcs (LEMON uses sqrt(arcs)), rounded to whole rows: measured on the bench
  // set with the centred start, 3 rows of a 30 x 30 problem take 38 pivots (1 row: 43, 6 rows: 34), and
  // 1 to 4 rows execute about the same number of instructions, 5 or more rows 3-7% more.
  const int block_size =
      std::max(10, static_cast<int>(std::ceil(kBlockFactor * std::sqrt(static_cast<double>(arc_num_)))));
  block_rows_ = std::max(1, (block_size + m_ / 2) / m_);
  next_row_ = 0;
  iterations_ = 0;
  // Automatic bound: typical runs need a few pivots per node; this is orders of magnitude above that.
  const uint64_t automatic = std::max<uint64_t>(100000, 50 * (static_cast<uint64_t>(arc_num_) + node_num_));
  price_with_states_ = options.price_with_states;
  centred_start_ = options.centred_start;
  max_iterations_ = options.max_iterations != 0
                        ? options.max_iterations
                        : static_cast<uint32_t>(std::min<uint64_t>(automatic, std::numeric_limits<uint32_t>::max()));

  init_tree(a, b, cost, m);

  for (;;) {
    int in_arc = find_entering_arc();
    if (in_arc < 0) {
      // Incremental potential updates drift; confirm optimality against potentials rebuilt from the tree.
      // The search that found nothing priced every arc, lowest_reduced_ the least it saw; a potential that
      // moved by at most `drift` moves a reduced cost by at most 2 drift (plus the rounding of evaluating
      // it, `slack`), so when that cannot reach below the tolerance the search again would find nothing
      // either, and is skipped.
      double scale = 0;
      const double drift = recompute_potentials(&scale);
      const double slack = 8 * std::numeric_limits<double>::epsilon() * (scale + max_cost_);
      if (lowest_reduced_ - 2 * drift - slack >= -eps_) break;
      in_arc = find_entering_arc();
      if (in_arc < 0) break;
    }
    pivot(in_arc);
  }

  // Sum in node order: the same order with or without the flow, so the distance is bit-identical.
  const int root = node_num_;
  for (int u = 0; u < node_num_; ++u) {
    if (parent_[u] == root || flow_[u] <= 0) continue;
    result.distance += flow_[u] * pred_cost_[u];
    if (options.compute_flow) {
      // A tree arc joins the node and its parent, one supply and one demand node.
      const int i = u < n_ ? u : parent_[u];
      const int j = (u < n_ ? parent_[u] : u) - n_;
      result.flow.push_back({rows_[i], cols_[j], flow_[u]});
    }
  }
  result.distance = std::ldexp(result.distance, cost_exponent_);  // undo init_tree's scaling (exact)
  if (options.compute_flow) {
    std::sort(result.flow.begin(), result.flow.end(),
              [](const EmdFlow& x, const EmdFlow& y) { return x.from != y.from ? x.from < y.from : x.to < y.to; });
  }
  result.iterations = iterations_;
  return result;
}

void EmdSolver::init_tree(const double* a, const double* b, const double* cost, uint32_t m_full) {
  const int nodes = node_num_ + 1;
  cost_.resize(arc_num_);
  state_.resize(arc_num_);
  flow_.resize(nodes);
  pred_cost_.resize(nodes);
  pi_.resize(nodes);
  path_.resize(2 * static_cast<size_t>(nodes));
  parent_.resize(nodes);
  pred_dir_.resize(nodes);
  thread_.resize(nodes);
  rev_thread_.resize(nodes);
  succ_num_.resize(nodes);
  last_succ_.resize(nodes);
  dirty_revs_.reserve(nodes);

  // The cost scale is taken over the kept entries only, so zero-mass entries cannot change the result.
  double max_abs_cost = 0;
  if (static_cast<uint32_t>(m_) == m_full && static_cast<size_t>(n_) == rows_.size() &&
      rows_.back() + 1 == rows_.size()) {
    // No zero-mass entry dropped (the usual case): one contiguous copy.
    const size_t count = static_cast<size_t>(n_) * m_;
    std::copy(cost, cost + count, cost_.data());
    max_abs_cost = max_abs(cost_.data(), count);
  } else {
    for (int i = 0; i < n_; ++i) {
      const double* row = cost + static_cast<uint64_t>(rows_[i]) * m_full;
      double* out = cost_.data() + static_cast<size_t>(i) * m_;
      for (int j = 0; j < m_; ++j) out[j] = row[cols_[j]];
      max_abs_cost = std::max(max_abs_cost, max_abs(out, static_cast<size_t>(m_)));
    }
  }
  // Potentials reach up to about (nodes + 2) max |cost|, so very large costs are scaled down by a power of
  // two, which is exact (entries below 2^-1022 of the new scale aside, and they are far below the
  // tolerance); the distance is scaled back at the end. Without it, big-M would overflow near the largest
  // double and the search would stop at once on a wrong answer.
  cost_exponent_ = 0;
  if (max_abs_cost > kLargeCost) {
    std::frexp(max_abs_cost, &cost_exponent_);
    for (double& c : cost_) c = std::ldexp(c, -cost_exponent_);
    max_abs_cost = std::ldexp(max_abs_cost, -cost_exponent_);
  }
  // Big-M: any flow routed u -> root -> v costs M and is beaten by the real arc u -> v.
  const double big_m = max_abs_cost > 0 ? 2 * max_abs_cost : 1.0;
  eps_ = kReducedCostTolerance * big_m;
  max_cost_ = max_abs_cost;

  build_initial_tree(a, b, big_m);
}

// Initial basis by the matrix-minimum rule (repeatedly saturate the cheapest arc, by centred cost, between
// a row and a column with mass left): far fewer pivots than LEMON's all-artificial start. Each greedy arc
// exhausts a row or a column (the row on a tie), and an exhausted node gets no later arc, so hanging every exhausted
// node below the other end of the arc that exhausted it gives a forest in which a parent's arc always
// comes later than its children's. Nodes never exhausted (and the column of a tie) are the component
// roots and hang from the artificial root by an arc carrying their residual: the excess when the totals
// differ within the tolerance, zero otherwise. The tree is built straight from the greedy arcs, without
// a search: walking them backwards meets every parent before its children, so each child can be linked
// into the preorder thread right after its parent and given its potential; walking them forwards meets
// every child's subtree complete before its parent, which gives subtree sizes and last successors.
// Zero-flow artificial arcs point away from the root and greedy arcs carry positive flow (a live
// residual stays positive: x - y != 0 for x > y), so the tree is strongly feasible.
void EmdSolver::build_initial_tree(const double* a, const double* b, double big_m) {
  const int root = node_num_;
  residual_.resize(node_num_);
  row_best_.resize(n_);
  row_best_cost_.resize(n_);
  row_mean_.resize(n_);
  col_shift_.resize(m_);
  greedy_child_.resize(node_num_);
  greedy_flow_.resize(node_num_);
  for (int i = 0; i < n_; ++i) residual_[i] = a[rows_[i]];
  for (int j = 0; j < m_; ++j) residual_[n_ + j] = b[cols_[j]];
  const double* cost = cost_.data();
  // The greedy ranks arcs by their cost less its row's and its column's mean: on raw costs it would
  // saturate first the rows and columns whose costs are all small (features near everything) and leave
  // the rest to expensive leftovers; centred costs rank each arc against its own row and column. Measured
  // on the bench's 30 x 30 problems: 38 pivots instead of 56. The column shift is -mean on live columns
  // and +inf on exhausted ones, so they never win a row minimum. (|cost - means| <= 3 max |cost|, which
  // init_tree keeps far from overflow.)
  if (centred_start_) {
    negated_column_means(cost, n_, m_, col_shift_.data());
  } else {
    std::fill(col_shift_.begin(), col_shift_.end(), 0.0);
  }
  const double* shift = col_shift_.data();
  for (int i = 0; i < n_; ++i) {
    const double* row = cost + static_cast<size_t>(i) * m_;
    row_mean_[i] = centred_start_ ? row_mean(row, m_) : 0.0;
    double value = 0;
    row_best_[i] = first_min_sum(row, shift, m_, &value);
    row_best_cost_[i] = value - row_mean_[i];
  }
  const double* mean = row_mean_.data();
  // Local pointers: nothing in the loop can reallocate, so they stay in registers.
  int* best_col = row_best_.data();
  double* best_cost = row_best_cost_.data();
  double* residual = residual_.data();
  double* col_shift = col_shift_.data();
  int* child = greedy_child_.data();
  double* gflow = greedy_flow_.data();
  int* parent = parent_.data();
  std::fill(parent_.begin(), parent_.end(), root);  // root: not hung below a greedy arc (yet)
  int count = 0;
  int rows_left = n_, cols_left = m_;
  // Up to 64 rows, each column keeps the set of rows whose minimum it holds, so that its exhaustion
  // refreshes exactly those rows at once; the loop then never meets a stale minimum, which it would have
  // to test for with a branch that goes either way.
  const bool row_sets = n_ <= 64;
  uint64_t* holders = nullptr;
  if (row_sets) {
    col_rows_.assign(m_, 0);
    holders = col_rows_.data();
    for (int i = 0; i < n_; ++i) holders[best_col[i]] |= uint64_t{1} << i;
  }
  while (rows_left > 0 && cols_left > 0) {
    const int i = first_min(best_cost, n_);
    const int j = best_col[i];
    if (row_sets) {
      const double ra = residual[i], rb = residual[n_ + j];
      const bool row_done = ra <= rb;
      const bool col_done = rb <= ra;  // both on a tie: the column stays a component root, with no flow left
      const double x = row_done ? ra : rb;
      residual[i] = ra - x;
      residual[n_ + j] = rb - x;
      gflow[count] = x;
      const int u = row_done ? i : n_ + j;
      child[count] = u;
      parent[u] = row_done ? n_ + j : i;
      ++count;
      if (row_done) {
        holders[j] &= ~(uint64_t{1} << i);
        best_cost[i] = std::numeric_limits<double>::infinity();
        --rows_left;
      }
      if (col_done) {
        col_shift[j] = std::numeric_limits<double>::infinity();
        if (--cols_left == 0) break;
        for (uint64_t rows = holders[j]; rows != 0; rows &= rows - 1) {
          const int r = lowest_bit(rows);
          double value = 0;
          best_col[r] = first_min_sum(cost + static_cast<size_t>(r) * m_, shift, m_, &value);
          best_cost[r] = value - mean[r];
          holders[best_col[r]] |= uint64_t{1} << r;
        }
        holders[j] = 0;
      }
      continue;
    }
    if (col_shift[j] == std::numeric_limits<double>::infinity()) {
      // The row minimum sat on a column exhausted since: a lower bound only, so recompute it. Rows are
      // refreshed lazily, when they come up, which picks the same arcs as refreshing them all at once
      // (a stale minimum is never above the true one).
      double value = 0;
      best_col[i] = first_min_sum(cost + static_cast<size_t>(i) * m_, shift, m_, &value);
      best_cost[i] = value - mean[i];
      continue;
    }
    double& ra = residual[i];
    double& rb = residual[n_ + j];
    const bool row_done = ra <= rb;
    const double x = row_done ? ra : rb;
    ra -= x;
    rb -= x;
    gflow[count] = x;
    if (row_done) {
      child[count] = i;
      parent[i] = n_ + j;
      best_cost[i] = std::numeric_limits<double>::infinity();
      --rows_left;
      if (rb == 0) {  // both exhausted: the column stays a component root, with no flow left
        col_shift[j] = std::numeric_limits<double>::infinity();
        --cols_left;
      }
    } else {
      child[count] = n_ + j;
      parent[n_ + j] = i;
      col_shift[j] = std::numeric_limits<double>::infinity();
      --cols_left;
    }
    ++count;
  }

  // Component roots hang from the artificial root; the thread starts as root, then the component roots.
  // A residual above zero leaves the component as its net supply (row) or demand (column).
  int tail = root;
  pi_[root] = 0;
  pred_dir_[root] = 0;
  parent_[root] = -1;
  for (int u = 0; u < node_num_; ++u) {
    if (parent[u] != root) continue;
    const double sub = u < n_ ? residual[u] : -residual[u];
    pred_dir_[u] = sub > 0 ? kUp : kDown;
    pred_cost_[u] = sub > 0 ? 0.0 : big_m;
    flow_[u] = std::fabs(sub);
    pi_[u] = sub > 0 ? 0.0 : big_m;
    thread_[tail] = u;
    tail = u;
  }
  thread_[tail] = root;
  // Backwards: parents before children.
  for (int k = count - 1; k >= 0; --k) {
    const int u = child[k];
    const int p = parent[u];
    const bool up = u < n_;  // real arcs point supply -> demand
    const double c = up ? cost[static_cast<size_t>(u) * m_ + (p - n_)] : cost[static_cast<size_t>(p) * m_ + (u - n_)];
    pred_dir_[u] = up ? kUp : kDown;
    pred_cost_[u] = c;
    flow_[u] = gflow[k];
    pi_[u] = up ? pi_[p] - c : pi_[p] + c;
    thread_[u] = thread_[p];
    thread_[p] = u;
  }
  for (int u = 0; u <= node_num_; ++u) {
    succ_num_[u] = 1;
    last_succ_[u] = u;
  }
  // Forwards: children before parents. Among siblings the latest arc was linked in first, so it is the last
  // in thread order and its subtree ends the parent's.
  for (int k = 0; k < count; ++k) {
    const int u = child[k];
    const int p = parent[u];
    succ_num_[p] += succ_num_[u];
    last_succ_[p] = last_succ_[u];
  }
  succ_num_[root] = node_num_ + 1;
  for (int u = 0; u <= node_num_; ++u) rev_thread_[thread_[u]] = u;
  last_succ_[root] = rev_thread_[root];
  std::fill(state_.begin(), state_.end(), 1.0);
  for (int k = 0; k < count; ++k) {
    const int u = child[k];
    const int p = parent[u];
    state_[u < n_ ? static_cast<size_t>(u) * m_ + (p - n_) : static_cast<size_t>(p) * m_ + (u - n_)] = 0;
  }
}

// Block search pivot rule (LEMON), with blocks of whole rows: scan rows cyclically, block_rows_ at a time,
// and take the most negative reduced cost of the first block that has one. Whole rows give every segment
// the same length and every block the same shape, so the loop branches are predictable. Returns -1 when no
// arc prices out.
//
// The search first prices without the arc states: a tree arc's reduced cost is zero up to the rounding of
// the potentials, far inside the tolerance, so it cannot win, and a load and a multiply per arc are saved.
// Should drifted potentials ever let a tree arc win, the block search is repeated with the states, which
// is exactly the rule with states throughout: the same arcs enter, the same pivots follow.
int EmdSolver::find_entering_arc() {
  if (price_with_states_) return search_blocks<true>();
  const int start = next_row_;
  const int e = search_blocks<false>();
  if (e < 0 || (parent_[in_row_] != n_ + in_col_ && parent_[n_ + in_col_] != in_row_)) return e;
  next_row_ = start;
  return search_blocks<true>();
}

template <bool kState>
int EmdSolver::search_blocks() {
  double best_cost = -eps_;
  int best_i = -1, best_j = 0, best_len = 0;
  int i = next_row_;
  const double* cost = cost_.data();
  const double* state = state_.data();
  const double* pi_s = pi_.data();
  const double* pi_t = pi_.data() + n_;
  int in_block = block_rows_;
  double lowest = std::numeric_limits<double>::infinity();  // over all segments priced
  for (int rows = 0; rows < n_; ++rows) {
    const size_t row = static_cast<size_t>(i) * m_;
    const double ps = pi_s[i];
    // Row segments of at most kSegment arcs; the segment minimum is found vectorised and its position (the
    // first, as a scalar scan would pick) only for the winner, after the search. Selects, not branches:
    // whether a segment beats the best so far is unpredictable.
    for (int j = 0; j < m_; j += kSegment) {
      const int len = std::min(kSegment, m_ - j);
      const double v = price_segment<kState>(cost + row + j, state + row + j, pi_t + j, ps, len);
      lowest = std::min(lowest, v);
      const bool better = v < best_cost;
      best_cost = better ? v : best_cost;
      best_i = better ? i : best_i;
      best_j = better ? j : best_j;
      best_len = better ? len : best_len;
    }
    if (++i == n_) i = 0;
    if (--in_block == 0) {
      if (best_i >= 0) break;
      in_block = block_rows_;
    }
  }
  next_row_ = i;
  lowest_reduced_ = lowest;
  if (best_i < 0) return -1;
  const size_t e = static_cast<size_t>(best_i) * m_ + best_j;
  best_j += segment_position<kState>(cost + e, state + e, pi_t + best_j, pi_s[best_i], best_len, best_cost);
  in_row_ = best_i;
  in_col_ = best_j;
  return best_i * m_ + best_j;
}

void EmdSolver::check_iteration_limit() const {
  if (iterations_ >= max_iterations_) {
    fail(ErrorCode::kInternal,
         "emd: network simplex did not converge within " + std::to_string(max_iterations_) + " pivots");
  }
}

void EmdSolver::pivot(int in_arc) {
  check_iteration_limit();
  ++iterations_;
  in_arc_ = in_arc;
  const int source = in_row_;
  const int target = n_ + in_col_;

  // Join node: the first common ancestor, found by climbing from the side with the smaller subtree. The
  // climb visits each side's path upwards, so it also records the paths and finds the leaving arc: pushing
  // flow along in_arc (source -> target) decreases the up arcs on the source side and the down arcs on the
  // target side. Ties go to the last blocking arc in cycle order (strong feasibility): the first minimum
  // on the source side ('<' climbing up), the last on the target side ('<=' climbing up), and the target
  // side on a tie between the sides.
  int* source_path = path_.data();
  int* target_path = path_.data() + node_num_ + 1;
  int source_len = 0, target_len = 0;
  double source_delta = std::numeric_limits<double>::infinity(), target_delta = source_delta;
  int source_out = -1, target_out = -1;
  int u = source, v = target;
  while (u != v) {
    if (succ_num_[u] < succ_num_[v]) {
      source_path[source_len++] = u;
      if (pred_dir_[u] == kUp && flow_[u] < source_delta) {
        source_delta = flow_[u];
        source_out = source_len - 1;
      }
      u = parent_[u];
    } else {
      target_path[target_len++] = v;
      if (pred_dir_[v] == kDown && flow_[v] <= target_delta) {
        target_delta = flow_[v];
        target_out = target_len - 1;
      }
      v = parent_[v];
    }
  }
  join_ = u;
  double delta = 0;
  // The paths (positions of u_out in them) also give the nodes whose subtree sizes change: v_in .. join
  // and v_out .. join, without climbing the tree again.
  if (target_out >= 0 && target_delta <= source_delta) {
    delta = target_delta;
    u_out_ = target_path[target_out];
    u_in_ = target;
    v_in_ = source;
    in_side_ = source_path;
    in_side_len_ = source_len;
    out_side_ = target_path + target_out + 1;
    out_side_len_ = target_len - target_out - 1;
  } else if (source_out >= 0) {
    delta = source_delta;
    u_out_ = source_path[source_out];
    u_in_ = source;
    v_in_ = target;
    in_side_ = target_path;
    in_side_len_ = target_len;
    out_side_ = source_path + source_out + 1;
    out_side_len_ = source_len - source_out - 1;
  } else {
    // The transportation graph is acyclic, so every cycle has a blocking arc.
    fail(ErrorCode::kInternal, "emd: unbounded pivot cycle");
  }

  // Augment along the cycle (flows are kept per node, on the arc to the parent). Rounding is monotone, so
  // flow >= delta keeps flow - delta >= 0.
  if (delta > 0) {
    for (int k = 0; k < source_len; ++k) {
      const int w = source_path[k];
      flow_[w] += pred_dir_[w] == kUp ? -delta : delta;
    }
    for (int k = 0; k < target_len; ++k) {
      const int w = target_path[k];
      flow_[w] += pred_dir_[w] == kUp ? delta : -delta;
    }
  }
  in_flow_ = delta;
  in_cost_ = cost_[in_arc];
  state_[in_arc] = 0;
  // The leaving arc joins u_out and its parent; artificial arcs (parent: the root) never re-enter.
  const int out_parent = parent_[u_out_];
  if (out_parent != node_num_) {
    state_[u_out_ < n_ ? static_cast<size_t>(u_out_) * m_ + (out_parent - n_)
                       : static_cast<size_t>(out_parent) * m_ + (u_out_ - n_)] = 1;
  }

  update_tree_structure();

  // Shift the potentials of the re-hung subtree so that in_arc has zero reduced cost.
  const double sigma = pi_[v_in_] - pi_[u_in_] - pred_dir_[u_in_] * in_cost_;
  // Potentials matter only up to a common shift, so the smaller side of the cut moves: the subtree is the
  // thread segment u_in .. last_succ[u_in], the rest of the tree the remainder of the cyclic thread.
  const int last = last_succ_[u_in_];
  if (2 * succ_num_[u_in_] <= node_num_ + 1) {
    const int end = thread_[last];
    for (int w = u_in_; w != end; w = thread_[w]) pi_[w] += sigma;
  } else {
    for (int w = thread_[last]; w != u_in_; w = thread_[w]) pi_[w] -= sigma;
  }
}

// Replace the tree arc above u_out by in_arc: the subtree of u_out is cut off, re-rooted at u_in (the
// stem u_in .. u_out reverses) and hung below v_in. Thread, subtree sizes and last successors are
// patched along the stem and the two paths to the join node only (LEMON's updateTreeStructure).
void EmdSolver::update_tree_structure() {
  const int old_rev_thread = rev_thread_[u_out_];
  const int old_succ_num = succ_num_[u_out_];
  const int old_last_succ = last_succ_[u_out_];
  v_out_ = parent_[u_out_];
  const int in_dir = (u_in_ < n_) ? kUp : kDown;  // real arcs point supply -> demand

  if (u_in_ == u_out_) {
    parent_[u_in_] = v_in_;
    flow_[u_in_] = in_flow_;
    pred_cost_[u_in_] = in_cost_;
    pred_dir_[u_in_] = in_dir;
    // Move the subtree's thread segment right after v_in.
    if (thread_[v_in_] != u_out_) {
      int after = thread_[old_last_succ];
      thread_[old_rev_thread] = after;
      rev_thread_[after] = old_rev_thread;
      after = thread_[v_in_];
      thread_[v_in_] = u_out_;
      rev_thread_[u_out_] = v_in_;
      thread_[old_last_succ] = after;
      rev_thread_[after] = old_last_succ;
    }
  } else {
    // When old_rev_thread == v_in (then join == v_out) the segment already follows v_in.
    const int thread_continue = old_rev_thread == v_in_ ? thread_[old_last_succ] : thread_[v_in_];

    // Walk the stem from u_in up to u_out, splicing each stem node's remaining subtree after the previous.
    int stem = u_in_;
    int par_stem = v_in_;
    int last = last_succ_[u_in_];
    int after = thread_[last];
    thread_[v_in_] = u_in_;
    dirty_revs_.clear();
    dirty_revs_.push_back(v_in_);
    while (stem != u_out_) {
      const int next_stem = parent_[stem];
      thread_[last] = next_stem;
      dirty_revs_.push_back(last);
      // Cut stem's subtree out of the thread.
      const int before = rev_thread_[stem];
      thread_[before] = after;
      rev_thread_[after] = before;
      parent_[stem] = par_stem;
      par_stem = stem;
      stem = next_stem;
      // The part of stem's subtree not containing par_stem ends just before par_stem if par_stem's
      // subtree was the last one.
      last = last_succ_[stem] == last_succ_[par_stem] ? rev_thread_[par_stem] : last_succ_[stem];
      after = thread_[last];
    }
    parent_[u_out_] = par_stem;
    thread_[last] = thread_continue;
    rev_thread_[thread_continue] = last;
    last_succ_[u_out_] = last;

    if (old_rev_thread != v_in_) {
      thread_[old_rev_thread] = after;
      rev_thread_[after] = old_rev_thread;
    }
    for (const int w : dirty_revs_) rev_thread_[thread_[w]] = w;

    // Reverse pred / pred_dir along the stem and rebuild its subtree sizes and last successors.
    int sizes = 0;
    const int stem_last = last_succ_[u_out_];
    for (int w = u_out_, p = parent_[w]; w != u_in_; w = p, p = parent_[w]) {
      flow_[w] = flow_[p];
      pred_cost_[w] = pred_cost_[p];
      pred_dir_[w] = -pred_dir_[p];
      sizes += succ_num_[w] - succ_num_[p];
      succ_num_[w] = sizes;
      last_succ_[p] = stem_last;
    }
    flow_[u_in_] = in_flow_;
    pred_cost_[u_in_] = in_cost_;
    pred_dir_[u_in_] = in_dir;
    succ_num_[u_in_] = old_succ_num;
  }

  // Last successors from v_in towards the root now end with the moved subtree.
  const int up_limit_out = last_succ_[join_] == v_in_ ? join_ : -1;
  const int last_succ_out = last_succ_[u_out_];
  for (int w = v_in_; w != -1 && last_succ_[w] == v_in_; w = parent_[w]) last_succ_[w] = last_succ_out;

  // Last successors from v_out towards the root lost the subtree.
  if (join_ != old_rev_thread && v_in_ != old_rev_thread) {
    for (int w = v_out_; w != up_limit_out && last_succ_[w] == old_last_succ; w = parent_[w]) {
      last_succ_[w] = old_rev_thread;
    }
  } else if (last_succ_out != old_last_succ) {
    for (int w = v_out_; w != up_limit_out && last_succ_[w] == old_last_succ; w = parent_[w]) {
      last_succ_[w] = last_succ_out;
    }
  }

  // Subtree sizes: up the v_in side they grow by the moved subtree, from v_out up they shrink by it (the
  // recorded paths, whose parent links the update left alone: the stem lies below v_out).
  for (int k = 0; k < in_side_len_; ++k) succ_num_[in_side_[k]] += old_succ_num;
  for (int k = 0; k < out_side_len_; ++k) succ_num_[out_side_[k]] -= old_succ_num;
}

// Potentials from scratch along the thread (a preorder, so parents come first): zero reduced cost on
// every tree arc, pi[root] = 0. Returns the largest change of a potential beyond the common shift that
// takes the old pi[root] to 0 (pivots shift the root's side of a cut too), *scale a bound on |pi|, old or
// new.
double EmdSolver::recompute_potentials(double* scale) {
  const int root = node_num_;
  const double shift = pi_[root];
  pi_[root] = 0;
  double drift = 0, largest = 0;
  for (int u = thread_[root]; u != root; u = thread_[u]) {
    const double c = pred_cost_[u];
    const double fresh = pred_dir_[u] == kUp ? pi_[parent_[u]] - c : pi_[parent_[u]] + c;
    drift = std::max(drift, std::fabs(fresh - (pi_[u] - shift)));
    largest = std::max(largest, std::fabs(fresh));
    pi_[u] = fresh;
  }
  *scale = largest + std::fabs(shift) + drift;  // bounds the old potentials' magnitude too
  return drift;
}

}  // namespace topomatch
