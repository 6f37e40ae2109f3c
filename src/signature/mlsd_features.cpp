#include "signature/mlsd_features.h"

#include "core/error.h"
#include "geodesic/farthest_pair.h"
#include "geodesic/surface_centre.h"
#include "geometry/curvature.h"
#include "geometry/measures.h"
#include "mesh/topology.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace topomatch {
namespace {

// Eq. 4.3-4.6 for the point whose distance field is g (+inf off its component).
std::array<double, kHistogramBands> curvature_distribution(const std::vector<double>& g,
                                                           const std::vector<double>& curvature_mass,
                                                           const std::vector<double>& area) {
  double c = 0;  // Eq. 4.3
  for (double x : g)
    if (std::isfinite(x)) c = std::max(c, x);
  std::array<double, kHistogramBands> v{}, a{};
  double total_v = 0, total_a = 0;
  for (size_t q = 0; q < g.size(); ++q) {
    if (!std::isfinite(g[q])) continue;
    int band = c > 0 ? static_cast<int>(kHistogramBands * (g[q] / c)) : 0;  // Eq. 4.4
    band = std::min(std::max(band, 0), kHistogramBands - 1);
    v[band] += curvature_mass[q];  // Eq. 4.6, area-weighted
    a[band] += area[q];
    total_v += curvature_mass[q];
    total_a += area[q];
  }
  if (total_v > 0) {
    for (double& x : v) x /= total_v;
  } else if (total_a > 0) {
    for (int i = 0; i < kHistogramBands; ++i) v[i] = a[i] / total_a;
  } else {
    v[0] = 1;  // a component without area: everything in the first band
  }
  return v;
}

// The live nodes after removing branches shorter than min_length: a maximum whose sweep distance
// exceeds its parent saddle's by less than that is dropped; a split saddle left with one live
// branch is dropped too, and one left with none becomes the maximum of the short protrusion it
// now ends. Repeated until nothing changes; the source and merge saddles are kept.
std::vector<CriticalNode> prune_short_branches(const LevelSetDiagram& d, double min_length) {
  const size_t k = d.nodes.size();
  std::vector<CriticalNode> nodes = d.nodes;
  std::vector<char> alive(k, 1);
  auto live_parent = [&](size_t i) {
    uint32_t p = nodes[i].parent;
    while (p != kInvalidIndex && !alive[p]) p = nodes[p].parent;
    return p;
  };
  for (bool changed = min_length > 0; changed;) {
    changed = false;
    for (size_t i = 0; i < k; ++i) {
      if (!alive[i] || nodes[i].kind != CriticalKind::kMaximum) continue;
      const uint32_t p = live_parent(i);
      if (p != kInvalidIndex && nodes[p].kind == CriticalKind::kSaddle &&
          nodes[i].distance - nodes[p].distance < min_length) {
        alive[i] = 0;
        changed = true;
      }
    }
    std::vector<uint32_t> children(k, 0);
    for (size_t i = 0; i < k; ++i)
      if (alive[i]) {
        const uint32_t p = live_parent(i);
        if (p != kInvalidIndex) ++children[p];
      }
    for (size_t i = 0; i < k; ++i) {
      if (!alive[i] || nodes[i].kind != CriticalKind::kSaddle || children[i] >= 2) continue;
      if (children[i] == 1) {
        alive[i] = 0;
      } else {
        nodes[i].kind = CriticalKind::kMaximum;
      }
      changed = true;
    }
  }
  std::vector<CriticalNode> out;
  for (size_t i = 0; i < k; ++i)
    if (alive[i]) out.push_back(nodes[i]);
  return out;
}

}  // namespace

void check_mlsd_feature_options(const MlsdFeatureOptions& o, const char* prefix) {
  const std::string p = prefix;
  if (!(o.min_branch_fraction >= 0 && o.min_branch_fraction < 1))
    fail(ErrorCode::kInvalidArgument, p + "min_branch_fraction must be in [0, 1)");
  if (o.centre_samples < 1 || o.centre_samples > kMaxMlsdCentreSamples)
    fail(ErrorCode::kInvalidArgument,
         p + "centre_samples must be in [1, " + std::to_string(kMaxMlsdCentreSamples) + "]");
  if (o.max_points == 0) fail(ErrorCode::kInvalidArgument, p + "max_points must be at least 1");
  if (o.lsd.distance_field) fail(ErrorCode::kInvalidArgument, p + "lsd.distance_field must not be set");
}

