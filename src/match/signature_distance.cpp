#include "match/signature_distance.h"

#include "core/error.h"
#include "match/kind_table.h"
#include "signature/d2_distribution.h"
#include "signature/heat_kernel.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace topomatch {
namespace {

void masses(const Signature& s, std::vector<double>& out) {
  out.resize(s.features.size());
  for (size_t i = 0; i < s.features.size(); ++i) out[i] = s.features[i].weight;
}

std::string with_article(SignatureKind kind) {
  return std::string(kind == SignatureKind::kMlsd || kind == SignatureKind::kReeb ? "an " : "a ") +
         signature_kind_name(kind);
}

void check_same_kind(const Signature& a, const Signature& b) {
  if (a.kind != b.kind)
    fail(ErrorCode::kInvalidArgument, std::string("cannot compare ") + with_article(a.kind) + " signature with " +
                                          with_article(b.kind) + " signature");
}

// The fused kind's term beside the EMD of its BDLA part: the weighted string distance; 0 for other kinds.
double fused_strings_term(const Signature& a, const Signature& b, const DistanceOptions& options) {
  if (a.kind != SignatureKind::kFused) return 0;
  check_fused_distance_options(options.fused);
  return options.fused.strings_weight * string_distance(a, b, options.strings);
}

// The fused kind's factor on EMD + strings term: heat distance ^ heat_exponent; 1 for other kinds
// and for two fused signatures without heat parts (format version 1).
double fused_heat_factor(const Signature& a, const Signature& b, const DistanceOptions& options) {
  if (a.kind != SignatureKind::kFused) return 1;
  const bool ha = !a.heat.empty(), hb = !b.heat.empty();
  if (!ha && !hb) return 1;
  if (ha != hb)
    fail(ErrorCode::kInvalidArgument,
         "cannot compare a fused signature with a heat part and one without (saved before format version 2): "
         "describe the older mesh again");
  if (options.fused.heat_exponent == 0) return 1;
  return std::pow(heat_kernel_distance(a, b, options.heat), options.fused.heat_exponent);
}

}  // namespace

const char* signature_kind_name(SignatureKind kind) {
  const KindEntry* k = find_kind(kind);
  return k ? k->label : "unknown";
}

void check_fused_distance_options(const FusedDistanceOptions& options) {
  if (!(options.strings_weight >= 0) || !std::isfinite(options.strings_weight))
    fail(ErrorCode::kInvalidArgument, "fused distance: strings_weight must be finite and non-negative");
  if (!(options.heat_exponent >= 0) || !std::isfinite(options.heat_exponent))
    fail(ErrorCode::kInvalidArgument, "fused distance: heat_exponent must be finite and non-negative");
}

void check_distance_options(const DistanceOptions& options) {
  check_ground_distance_options(options.bdla);
  check_mlsd_distance_options(options.mlsd);
  check_string_distance_options(options.strings);
  check_reeb_distance_options(options.reeb);
  check_fused_distance_options(options.fused);
  check_heat_distance_options(options.heat);
}

double signature_distance(const Signature& a, const Signature& b, const DistanceOptions& options, EmdSolver* solver) {
  check_same_kind(a, b);
  if (a.kind == SignatureKind::kReeb) return reeb_distance(a.reeb, b.reeb, options.reeb);
  if (a.kind == SignatureKind::kD2) return d2_distance(a.histogram, b.histogram);
  if (a.kind == SignatureKind::kHeat) return heat_kernel_distance(a, b, options.heat);
  if (a.kind == SignatureKind::kMlsd) return mlsd_distance(a, b, options.mlsd);
  if (a.kind == SignatureKind::kStrings) return string_distance(a, b, options.strings);
  const double strings_term = fused_strings_term(a, b, options);
  const double heat_factor = fused_heat_factor(a, b, options);
  if (a.features.empty() || b.features.empty()) fail(ErrorCode::kInvalidArgument, "a signature has no features");
  const std::vector<double> cost = ground_distance_matrix(a, b, options.bdla);
  std::vector<double> wa, wb;
  masses(a, wa);
  masses(b, wb);
  const auto n = static_cast<uint32_t>(wa.size()), m = static_cast<uint32_t>(wb.size());
  const double emd = solver ? solver->solve(wa.data(), n, wb.data(), m, cost.data()).distance
                            : earth_movers_distance(wa.data(), n, wb.data(), m, cost.data()).distance;
  return (emd + strings_term) * heat_factor;
}

