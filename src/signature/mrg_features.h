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

// Each base vertex is one field over the mesh, kept as floats (4 B per base and vertex) until the
// cells are known: the cap bounds a call's work and memory.
constexpr uint32_t kMaxMrgBaseVertices = 65536;

struct MrgFeatureOptions {
  ReebGraphOptions graph;                   // R (2^R intervals at the finest level), [1, kMaxReebResolution]
  SampledIntegralGeodesicOptions integral;  // base vertices (Hilaga: about 150), [1, kMaxMrgBaseVertices]; cancellation
};

// Throws Error(kInvalidArgument) for an option out of range, with the message prefix + the field +
// " must be ...": graph.resolution (named resolution) outside [1, kMaxReebResolution],
// integral.base_vertices (named base_vertices) outside [1, kMaxMrgBaseVertices]. The C ABI checks
// its MRG fields with it, under their own names.
void check_mrg_feature_options(const MrgFeatureOptions& options, const char* prefix = "mrg: ");

// mu per vertex, in [0, 1]. Throws Error(kEmptyMesh) for a mesh without vertices.
std::vector<double> mrg_mu(const SurfaceMesh& mesh, const MrgFeatureOptions& options = {});

// The MRG kind's payload: the multiresolution Reeb graph, levels 0..R.
struct MrgSignature {
  static constexpr SignatureKind kKind = SignatureKind::kReeb;
  ReebGraph reeb;
};

// The MRG signature, the finest level's values rounded as the saved form keeps them
// (call quantize_signature as describe does). Throws what check_mrg_feature_options throws, before
// any work, Error(kEmptyMesh) for a mesh without faces, and what mrg_mu and
// multiresolution_reeb_graph throw.
MrgSignature mrg_signature(const SurfaceMesh& mesh, const MrgFeatureOptions& options = {});

}  // namespace topomatch
