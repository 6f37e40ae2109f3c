#include "signature/mrg_features.h"

#include "core/error.h"
#include "geodesic/integral_geodesic.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace topomatch {

std::vector<double> mrg_mu(const SurfaceMesh& mesh, const MrgFeatureOptions& options) {
  const SampledIntegralGeodesic g = sampled_integral_geodesic(mesh, options.integral);
  double g_min = INFINITY, g_max = -INFINITY;
  for (double x : g.value)
    if (std::isfinite(x)) g_min = std::min(g_min, x), g_max = std::max(g_max, x);
  if (!std::isfinite(g_min)) fail(ErrorCode::kEmptyMesh, "mrg: the integral geodesic is not finite anywhere");
  std::vector<double> mu(g.value.size());
  // Hilaga's normalisation; a vertex off every field (isolated) gets the top of the range.
  for (size_t v = 0; v < mu.size(); ++v)
    mu[v] = std::isfinite(g.value[v]) ? normalized_integral_geodesic(g.value[v], g_min, g_max) : 1.0;
  return mu;
}

void check_mrg_feature_options(const MrgFeatureOptions& o, const char* prefix) {
  const std::string p = prefix;
  if (o.graph.resolution < 1 || o.graph.resolution > kMaxReebResolution)
    fail(ErrorCode::kInvalidArgument, p + "resolution must be in [1, " + std::to_string(kMaxReebResolution) + "]");
  if (o.integral.base_vertices < 1 || o.integral.base_vertices > kMaxMrgBaseVertices)
    fail(ErrorCode::kInvalidArgument, p + "base_vertices must be in [1, " + std::to_string(kMaxMrgBaseVertices) + "]");
}

MrgSignature mrg_signature(const SurfaceMesh& mesh, const MrgFeatureOptions& options) {
  check_mrg_feature_options(options);
  if (mesh.n_faces() == 0) fail(ErrorCode::kEmptyMesh, "mrg: the mesh has no faces");
  MrgSignature s;
  s.reeb = multiresolution_reeb_graph(mesh, mrg_mu(mesh, options), options.graph);
  return s;
}

}  // namespace topomatch
