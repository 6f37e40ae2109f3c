// The distance between two models (thesis Sec. 5.4.2): the Earth Mover's Distance between their
// signatures, with the features' effective areas as masses and Eq. 5.18 as the ground distance.
// Both signatures carry total mass 1 and the ground distance is a norm, so this is a metric.
#pragma once

#include "match/emd.h"
#include "match/ground_distance.h"
#include "signature/signature.h"

#include <vector>

namespace topomatch {

struct SignatureMatch {
  double distance = 0;
  std::vector<EmdFlow> flow;  // feature of a -> feature of b, with the mass moved
  std::vector<double> cost;   // ground distance of each flow entry
};

// Reuses solver's buffers when given (one solver per thread).
double signature_distance(const Signature& a, const Signature& b, const GroundDistanceOptions& options = {},
                          EmdSolver* solver = nullptr);

// The distance and the correspondence that realises it, largest masses first.
SignatureMatch signature_match(const Signature& a, const Signature& b, const GroundDistanceOptions& options = {});

}  // namespace topomatch