SignatureMatch signature_match(const Signature& a, const Signature& b, const DistanceOptions& options) {
  check_same_kind(a, b);
  const ReebDistanceOptions& reeb = options.reeb;
  if (a.kind == SignatureKind::kReeb) {
    const ReebMatch m = reeb_match(a.reeb, b.reeb, reeb);
    SignatureMatch match;
    match.distance = m.distance;
    const uint32_t finest = a.reeb.resolution;
    const double levels = static_cast<double>(finest + 1);
    for (const ReebNodePair& p : m.pairs) {
      if (p.level != finest) continue;
      const ReebNode& x = a.reeb.levels[finest].nodes[p.a];
      const ReebNode& y = b.reeb.levels[finest].nodes[p.b];
      match.flow.push_back({p.a, p.b, p.similarity / levels});
      match.cost.push_back(reeb.weight * std::abs(x.area - y.area) + (1 - reeb.weight) * std::abs(x.length - y.length));
    }
    std::vector<size_t> order(match.flow.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t i, size_t j) {
      const EmdFlow &x = match.flow[i], &y = match.flow[j];
      return x.mass != y.mass ? x.mass > y.mass : x.from < y.from;
    });
    SignatureMatch sorted;
    sorted.distance = match.distance;
    for (size_t i : order) {
      sorted.flow.push_back(match.flow[i]);
      sorted.cost.push_back(match.cost[i]);
    }
    return sorted;
  }
  if (a.kind == SignatureKind::kD2 || a.kind == SignatureKind::kHeat)
    fail(ErrorCode::kInvalidArgument, std::string(a.kind == SignatureKind::kD2 ? "a D2" : "a heat") +
                                          " signature has no correspondence to match (only a distance)");
  if (a.kind == SignatureKind::kMlsd) {
    const MlsdMatch m = mlsd_match(a, b, options.mlsd);
    SignatureMatch match;
    match.distance = m.distance;
    for (const MlsdPointPair& p : m.pairs) {
      match.flow.push_back({p.a, p.b, p.share});
      match.cost.push_back(p.distance);
    }
    return match;
  }
  if (a.kind == SignatureKind::kStrings) {
    const StringMatch m = string_match(a, b, options.strings);
    SignatureMatch match;
    match.distance = m.distance;
    for (const StringPair& p : m.pairs) {
      match.flow.push_back({p.a, p.b, 1.0 / m.size});
      match.cost.push_back(p.distance);
    }
    return match;
  }
  if (a.features.empty() || b.features.empty()) fail(ErrorCode::kInvalidArgument, "a signature has no features");
  const std::vector<double> cost = ground_distance_matrix(a, b, options.bdla);
  std::vector<double> wa, wb;
  masses(a, wa);
  masses(b, wb);
  EmdOptions o;
  o.compute_flow = true;
  const uint32_t m = static_cast<uint32_t>(wb.size());
  EmdResult r = earth_movers_distance(wa.data(), static_cast<uint32_t>(wa.size()), wb.data(), m, cost.data(), o);
  SignatureMatch match;
  match.distance = (r.distance + fused_strings_term(a, b, options)) * fused_heat_factor(a, b, options);
  match.flow = std::move(r.flow);
  std::stable_sort(match.flow.begin(), match.flow.end(), [](const EmdFlow& x, const EmdFlow& y) {
    return x.mass != y.mass ? x.mass > y.mass : (x.from != y.from ? x.from < y.from : x.to < y.to);
  });
  match.cost.reserve(match.flow.size());
  for (const EmdFlow& f : match.flow) match.cost.push_back(cost[static_cast<size_t>(f.from) * m + f.to]);
  return match;
}

}  // namespace topomatch
