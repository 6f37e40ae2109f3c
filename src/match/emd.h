// Exact Earth Mover's Distance (Rubner, Tomasi & Guibas 2000) between two weighted feature sets, solved
// as a transportation problem by the primal network simplex method (block-search pivot rule, strongly
// feasible spanning trees rooted at an artificial node, as in LEMON's NetworkSimplex). The result is
// optimal to floating-point accuracy, so EMD over a metric ground distance is itself a metric, which
// the index relies on (triangle inequality).
#pragma once

#include <cstdint>
#include <vector>

namespace topomatch {

struct EmdOptions {
  // Pivot limit; 0 picks an automatic bound from the problem size. Reaching it throws Error(kInternal),
  // so a pathological input can never hang the caller.
  uint32_t max_iterations = 0;
  // Also return the optimal flow (the non-zero entries of the transport plan).
  bool compute_flow = false;
  // Price every search with the arc states, the rule the state-free search falls back to (see
  // find_entering_arc): the same pivots either way, which a test checks. Slower; for tests.
  bool price_with_states = false;
  // Rank the greedy start's arcs by their cost less its row's and its column's mean (the default), or
  // by the raw cost. Only the start and the pivot count change, not the optimum; false is for tests
  // and measurements.
  bool centred_start = true;
};

struct EmdFlow {
  uint32_t from = 0;  // index into a
  uint32_t to = 0;    // index into b
  double mass = 0;
};

struct EmdResult {
  double distance = 0;        // sum over the flow of mass * cost
  std::vector<EmdFlow> flow;  // sorted by (from, to); empty unless EmdOptions::compute_flow
  uint32_t iterations = 0;    // simplex pivots performed
};

// Exact EMD between histograms a (n masses) and b (m masses) with ground cost `cost`, row-major n x m
// (cost[i * m + j] moves one unit of mass from a[i] to b[j]). Masses must be finite and >= 0 with equal
// totals up to 1e-9 relative; costs must be finite (negative costs are accepted). Zero masses are
// allowed. Throws Error(kInvalidArgument) on n == 0, m == 0, null pointers or invalid values, and
// Error(kLimitExceeded) if n * m does not fit the solver's 31-bit arc indices.
// When the totals differ within the tolerance, the flow moves min(total a, total b) (up to rounding)
// and the excess stays in place at no cost.
// distance = sum flow * cost; with unit total mass this is also Rubner's normalised EMD.
EmdResult earth_movers_distance(const double* a, uint32_t n, const double* b, uint32_t m, const double* cost,
                                const EmdOptions& options = {});

// The same solver keeping its scratch buffers between calls, so that repeated problems of similar size
// allocate nothing (except the returned flow when it is asked for). Not thread-safe: use one per thread.
class EmdSolver {
 public:
  EmdResult solve(const double* a, uint32_t n, const double* b, uint32_t m, const double* cost,
                  const EmdOptions& options = {});

 private:
  void init_tree(const double* a, const double* b, const double* cost, uint32_t m_full);
  void build_initial_tree(const double* a, const double* b, double big_m);
  int find_entering_arc();
  template <bool kState>
  int search_blocks();
  void pivot(int in_arc);
  void update_tree_structure();
  double recompute_potentials(double* scale);
  void check_iteration_limit() const;

  // Problem after dropping zero-mass entries: rows_/cols_ map compact indices back to the input.
  std::vector<uint32_t> rows_, cols_;
  int n_ = 0, m_ = 0;   // supply and demand node counts; demand node j is n_ + j
  int node_num_ = 0;    // n_ + m_; the artificial root is node node_num_
  int arc_num_ = 0;     // n_ * m_ real arcs; artificial arc of node u is arc_num_ + u
  int block_rows_ = 0;  // block-search pivot rule block length, in rows
  int next_row_ = 0;    // where the next block search starts
  uint32_t iterations_ = 0, max_iterations_ = 0;
  bool price_with_states_ = false;
  bool centred_start_ = true;
  double eps_ = 0;             // reduced-cost tolerance, relative to the cost scale
  double max_cost_ = 0;        // largest |cost_|
  double lowest_reduced_ = 0;  // least reduced cost the last block search met
  int cost_exponent_ = 0;      // cost_ holds the costs times 2^-cost_exponent_ (0 unless they are huge)

  std::vector<double> cost_;   // real arcs, row-major
  std::vector<double> state_;  // real arcs: 1 at the lower bound, 0 in the spanning tree
  std::vector<double> pi_;     // node potentials; reduced cost of (u, v) is cost + pi[u] - pi[v]

  // Spanning tree, rooted at the artificial node: parent, direction of the arc to the parent (+1: the
  // arc points to the parent), preorder thread with its reverse, subtree sizes and the last node of each
  // subtree in thread order. Only tree arcs carry flow, so flow and cost are kept per node, for the arc
  // to its parent: no arc index to chase on the pivot path.
  std::vector<int> parent_, pred_dir_, thread_, rev_thread_, succ_num_, last_succ_, dirty_revs_;
  std::vector<double> flow_, pred_cost_;

  // Initial basis construction: the node each greedy arc exhausted (its child) and the arc's flow;
  // the greedy ranks arcs by cost less row_mean_ and column mean; row_best_cost_ is +inf on exhausted
  // rows, col_shift_ (minus the column mean) on exhausted columns.
  std::vector<double> residual_, greedy_flow_;
  std::vector<int> row_best_, greedy_child_;
  std::vector<double> row_best_cost_, row_mean_, col_shift_;
  std::vector<uint64_t> col_rows_;  // per column, the rows (< 64) whose minimum it holds

  // Current pivot.
  std::vector<int> path_;        // the pivot cycle's two sides, source and target to the join node
  int in_row_ = 0, in_col_ = 0;  // endpoints of the arc find_entering_arc returned
  int in_arc_ = 0, join_ = 0, u_in_ = 0, v_in_ = 0, u_out_ = 0, v_out_ = 0;
  double in_flow_ = 0, in_cost_ = 0;
  // Tree paths of the pivot cycle: v_in up to the join node, and v_out up to it (both exclusive of join).
  const int* in_side_ = nullptr;
  const int* out_side_ = nullptr;
  int in_side_len_ = 0, out_side_len_ = 0;  // the entering arc's flow after the augmentation, and its cost
};

}  // namespace topomatch
