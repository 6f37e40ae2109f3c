// The multiresolution Reeb graph signature (Hilaga et al. 2001; the MRG the thesis's chapter 6
// compares BDLA with): mu = the integral geodesic normalised as Hilaga does,
// (G - G_min) / (G_max - G_min) over the whole mesh, from G approximated at every vertex by
// farthest-point base vertices weighted by their Voronoi cell areas (sampled_integral_geodesic.h,
// Hilaga's own approximation), then the graph of mu at resolutions 0..R (reeb_graph.h).
#pragma once

#include "geodesic/sampled_integral_geodesic.h"
#include "mesh/surface_mesh.h"
#include "signature/signature.h"
#include "topology/reeb_graph.h"

#include <vector>

namespace topomatch {

struct MrgFeatureOptions {
  ReebGraphOptions graph;                   // R (2^R intervals at the finest level)
  SampledIntegralGeodesicOptions integral;  // base vertex count (Hilaga: about 150), cancellation
};

// mu per vertex, in [0, 1]. Throws Error(kEmptyMesh) for a mesh without vertices.
std::vector<double> mrg_mu(const SurfaceMesh& mesh, const MrgFeatureOptions& options = {});

// The MRG kind's payload: the multiresolution Reeb graph, levels 0..R.
struct MrgSignature {
  static constexpr SignatureKind kKind = SignatureKind::kReeb;
  ReebGraph reeb;
};

// The MRG signature, the finest level's values rounded as the saved form keeps them
// (call quantize_signature as describe does). Throws what mrg_mu and multiresolution_reeb_graph
// throw, and Error(kInvalidArgument) for zero base vertices.
MrgSignature mrg_signature(const SurfaceMesh& mesh, const MrgFeatureOptions& options = {});

}  // namespace topomatch
