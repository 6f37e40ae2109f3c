// The thesis's per-feature geometry (Sec. 5.3): one feature per topological point (protrusion
// tip z) and per topological ring (region boundary R) of a Bi-Directional LSD Analysis, each with
// its effective area as EMD weight (Sec. 5.3.2.1), its normalised geodesic sum (Eq. 5.10-5.11)
// and the K / A / H 20-band histograms of curvature, area and component spread, banded by the
// geodesic distance from the point (g_v) or the ring (g_vs) over [0, c(U)] (Eq. 5.12-5.17,
// reusing the banding of Eq. 4.3-4.4 and the curvature normalisation of Eq. 4.5).
//
// Invariant to rotation, translation and uniform scale (distances enter only as ratios to c(U),
// areas as fractions of the total, curvature on the mesh scaled to unit area), weighted by
// vertex area rather than vertex counts (re-tessellation), and deterministic (every sum runs in
// vertex-index order).
#pragma once

#include <functional>

#include "geodesic/integral_geodesic.h"
#include "geodesic/surface_centre.h"
#include "mesh/surface_mesh.h"
#include "signature/signature.h"
#include "topology/bidirectional_analysis.h"

namespace topomatch {

// How the per-component averages of one band are combined into the band's K or H value.
enum class ComponentWeighting {
  // Mean over the band's components whose area is at least min_component_fraction of the band:
  // a leg counts as much as the torso in the same band, which is what the thesis's
  // depth-first search adds (with area weights the split would change nothing for K).
  kUniform,
  // Area-weighted mean over all components (K then equals the band's area-weighted average).
  kArea,
};

// Where Eq. 4.5's normalisation 1 - 1/(1+|K|) is applied.
enum class CurvatureAveraging {
  // To the component's area-weighted mean of K (our reading of Eq. 5.12): the mean is the
  // component's total angle deficit over its area, which is stable under re-tessellation.
  kNormalizeMean,
  // Per vertex, then area-averaged (Eq. 4.5 then Eq. 4.6 of chapter 4, averaged instead of summed).
  kMeanOfNormalized,
};

struct BdlaFeatureOptions {
  // Distance fields for banding and for G(U): the edge graph (about 1.5 ms per field at 10k
  // vertices), fast marching (~2.5x slower) or the heat method (one factorisation, then ~1.2x).
  // On synthetic creatures at two resolutions the three give about the same re-tessellation
  // differences (mean matched-feature Eq. 5.18 distance 0.007-0.015), so the fastest is default.
  GeodesicSolver distances = GeodesicSolver::kDijkstra;
  HeatMethodOptions heat;
  SurfaceCentreOptions centre;  // the surface centre o of Eq. 5.10 (G_min)
  // 0: the thesis's hierarchical search (~120 fields at 10k vertices); n > 0: the sampled search
  // with n base vertices (sampled_surface_centre: ~n + 10 fields, within 1% of the exact minimum
  // on the real meshes tested, 3x faster), the default because the centre dominated the time.
  uint32_t centre_samples = 24;
  ComponentWeighting component_weighting = ComponentWeighting::kUniform;
  double min_component_fraction = 0.05;  // in [0, 1); kUniform only
  CurvatureAveraging curvature = CurvatureAveraging::kNormalizeMean;
  // A surface centre the caller already has (e.g. from hierarchical_surface_centre); when valid
  // the search is skipped. The search costs 70-120 full Dijkstra fields at 10k vertices, more
  // than everything else here together.
  Vertex known_centre;
  // Called before each feature's distance field; it may throw to stop (describe's cancellation).
  std::function<void()> check;
};

// The BDLA kind's payload: the weighted topological points and rings of one mesh, total weight 1.
struct BdlaSignature {
  static constexpr SignatureKind kKind = SignatureKind::kBdla;
  std::vector<BdlaFeature> features;
};

// One BdlaFeature per protrusion tip (kPoint, banded from the tip) and per non-empty ring of a
// protrusion or segment region (kRing, banded from the whole ring), in region order, the point of
// a region before its ring. Weights are the effective areas (see bdla_features.cpp for our
// reading of the lost Eq. 5.9) normalised to sum 1; features whose effective area is 0 are left
// out. When no feature remains (no region beyond the final one: a sphere, a blob) the signature
// is a single kPoint feature at the surface centre o with weight 1, banded from o, G_norm 0,
// region = the final region's index (0 when the BdlaResult has no regions at all).
// Throws Error(kEmptyMesh) for a mesh without faces or area, Error(kInvalidArgument) when the
// BdlaResult does not fit the mesh (vertex, tip or parent out of range, final region not last),
// Error(kInvalidMesh) if the heat method's factorisation fails, Error(kInvalidArgument) for an
// option out of range (known_centre included).
BdlaSignature bdla_signature(const SurfaceMesh& mesh, const BdlaResult& regions,
                             const BdlaFeatureOptions& options = {});

}  // namespace topomatch