MlsdSignature mlsd_signature(const SurfaceMesh& mesh, const MlsdFeatureOptions& options) {
  check_mlsd_feature_options(options);
  if (mesh.n_faces() == 0) fail(ErrorCode::kEmptyMesh, "MLSD: the mesh has no faces");
  const std::vector<double> area = vertex_areas(mesh);
  const uint32_t n = mesh.n_vertices();

  // The component of largest area (ties: the lower label), swept from its lowest vertex.
  const VertexComponents comps = vertex_components(mesh);
  std::vector<double> comp_area(comps.count, 0.0);
  std::vector<uint32_t> comp_first(comps.count, kInvalidIndex);
  for (uint32_t v = 0; v < n; ++v) {
    comp_area[comps.label[v]] += area[v];
    comp_first[comps.label[v]] = std::min(comp_first[comps.label[v]], v);
  }
  uint32_t best = 0;
  for (uint32_t c = 1; c < comps.count; ++c)
    if (comp_area[c] > comp_area[best]) best = c;
  if (comps.count == 0 || !(comp_area[best] > 0) || !std::isfinite(comp_area[best]))
    fail(ErrorCode::kEmptyMesh, "MLSD: the mesh has no area");

  IntegralGeodesicOptions integral;
  integral.solver = options.distances;
  IntegralGeodesicSolver solver(mesh, integral);

  // Sec. 4.2.1.2: the sweep starts at an end of the diameter. Which end the two-sweep heuristic
  // returns first flips under a rotation (measured on TOSCA: cat0, dog0, david0), so the source is
  // the end with the larger G (the more extreme one; ties: the lower vertex index).
  const FarthestPair diameter = farthest_pair(mesh, Vertex(comp_first[best]));
  const double g_a = solver.evaluate(diameter.a), g_b = solver.evaluate(diameter.b);
  const bool a_first = g_a > g_b || (g_a == g_b && diameter.a.idx <= diameter.b.idx);
  const Vertex source = a_first ? diameter.a : diameter.b;
  const LevelSetDiagram lsd = modified_level_set_diagram(mesh, source, options.lsd);
  double sweep_length = 0;
  for (double x : lsd.distance)
    if (std::isfinite(x)) sweep_length = std::max(sweep_length, x);
  const std::vector<CriticalNode> nodes = prune_short_branches(lsd, options.min_branch_fraction * sweep_length);
  if (nodes.size() > options.max_points)
    fail(ErrorCode::kLimitExceeded, "MLSD: the diagram has " + std::to_string(nodes.size()) + " points, more than " +
                                        std::to_string(options.max_points));

  const std::vector<double> k_norm = normalized_gaussian_curvature(mesh);  // Eq. 4.5
  std::vector<double> curvature_mass(n);
  for (uint32_t v = 0; v < n; ++v) curvature_mass[v] = k_norm[v] * area[v];

  MlsdSignature s;
  std::vector<double> g_raw;
  for (const MlsdPointType type : {MlsdPointType::kMaximum, MlsdPointType::kSaddle}) {
    for (const CriticalNode& node : nodes) {
      const bool is_max = node.kind == CriticalKind::kSource || node.kind == CriticalKind::kMaximum;
      if (is_max != (type == MlsdPointType::kMaximum)) continue;
      MlsdPoint p;
      p.type = type;
      p.vertex = node.vertex;
      const Vec3& x = mesh.position(Vertex(node.vertex));
      p.position = {x.x(), x.y(), x.z()};
      g_raw.push_back(solver.evaluate(Vertex(node.vertex)));  // Eq. 4.1
      p.curvature = curvature_distribution(solver.last_distances(), curvature_mass, area);
      s.points.push_back(p);
    }
  }
  // Eq. 4.2 with the approximate extremes described in the header.
  SurfaceCentreOptions centre;
  centre.integral = integral;
  centre.component = source;
  double g_min = sampled_surface_centre(solver, mesh, centre, options.centre_samples).integral_geodesic;
  double g_max = std::max(g_a, g_b);
  for (double g : g_raw) {
    g_min = std::min(g_min, g);
    g_max = std::max(g_max, g);
  }
  for (size_t i = 0; i < s.points.size(); ++i)
    s.points[i].geodesic_sum = normalized_integral_geodesic(g_raw[i], g_min, g_max);
  return s;
}

}  // namespace topomatch
