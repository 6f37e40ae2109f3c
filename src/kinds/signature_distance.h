// The distance between two signatures of one kind, and the correspondence behind it, through the
// kind's entry (kinds/kind_table.h). For BDLA (thesis Sec. 5.4.2) it is the Earth Mover's Distance
// between the feature sets, with the features' effective areas as masses and Eq. 5.18 as the ground
// distance: both carry total mass 1 and the ground distance is a norm, so it is a metric.
#pragma once

#include "match/emd.h"
#include "match/graph_kernel.h"
#include "match/ground_distance.h"
#include "match/mlsd_distance.h"
#include "match/reeb_distance.h"
#include "match/string_distance.h"
#include "signature/heat_kernel.h"
#include "signature/signature.h"

#include <vector>

namespace topomatch {

struct SignatureMatch {
  double distance = 0;
  std::vector<EmdFlow> flow;  // feature of a -> feature of b, with the mass moved
  std::vector<double> cost;   // ground distance of each flow entry
};

// kFused: (EMD(BDLA features) + strings_weight * (Hong & Kim's string distance)) * (heat kernel
// distance ^ heat_exponent) when both signatures have a heat part (described since format version
// 2), the sum alone when neither has one: the topological features say which parts match, the heat
// kernel how the whole diffuses, and the product ranks a shape first only when both agree, whatever
// the two distances' scales. The string distance is not a metric, so neither is the fused distance:
// the index refuses the kind. A fused signature with a heat part and one without (an older file),
// or with a heat part of another format version, cannot be compared (Error(kInvalidArgument)):
// re-describe the older one. Two meshes with equal heat descriptors are at distance 0 whatever their
// features. How the defaults were chosen, in-sample and held out: docs/KINDS.md ("BDLA + strings +
// heat") and docs/HELD_OUT.md.
struct FusedDistanceOptions {
  double strings_weight = 0.4;  // finite, >= 0
  double heat_exponent = 0.5;   // finite, >= 0; 0 leaves the heat part out
};

// Throws Error(kInvalidArgument) for a negative or non-finite strings_weight or heat_exponent.
void check_fused_distance_options(const FusedDistanceOptions& options);

// The options of every kind's distance, so that one struct goes wherever a distance is taken
// (each field is read only for its own kind). Converts from the BDLA ground distance alone, which is
// what most callers set.
struct DistanceOptions {
  GroundDistanceOptions bdla;     // kBdla: Eq. 5.18's weights
  MlsdDistanceOptions mlsd;       // kMlsd: Eq. 4.11's W_t, W_s
  StringDistanceOptions strings;  // kStrings: Eq. 4's alpha
  ReebDistanceOptions reeb;       // kReeb: the area/length weight of sim
  FusedDistanceOptions fused;     // kFused: the strings term's weight (bdla and strings as above)
  HeatDistanceOptions heat;       // kHeat and kFused's heat part: the spectrum's weight
  GraphKernelOptions treesha;     // kTreeSha: the graph kernel's Gaussian widths
  DistanceOptions() = default;
  DistanceOptions(const GroundDistanceOptions& ground) : bdla(ground) {}  // NOLINT: implicit on purpose
};

// Throws Error(kInvalidArgument) when any kind's options are invalid (each kind's check_* function).
void check_distance_options(const DistanceOptions& options);

// Dispatches on the kind: kBdla the EMD above (options.bdla; reuses solver's buffers when given,
// one solver per thread), kD2 the L1 distance of the histograms (d2_distribution.h, a metric),
// kMlsd 1 - Eq. 4.11 (mlsd_distance.h), kStrings Hong & Kim's Hungarian matching of the strings
// (string_distance.h), kReeb 1 - Hilaga's SIM (reeb_distance.h), kHeat the mean absolute
// difference of the log HKS quantiles plus heat.spectrum_weight times the spectra's ShapeDNA
// distance (heat_kernel.h, a metric), kFused the BDLA EMD plus
// fused.strings_weight times the string distance, times the heat distance ^ fused.heat_exponent
// when both have a heat part, each with its field of options.
// Throws Error(kInvalidArgument) when the two kinds differ ("cannot compare a D2 signature with a
// BDLA signature") or a signature is empty.
double signature_distance(const Signature& a, const Signature& b, const DistanceOptions& options = {},
                          EmdSolver* solver = nullptr);

// The distance and the correspondence that realises it, largest masses first. kMlsd: one flow
// entry per matched pair of points (from/to index a.points/b.points, mass = the pair's share of
// the distance's weight (W_s or 1 - W_s over the larger set's size), cost = Eq. 4.7's Dist_tp).
// Entries: maxima pairs, then saddle pairs. kStrings: one entry per assigned pair of real strings
// (from/to index a.strings/b.strings, by from), mass = 1 / max(m, n) (its share of the mean),
// cost = Eq. 3; the padded assignments of Eq. 5 are not listed, so when m != n the distance is
// sum(mass * cost) plus the padded entries' share. kReeb: one entry per matched pair of
// finest-level nodes of the a-led matching (from/to index a.reeb.levels[R].nodes / b's, mass =
// sim(m, n) / (R + 1), the pair's part of SIM(a, b), cost = w |a(m) - a(n)| + (1 - w) |l(m) - l(n)|),
// largest masses first; the coarser levels' pairs are not listed. kFused: the BDLA features' EMD
// flow and costs (their sum of mass * cost is the EMD term, before the heat factor) with the fused distance; the
// strings' pairs are signature_match of the two strings parts. kD2 and kHeat have no correspondence:
// Error(kInvalidArgument).
SignatureMatch signature_match(const Signature& a, const Signature& b, const DistanceOptions& options = {});

// "BDLA", "D2", "MLSD", "strings", "MRG", "fused", "heat" (or "unknown") for messages.
const char* signature_kind_name(SignatureKind kind);

}  // namespace topomatch
