// The rectangular linear assignment problem, solved exactly by the Hungarian method in its
// shortest-augmenting-path form with dual potentials (Kuhn 1955, Munkres 1957; the O(n^2 m)
// formulation of Jonker & Volgenant 1987 without their initialisation heuristics).
//
// Given an n x m cost matrix, it assigns each of the min(n, m) rows or columns of the smaller
// side to a distinct partner on the other side so that the summed cost is minimal. On a complete
// bipartite graph this is the maximum-cardinality matching of minimum cost, and with cost = -weight
// (or any constant minus weight) the maximum-weight maximum-cardinality matching of the thesis's
// Eq. 4.8-4.9 (Mehlhorn & Naeher's MWMCB).
#pragma once

#include <cstdint>
#include <vector>

namespace topomatch {

constexpr uint32_t kMaxAssignmentSide = 1u << 14;

struct Assignment {
  double cost = 0;  // sum of the chosen entries
  std::vector<uint32_t>
      row_to_col;  // per row: its column, or UINT32_MAX (kInvalidIndex) if the row is unmatched (n > m)
  std::vector<uint32_t> col_to_row;  // per column: its row, or UINT32_MAX if unmatched (m > n)
};

// cost is row-major, rows x cols. rows or cols may be 0 (nothing is matched, cost 0). Ties are
// broken deterministically (lowest indices first as the augmenting paths are searched).
// Throws Error(kInvalidArgument) for a NULL matrix with entries, a non-finite cost, or a side
// larger than kMaxAssignmentSide.
Assignment solve_assignment(const double* cost, uint32_t rows, uint32_t cols);

// Maximum-weight maximum-cardinality matching on the complete bipartite graph with these edge
// weights (row-major): every one of min(rows, cols) vertices of the smaller side is matched and
// the summed weight is the largest possible among such matchings. Assignment::cost holds that
// summed weight.
Assignment max_weight_matching(const double* weight, uint32_t rows, uint32_t cols);

}  // namespace topomatch
