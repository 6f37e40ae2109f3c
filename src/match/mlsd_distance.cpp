#include "match/mlsd_distance.h"

#include "core/error.h"
#include "match/hungarian.h"

#include <algorithm>
#include <cmath>

namespace topomatch {
namespace {

void check_signature(const MlsdSignature& s) {
  if (s.points.empty()) fail(ErrorCode::kInvalidArgument, "MLSD distance: a signature has no points");
}

// Eq. 4.8-4.10 on the points of one type; appends the matched pairs with their share.
double set_similarity(const MlsdSignature& a, const MlsdSignature& b, MlsdPointType type, double w_t, double weight,
                      std::vector<MlsdPointPair>& pairs) {
  std::vector<uint32_t> ia, ib;
  for (uint32_t i = 0; i < a.points.size(); ++i)
    if (a.points[i].type == type) ia.push_back(i);
  for (uint32_t j = 0; j < b.points.size(); ++j)
    if (b.points[j].type == type) ib.push_back(j);
  if (ia.empty() && ib.empty()) return 1;
  if (ia.empty() || ib.empty()) return 0;
  const auto n1 = static_cast<uint32_t>(ia.size()), n2 = static_cast<uint32_t>(ib.size());
  std::vector<double> sim(static_cast<size_t>(n1) * n2);
  for (uint32_t i = 0; i < n1; ++i)
    for (uint32_t j = 0; j < n2; ++j)
      sim[static_cast<size_t>(i) * n2 + j] = 1 - mlsd_point_distance(a.points[ia[i]], b.points[ib[j]], w_t);
  const Assignment m = max_weight_matching(sim.data(), n1, n2);
  const double larger = std::max(n1, n2);
  for (uint32_t i = 0; i < n1; ++i) {
    if (m.row_to_col[i] == UINT32_MAX) continue;
    const double d = 1 - sim[static_cast<size_t>(i) * n2 + m.row_to_col[i]];
    pairs.push_back({ia[i], ib[m.row_to_col[i]], d, weight / larger});
  }
  return std::min(1.0, std::max(0.0, m.cost / larger));  // Eq. 4.10
}

// A total order on signatures, so that (a, b) and (b, a) run the same arithmetic and the distance
// is symmetric to the last bit.
bool precedes(const MlsdSignature& a, const MlsdSignature& b) {
  if (a.points.size() != b.points.size()) return a.points.size() < b.points.size();
  for (size_t i = 0; i < a.points.size(); ++i) {
    const MlsdPoint &p = a.points[i], &q = b.points[i];
    if (p.type != q.type) return p.type < q.type;
    if (p.geodesic_sum != q.geodesic_sum) return p.geodesic_sum < q.geodesic_sum;
    if (p.curvature != q.curvature) return p.curvature < q.curvature;
  }
  return false;
}

}  // namespace

void check_mlsd_distance_options(const MlsdDistanceOptions& o) {
  if (!(o.w_t >= 0 && o.w_t <= 1)) fail(ErrorCode::kInvalidArgument, "MLSD distance: w_t must be in [0, 1]");
  if (!(o.w_s >= 0 && o.w_s <= 1)) fail(ErrorCode::kInvalidArgument, "MLSD distance: w_s must be in [0, 1]");
}

double mlsd_point_distance(const MlsdPoint& a, const MlsdPoint& b, double w_t) {
  double l2 = 0;
  for (int i = 0; i < kHistogramBands; ++i) {
    const double d = a.curvature[i] - b.curvature[i];
    l2 += d * d;
  }
  const double dist = w_t * std::abs(a.geodesic_sum - b.geodesic_sum) + (1 - w_t) * std::sqrt(l2) / std::sqrt(2.0);
  if (!std::isfinite(dist)) fail(ErrorCode::kInvalidArgument, "MLSD distance: a point holds a non-finite value");
  return dist;
}

MlsdMatch mlsd_match(const MlsdSignature& a, const MlsdSignature& b, const MlsdDistanceOptions& options) {
  check_mlsd_distance_options(options);
  check_signature(a);
  check_signature(b);
  if (precedes(b, a)) {
    MlsdMatch m = mlsd_match(b, a, options);
    for (MlsdPointPair& p : m.pairs) std::swap(p.a, p.b);
    std::stable_sort(m.pairs.begin(), m.pairs.end(), [&](const MlsdPointPair& x, const MlsdPointPair& y) {
      return a.points[x.a].type != a.points[y.a].type ? a.points[x.a].type < a.points[y.a].type : x.a < y.a;
    });
    return m;
  }
  MlsdMatch m;
  m.similarity_maxima = set_similarity(a, b, MlsdPointType::kMaximum, options.w_t, 1 - options.w_s, m.pairs);
  m.similarity_saddles = set_similarity(a, b, MlsdPointType::kSaddle, options.w_t, options.w_s, m.pairs);
  const double sim = options.w_s * m.similarity_saddles + (1 - options.w_s) * m.similarity_maxima;  // Eq. 4.11
  m.distance = std::min(1.0, std::max(0.0, 1 - sim));
  return m;
}

double mlsd_distance(const MlsdSignature& a, const MlsdSignature& b, const MlsdDistanceOptions& options) {
  return mlsd_match(a, b, options).distance;
}

}  // namespace topomatch
