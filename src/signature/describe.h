// Describing a mesh: the one function that turns a SurfaceMesh into its signature, with one
// options struct covering every stage (topology, then features), and the exact quantisation the
// saved form uses applied last, so the result is byte-identical however it is stored.
#pragma once

#include "mesh/surface_mesh.h"
#include "signature/bdla_features.h"
#include "signature/signature.h"
#include "topology/bidirectional_analysis.h"

namespace topomatch {

struct DescribeOptions {
  BdlaOptions topology;         // Sec. 5.2: seeds, noise filter
  BdlaFeatureOptions features;  // Sec. 5.3: distances, histograms
};

// Thesis chapter 5: Bi-Directional LSD Analysis, then per-point and per-ring features. When
// regions_out is given it receives the partition the features came from (for visualisation).
Signature describe_mesh(const SurfaceMesh& mesh, const DescribeOptions& options = {}, BdlaResult* regions_out = nullptr);

}  // namespace topomatch
