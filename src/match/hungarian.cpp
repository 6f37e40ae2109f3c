#include "match/hungarian.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace topomatch {
namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

void check_input(const double* cost, uint32_t rows, uint32_t cols) {
  if (rows > kMaxAssignmentSide || cols > kMaxAssignmentSide)
    fail(ErrorCode::kInvalidArgument, "assignment: a side is larger than " + std::to_string(kMaxAssignmentSide));
  const size_t entries = static_cast<size_t>(rows) * cols;
  if (!cost && entries) fail(ErrorCode::kInvalidArgument, "assignment: the cost matrix is NULL");
  for (size_t i = 0; i < entries; ++i)
    if (!std::isfinite(cost[i]))
      fail(ErrorCode::kInvalidArgument, "assignment: cost " + std::to_string(i) + " is not finite");
}

// n <= m; c(i, j) reads the n x m matrix. Returns row -> column for all n rows.
template <class CostFn>
std::vector<uint32_t> augment_rows(uint32_t n, uint32_t m, CostFn c) {
  const double inf = std::numeric_limits<double>::infinity();
  // 1-based columns with a virtual column 0 that holds the row being inserted (classic layout).
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0), min_slack(m + 1);
  std::vector<uint32_t> row_of(m + 1, kNone), way(m + 1, 0);
  std::vector<char> used(m + 1);
  for (uint32_t i = 0; i < n; ++i) {
    row_of[0] = i;
    uint32_t j0 = 0;
    std::fill(min_slack.begin(), min_slack.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    // Dijkstra on reduced costs from row i until an unmatched column is reached.
    do {
      used[j0] = 1;
      const uint32_t i0 = row_of[j0];
      double delta = inf;
      uint32_t j1 = 0;
      for (uint32_t j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double reduced = c(i0, j - 1) - u[i0 + 1] - v[j];
        if (reduced < min_slack[j]) {
          min_slack[j] = reduced;
          way[j] = j0;
        }
        if (min_slack[j] < delta) {
          delta = min_slack[j];
          j1 = j;
        }
      }
      for (uint32_t j = 0; j <= m; ++j) {
        if (used[j]) {
          u[row_of[j] + 1] += delta;
          v[j] -= delta;
        } else {
          min_slack[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of[j0] != kNone);
    // Flip the alternating path back to the virtual column.
    do {
      const uint32_t j1 = way[j0];
      row_of[j0] = row_of[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<uint32_t> row_to_col(n, kNone);
  for (uint32_t j = 1; j <= m; ++j)
    if (row_of[j] != kNone) row_to_col[row_of[j]] = j - 1;
  return row_to_col;
}

}  // namespace

Assignment solve_assignment(const double* cost, uint32_t rows, uint32_t cols) {
  check_input(cost, rows, cols);
  Assignment a;
  a.row_to_col.assign(rows, kNone);
  a.col_to_row.assign(cols, kNone);
  if (rows == 0 || cols == 0) return a;
  if (rows <= cols) {
    const std::vector<uint32_t> r =
        augment_rows(rows, cols, [&](uint32_t i, uint32_t j) { return cost[static_cast<size_t>(i) * cols + j]; });
    for (uint32_t i = 0; i < rows; ++i) {
      a.row_to_col[i] = r[i];
      a.col_to_row[r[i]] = i;
    }
  } else {
    const std::vector<uint32_t> r =
        augment_rows(cols, rows, [&](uint32_t j, uint32_t i) { return cost[static_cast<size_t>(i) * cols + j]; });
    for (uint32_t j = 0; j < cols; ++j) {
      a.col_to_row[j] = r[j];
      a.row_to_col[r[j]] = j;
    }
  }
  // The total is summed from the matrix, in row order, not from the potentials (exact and stable).
  for (uint32_t i = 0; i < rows; ++i)
    if (a.row_to_col[i] != kNone) a.cost += cost[static_cast<size_t>(i) * cols + a.row_to_col[i]];
  return a;
}

Assignment max_weight_matching(const double* weight, uint32_t rows, uint32_t cols) {
  check_input(weight, rows, cols);
  std::vector<double> negated(static_cast<size_t>(rows) * cols);
  for (size_t i = 0; i < negated.size(); ++i) negated[i] = -weight[i];
  Assignment a = solve_assignment(negated.data(), rows, cols);
  a.cost = -a.cost;
  return a;
}

}  // namespace topomatch
