// Hong & Kim's matching (seed 001, Sec. 3.3) between two signatures of topological strings.
//
//   Eq. 3  Dis(p, q), with p the longer string (len(p) >= len(q); equal lengths: no tail):
//            ( sum_{k=1..len q} |p[k] - q[k]|
//            + sum_{l=len q+1..len p} |p[l] - q[len q]| / w_{l - len q} ) / len(q)
//          The shorter string is extended with its last node (the one at the centre) and the
//          extended part is weighted. Our reading of the extracted formula: it is printed with
//          the weight dividing the appended difference and with len(q) (not len(p)) below, and
//          we keep both as printed. Dividing by len(q) while summing len(p) terms is what makes
//          a length mismatch cost something (the prose's "penalize"); the weights let the
//          appended nodes, which come ever farther from the shorter string's end, count less.
//   Eq. 4  w_t = 1 + t alpha, t = 1 .. len(p) - len(q), alpha = 0.2 (the paper's choice).
//   Eq. 5  The m x n matrix of Dis is made square by padding: when m > n the m - n extra columns
//          of row i hold the mean of row i's n values; when n > m the extra rows of column j
//          hold the mean of column j (Fig. 7). The Hungarian method (match/hungarian.h) finds
//          the minimum assignment, and the model distance is the mean of the max(m, n)
//          assigned entries (padded ones included).
// Symmetric to the last bit (both orders run the same arithmetic), 0 for identical signatures,
// >= 0; not a metric (the padding depends on the pair).
#pragma once

#include "signature/topological_strings.h"

#include <cstdint>
#include <vector>

namespace topomatch {

struct StringDistanceOptions {
  double alpha = 0.2;  // Eq. 4 penalty slope, finite and >= 0
};

// Throws Error(kInvalidArgument) for alpha negative or not finite.
void check_string_distance_options(const StringDistanceOptions& options);

// Eq. 3-4 between two strings' SDF values (tip first). Throws Error(kInvalidArgument) for an
// empty string or a non-finite value.
double string_dissimilarity(const std::vector<double>& p, const std::vector<double>& q, double alpha = 0.2);

struct StringPair {
  uint32_t a = 0;       // index into a.strings
  uint32_t b = 0;       // index into b.strings
  double distance = 0;  // Eq. 3
};

struct StringMatch {
  double distance = 0;            // mean of the assigned entries of the padded matrix
  uint32_t size = 0;              // max(m, n): the assignment's size
  std::vector<StringPair> pairs;  // the assigned real pairs (not the padded ones), by index in a
};

// Throws Error(kInvalidArgument) when a signature is not of kind kStrings, has no strings, holds
// an empty string or a non-finite value, or for bad options.
StringMatch string_match(const StringsSignature& a, const StringsSignature& b,
                         const StringDistanceOptions& options = {});
double string_distance(const StringsSignature& a, const StringsSignature& b, const StringDistanceOptions& options = {});

}  // namespace topomatch
