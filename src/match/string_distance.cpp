#include "match/string_distance.h"

#include "core/error.h"
#include "match/hungarian.h"

#include <algorithm>
#include <cmath>

namespace topomatch {
namespace {

void check_signature(const StringsSignature& s) {
  if (s.strings.empty()) fail(ErrorCode::kInvalidArgument, "strings distance: a signature has no strings");
}

// A total order on signatures, so that (a, b) and (b, a) run the same arithmetic.
bool precedes(const StringsSignature& a, const StringsSignature& b) {
  if (a.strings.size() != b.strings.size()) return a.strings.size() < b.strings.size();
  for (size_t i = 0; i < a.strings.size(); ++i)
    if (a.strings[i].sdf != b.strings[i].sdf) return a.strings[i].sdf < b.strings[i].sdf;
  return false;
}

}  // namespace

void check_string_distance_options(const StringDistanceOptions& o) {
  if (!(o.alpha >= 0) || !std::isfinite(o.alpha))
    fail(ErrorCode::kInvalidArgument, "strings distance: alpha must be finite and >= 0");
}

double string_dissimilarity(const std::vector<double>& p_in, const std::vector<double>& q_in, double alpha) {
  if (p_in.empty() || q_in.empty()) fail(ErrorCode::kInvalidArgument, "strings distance: an empty string");
  // Eq. 3 with p the longer; with equal lengths the order does not change |p[k] - q[k]|.
  const bool swap = q_in.size() > p_in.size();
  const std::vector<double>& p = swap ? q_in : p_in;
  const std::vector<double>& q = swap ? p_in : q_in;
  const size_t lq = q.size();
  double sum = 0;
  for (size_t k = 0; k < lq; ++k) sum += std::abs(p[k] - q[k]);
  for (size_t l = lq; l < p.size(); ++l) {
    const double w = 1.0 + static_cast<double>(l - lq + 1) * alpha;  // Eq. 4, t = l - len(q) (1-based l)
    sum += std::abs(p[l] - q[lq - 1]) / w;
  }
  const double dis = sum / static_cast<double>(lq);
  if (!std::isfinite(dis)) fail(ErrorCode::kInvalidArgument, "strings distance: a string holds a non-finite value");
  return dis;
}

StringMatch string_match(const StringsSignature& a, const StringsSignature& b, const StringDistanceOptions& options) {
  check_string_distance_options(options);
  check_signature(a);
  check_signature(b);
  if (precedes(b, a)) {
    StringMatch m = string_match(b, a, options);
    for (StringPair& p : m.pairs) std::swap(p.a, p.b);
    std::sort(m.pairs.begin(), m.pairs.end(), [](const StringPair& x, const StringPair& y) { return x.a < y.a; });
    return m;
  }
  const auto m = static_cast<uint32_t>(a.strings.size()), n = static_cast<uint32_t>(b.strings.size());
  const uint32_t k = std::max(m, n);
  std::vector<double> cost(static_cast<size_t>(k) * k, 0.0);
  for (uint32_t i = 0; i < m; ++i)
    for (uint32_t j = 0; j < n; ++j)
      cost[static_cast<size_t>(i) * k + j] = string_dissimilarity(a.strings[i].sdf, b.strings[j].sdf, options.alpha);
  // Eq. 5: pad the missing columns with each row's mean, or the missing rows with each column's.
  if (m > n) {
    for (uint32_t i = 0; i < m; ++i) {
      double mean = 0;
      for (uint32_t j = 0; j < n; ++j) mean += cost[static_cast<size_t>(i) * k + j];
      mean /= n;
      for (uint32_t j = n; j < k; ++j) cost[static_cast<size_t>(i) * k + j] = mean;
    }
  } else if (n > m) {
    for (uint32_t j = 0; j < n; ++j) {
      double mean = 0;
      for (uint32_t i = 0; i < m; ++i) mean += cost[static_cast<size_t>(i) * k + j];
      mean /= m;
      for (uint32_t i = m; i < k; ++i) cost[static_cast<size_t>(i) * k + j] = mean;
    }
  }
  const Assignment assignment = solve_assignment(cost.data(), k, k);
  StringMatch out;
  out.size = k;
  double total = 0;
  for (uint32_t i = 0; i < k; ++i) {
    const uint32_t j = assignment.row_to_col[i];
    const double c = cost[static_cast<size_t>(i) * k + j];
    total += c;
    if (i < m && j < n) out.pairs.push_back({i, j, c});
  }
  out.distance = total / k;  // the mean of the assigned entries
  return out;
}

double string_distance(const StringsSignature& a, const StringsSignature& b, const StringDistanceOptions& options) {
  return string_match(a, b, options).distance;
}

}  // namespace topomatch
