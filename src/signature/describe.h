// Describing a mesh: the one function that turns a SurfaceMesh into its signature, with one
// options struct covering every stage (topology, then features), and the exact quantisation the
// saved form uses applied last, so the result is byte-identical however it is stored.
#pragma once

#include "mesh/surface_mesh.h"
#include "signature/bdla_features.h"
#include "signature/signature.h"
#include "topology/bidirectional_analysis.h"

namespace topomatch {

// Four Modified LSD seeds (the farthest pair plus two by farthest-point sampling, the thesis's
// own remedy for the slicing direction, Sec. 7.2) by measurement with topomatch eval --seeds:
// NN/FT/ST/E/DCG on tosca5k .778/.642/.880/.434/.855 with 2 seeds, .852/.678/.891/.446/.877
// with 3, .864/.679/.895/.450/.877 with 4, .864/.674/.888/.446/.878 with 6; on the 11
// articulated SHREC classes .959/.686/.777/.565/.896 (2), .959/.688/.789/.571/.904 (4).
inline BdlaOptions default_describe_topology() {
  BdlaOptions o;
  o.seed_count = 4;
  return o;
}

struct DescribeOptions {
  BdlaOptions topology = default_describe_topology();  // Sec. 5.2: seeds, noise filter
  BdlaFeatureOptions features;  // Sec. 5.3: distances, histograms
};

// Thesis chapter 5: Bi-Directional LSD Analysis, then per-point and per-ring features. When
// regions_out is given it receives the partition the features came from (for visualisation).
Signature describe_mesh(const SurfaceMesh& mesh, const DescribeOptions& options = {}, BdlaResult* regions_out = nullptr);

}  // namespace topomatch
