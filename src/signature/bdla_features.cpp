#include "signature/bdla_features.h"

#include "core/error.h"
#include "geodesic/dijkstra.h"
#include "geodesic/fast_marching.h"
#include "geodesic/heat_method.h"
#include "geometry/curvature.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

namespace topomatch {
namespace {

constexpr uint8_t kUnreached = 0xff;

// Per-vertex quantities computed once per mesh.
struct VertexData {
  std::vector<double> area;       // mixed Voronoi area as a fraction of the total (sums to 1)
  std::vector<double> curvature;  // kNormalizeMean: angle deficit K * A_mixed (scale-free);
                                  // kMeanOfNormalized: Eq. 4.5 on the unit-area mesh
};

// Scratch reused across features, so a feature allocates nothing after the first.
struct Scratch {
  std::vector<uint8_t> band;
  std::vector<uint32_t> component;
  std::vector<uint32_t> stack;
  struct Component {
    uint8_t band = 0;
    double area = 0;
    double curvature = 0;  // area-weighted sum
    Vec3 moment = Vec3::Zero();
    double spread = 0;  // area-weighted sum of |t - CM|
  };
  std::vector<Component> components;
};

VertexData vertex_data(const SurfaceMesh& mesh, CurvatureAveraging averaging) {
  VertexData data;
  data.area = mixed_voronoi_areas(mesh);
  double total = 0;
  for (double a : data.area) total += a;
  if (!(total > 0) || !std::isfinite(total)) fail(ErrorCode::kEmptyMesh, "bdla features: mesh has no area");
  if (averaging == CurvatureAveraging::kNormalizeMean) {
    data.curvature = gaussian_curvature(mesh);
    for (size_t v = 0; v < data.curvature.size(); ++v) {
      const double deficit = data.curvature[v] * data.area[v];  // K times A_mixed: the angle deficit
      data.curvature[v] = std::isfinite(deficit) ? deficit : 0.0;
    }
  } else {
    data.curvature = normalized_gaussian_curvature(mesh);
    for (double& k : data.curvature)
      if (!std::isfinite(k)) k = 0.0;
  }
  for (double& a : data.area) a /= total;
  return data;
}

// Integral geodesic of a field (Eq. 4.1 with area fractions; unreached vertices left out).
// Eq. 5.10 is garbled: we read G(U) as the integral of the distance from U, g_v(z, q) for a
// point and g_vs(R, q) for a ring (the same field that bands U's histograms, so it costs
// nothing extra). For a small ring this is G at the ring's place, as for a point there; a large
// ring (a waist) splits the body and its G can fall below G(o), which Eq. 5.11's clamp then
// maps to 0, "central". The thesis's ancestor point w of a ring is not needed by this reading.
double geodesic_sum(const std::vector<double>& distance, const std::vector<double>& area) {
  double sum = 0;
  for (size_t v = 0; v < distance.size(); ++v)
    if (std::isfinite(distance[v])) sum += distance[v] * area[v];
  return sum;
}

// Eq. 5.12-5.17 (reconstructed): bands of g over [0, c(U)] (Eq. 4.3-4.4), A = area fraction per
// band, and per band the edge-connected components (the thesis's depth-first search), each with
// its area-weighted normalised curvature NC (Eq. 5.12) and average distance AD to its centre of
// mass; K and H combine the components' NC and AD / c(U) (ComponentWeighting).
void describe(const SurfaceMesh& mesh, const std::vector<double>& distance, const VertexData& data,
              const BdlaFeatureOptions& options, Scratch& s, BdlaFeature& f) {
  const uint32_t n = mesh.n_vertices();
  const auto& offsets = mesh.adjacency_offsets();
  const auto& targets = mesh.adjacency_targets();
  const auto& position = mesh.positions();

  double c = 0;  // Eq. 4.3: c(U), the largest distance reached
  for (uint32_t v = 0; v < n; ++v)
    if (std::isfinite(distance[v])) c = std::max(c, distance[v]);

  s.band.assign(n, kUnreached);
  f.a.fill(0.0);
  f.k.fill(0.0);
  f.h.fill(0.0);
  double reached_area = 0;
  for (uint32_t v = 0; v < n; ++v) {
    const double d = distance[v];
    if (!std::isfinite(d)) continue;
    // Eq. 4.4: band i holds (i-1)/n c <= g < i/n c; the farthest vertex joins the last band.
    int b = c > 0 ? static_cast<int>(std::floor(kHistogramBands * (d / c))) : 0;
    b = std::min(std::max(b, 0), kHistogramBands - 1);
    s.band[v] = static_cast<uint8_t>(b);
    f.a[static_cast<size_t>(b)] += data.area[v];
    reached_area += data.area[v];
  }

  // Components of each band, grown from the lowest unlabelled vertex index (deterministic).
  s.component.assign(n, kInvalidIndex);
  s.components.clear();
  for (uint32_t seed = 0; seed < n; ++seed) {
    if (s.band[seed] == kUnreached || s.component[seed] != kInvalidIndex) continue;
    const uint32_t id = static_cast<uint32_t>(s.components.size());
    Scratch::Component comp;
    comp.band = s.band[seed];
    s.stack.clear();
    s.stack.push_back(seed);
    s.component[seed] = id;
    while (!s.stack.empty()) {
      const uint32_t v = s.stack.back();
      s.stack.pop_back();
      comp.area += data.area[v];
      comp.curvature += data.area[v] * data.curvature[v];
      comp.moment += data.area[v] * position[v];
      for (uint32_t e = offsets[v]; e < offsets[v + 1]; ++e) {
        const uint32_t w = targets[e];
        if (s.band[w] == comp.band && s.component[w] == kInvalidIndex) {
          s.component[w] = id;
          s.stack.push_back(w);
        }
      }
    }
    s.components.push_back(comp);
  }
  // Second pass: the spread about each component's centre of mass (AD's numerator).
  for (auto& comp : s.components)
    if (comp.area > 0) comp.moment /= comp.area;
  for (uint32_t v = 0; v < n; ++v) {
    if (s.band[v] == kUnreached) continue;
    auto& comp = s.components[s.component[v]];
    comp.spread += data.area[v] * (position[v] - comp.moment).norm();
  }

  std::array<double, kHistogramBands> weight{}, area_k{}, area_h{};
  for (const auto& comp : s.components) {
    if (!(comp.area > 0)) continue;
    const size_t b = comp.band;
    double nc;
    if (options.curvature == CurvatureAveraging::kNormalizeMean) {
      // Eq. 5.12 + Eq. 4.5: the component's mean K on the unit-area mesh is its angle deficit
      // over its area fraction.
      nc = 1.0 - 1.0 / (1.0 + std::abs(comp.curvature / comp.area));
    } else {
      nc = comp.curvature / comp.area;
    }
    const double ad = c > 0 ? std::min(1.0, (comp.spread / comp.area) / c) : 0.0;
    area_k[b] += comp.area * nc;  // the area-weighted fallback for a band of only tiny components
    area_h[b] += comp.area * ad;
    double w;
    if (options.component_weighting == ComponentWeighting::kUniform) {
      if (comp.area < options.min_component_fraction * f.a[b]) continue;
      w = 1.0;
    } else {
      w = comp.area;
    }
    weight[b] += w;
    f.k[b] += w * nc;
    f.h[b] += w * ad;
  }
  for (size_t b = 0; b < static_cast<size_t>(kHistogramBands); ++b) {
    if (weight[b] > 0) {
      f.k[b] = std::min(1.0, std::max(0.0, f.k[b] / weight[b]));
      f.h[b] = std::min(1.0, std::max(0.0, f.h[b] / weight[b]));
    } else if (f.a[b] > 0) {
      f.k[b] = std::min(1.0, std::max(0.0, area_k[b] / f.a[b]));
      f.h[b] = std::min(1.0, std::max(0.0, area_h[b] / f.a[b]));
    } else {
      f.k[b] = 0.0;
      f.h[b] = 0.0;
    }
    if (reached_area > 0) f.a[b] /= reached_area;
  }
  if (!(reached_area > 0)) f.a[0] = 1.0;  // a source on an isolated vertex: all (no) area at distance 0
  f.geodesic_sum = geodesic_sum(distance, data.area);  // raw G(U); normalised by the caller
}

void check_regions(const SurfaceMesh& mesh, const BdlaResult& bdla) {
  const uint32_t n = mesh.n_vertices();
  const size_t count = bdla.regions.size();
  if (count == 0) return;
  if (bdla.regions.back().kind != RegionKind::kFinal)
    fail(ErrorCode::kInvalidArgument, "bdla features: the last region is not the final region");
  for (size_t r = 0; r < count; ++r) {
    const BoundedRegion& region = bdla.regions[r];
    const std::string where = "bdla features: region " + std::to_string(r) + ": ";
    if (region.kind != RegionKind::kProtrusion && region.kind != RegionKind::kSegment &&
        region.kind != RegionKind::kFinal)
      fail(ErrorCode::kInvalidArgument, where + "unknown kind");
    if (region.kind == RegionKind::kFinal && r + 1 != count)
      fail(ErrorCode::kInvalidArgument, where + "final region before the end");
    for (uint32_t v : region.vertices)
      if (v >= n) fail(ErrorCode::kInvalidArgument, where + "vertex out of range");
    for (uint32_t v : region.ring)
      if (v >= n) fail(ErrorCode::kInvalidArgument, where + "ring vertex out of range");
    if (region.tip != kInvalidIndex && region.tip >= n)
      fail(ErrorCode::kInvalidArgument, where + "tip out of range");
    if (region.parent != kInvalidIndex && (region.parent >= count || region.parent == r))
      fail(ErrorCode::kInvalidArgument, where + "parent out of range");
  }
}

struct PendingFeature {
  BdlaFeature feature;
  std::vector<Vertex> sources;
};

}  // namespace

BdlaSignature bdla_signature(const SurfaceMesh& mesh, const BdlaResult& bdla, const BdlaFeatureOptions& options) {
  if (mesh.n_vertices() == 0 || mesh.n_faces() == 0) fail(ErrorCode::kEmptyMesh, "bdla features: empty mesh");
  if (!(options.min_component_fraction >= 0 && options.min_component_fraction < 1))
    fail(ErrorCode::kInvalidArgument, "bdla features: min_component_fraction must be in [0, 1)");
  if (options.distances != GeodesicSolver::kDijkstra && options.distances != GeodesicSolver::kHeatMethod &&
      options.distances != GeodesicSolver::kFastMarching)
    fail(ErrorCode::kInvalidArgument, "bdla features: unknown distance solver");
  if (options.component_weighting != ComponentWeighting::kUniform &&
      options.component_weighting != ComponentWeighting::kArea)
    fail(ErrorCode::kInvalidArgument, "bdla features: unknown component weighting");
  if (options.curvature != CurvatureAveraging::kNormalizeMean &&
      options.curvature != CurvatureAveraging::kMeanOfNormalized)
    fail(ErrorCode::kInvalidArgument, "bdla features: unknown curvature averaging");
  if (options.known_centre.is_valid() && options.known_centre.idx >= mesh.n_vertices())
    fail(ErrorCode::kInvalidArgument, "bdla features: known_centre out of range");
  check_regions(mesh, bdla);

  const VertexData data = vertex_data(mesh, options.curvature);
  const auto& regions = bdla.regions;
  const size_t count = regions.size();
  const uint32_t final_region = count > 0 ? static_cast<uint32_t>(count - 1) : 0;

  // Effective area (Sec. 5.3.2.1; Eq. 5.9 is lost, this is our reading of the prose). Every
  // bounded region shares its area equally among the features on it: its own tip (a protrusion
  // region), its own ring (the boundary toward its parent), and the rings of its children (the
  // "children share"; children are the regions whose parent it is, or the final region for a
  // region with no parent). A ring therefore collects a share from its own region and a share
  // from its parent (AreaShareFromParent), so a ring at the waist, between two large regions,
  // outweighs a fingertip, which only gets part of its small finger region, as the thesis asks.
  // The final region has no ring: its area goes entirely to the rings of its children.
  std::vector<double> region_area(count, 0.0);
  std::vector<uint32_t> parent_of(count, kInvalidIndex);
  std::vector<uint32_t> sharers(count, 0);
  for (size_t r = 0; r < count; ++r) {
    for (uint32_t v : regions[r].vertices) region_area[r] += data.area[v];
    if (regions[r].kind == RegionKind::kFinal) continue;
    parent_of[r] = regions[r].parent != kInvalidIndex ? regions[r].parent : final_region;
    if (regions[r].kind == RegionKind::kProtrusion && regions[r].tip != kInvalidIndex) ++sharers[r];
    if (!regions[r].ring.empty()) {
      ++sharers[r];
      ++sharers[parent_of[r]];
    }
  }
  const auto share = [&](uint32_t r) { return sharers[r] > 0 ? region_area[r] / sharers[r] : 0.0; };

  std::vector<PendingFeature> pending;
  for (size_t r = 0; r < count; ++r) {
    const BoundedRegion& region = regions[r];
    if (region.kind == RegionKind::kFinal) continue;
    const uint32_t rid = static_cast<uint32_t>(r);
    if (region.kind == RegionKind::kProtrusion && region.tip != kInvalidIndex) {
      PendingFeature p;
      p.feature.kind = FeatureKind::kPoint;
      p.feature.vertex = region.tip;
      const Vec3& x = mesh.position(Vertex(region.tip));
      p.feature.position = {x.x(), x.y(), x.z()};
      p.feature.region = rid;
      p.feature.weight = share(rid);
      p.sources = {Vertex(region.tip)};
      pending.push_back(std::move(p));
    }
    if (!region.ring.empty()) {
      PendingFeature p;
      p.feature.kind = FeatureKind::kRing;
      Vec3 centroid = Vec3::Zero();
      for (uint32_t v : region.ring) centroid += mesh.position(Vertex(v));
      centroid /= static_cast<double>(region.ring.size());
      uint32_t closest = region.ring.front();
      double best = kInfiniteDistance;
      for (uint32_t v : region.ring) {
        const double d = (mesh.position(Vertex(v)) - centroid).squaredNorm();
        if (d < best) best = d, closest = v;
      }
      p.feature.vertex = closest;
      p.feature.position = {centroid.x(), centroid.y(), centroid.z()};
      p.feature.region = rid;
      p.feature.weight = share(rid) + share(parent_of[r]);
      p.sources.reserve(region.ring.size());
      for (uint32_t v : region.ring) p.sources.push_back(Vertex(v));
      pending.push_back(std::move(p));
    }
  }
  pending.erase(std::remove_if(pending.begin(), pending.end(),
                               [](const PendingFeature& p) {
                                 return !(p.feature.weight > 0) || !std::isfinite(p.feature.weight);
                               }),
                pending.end());

  // Surface centre o (Eq. 5.10) by the sampled or the hierarchical search; its solver's edge graph is reused
  // for the feature fields when they are Dijkstra fields.
  IntegralGeodesicSolver centre_solver(mesh, options.centre.integral);
  SurfaceCentre centre;
  if (options.known_centre.is_valid())
    centre.centre = options.known_centre;
  else if (options.centre_samples > 0)
    centre = sampled_surface_centre(centre_solver, mesh, options.centre, options.centre_samples);
  else
    centre = hierarchical_surface_centre(centre_solver, mesh, options.centre);
  std::unique_ptr<HeatMethodSolver> heat;
  if (options.distances == GeodesicSolver::kHeatMethod) heat = std::make_unique<HeatMethodSolver>(mesh, options.heat);
  std::unique_ptr<FastMarchingSolver> marching;
  if (options.distances == GeodesicSolver::kFastMarching) marching = std::make_unique<FastMarchingSolver>(mesh);
  std::vector<double> heat_field;
  const auto field = [&](const std::vector<Vertex>& sources) -> const std::vector<double>& {
    if (marching) {
      marching->run(sources);
      return marching->distances();
    }
    if (heat) {
      heat->compute(sources, heat_field);
      return heat_field;
    }
    centre_solver.graph().run(sources);
    return centre_solver.graph().distances();
  };

  if (pending.empty()) {  // no topological feature: one point at the surface centre, weight 1
    PendingFeature p;
    p.feature.kind = FeatureKind::kPoint;
    p.feature.vertex = centre.centre.idx;
    const Vec3& x = mesh.position(centre.centre);
    p.feature.position = {x.x(), x.y(), x.z()};
    p.feature.region = final_region;
    p.feature.weight = 1.0;
    p.sources = {centre.centre};
    pending.push_back(std::move(p));
  }

  // G_min = G(o) measured with the same fields and areas as the features' G(U).
  const double g_min = geodesic_sum(field({centre.centre}), data.area);

  Scratch scratch;
  BdlaSignature signature;
  signature.features.reserve(pending.size());
  double total_weight = 0;
  double g_max = g_min;
  for (PendingFeature& p : pending) {
    if (options.check) options.check();
    describe(mesh, field(p.sources), data, options, scratch, p.feature);
    total_weight += p.feature.weight;
    g_max = std::max(g_max, p.feature.geodesic_sum);  // Sec. 5.3.2.2: G_max is the largest G(U)
    signature.features.push_back(p.feature);
  }
  // Eq. 5.11, with G_max == G_min (up to roundoff) mapping every feature to 0.
  const bool flat = !(g_max - g_min > 1e-12 * std::max(std::abs(g_max), std::abs(g_min)));
  for (BdlaFeature& f : signature.features) {
    f.weight /= total_weight;
    f.geodesic_sum = flat ? 0.0 : normalized_integral_geodesic(f.geodesic_sum, g_min, g_max);
  }
  return signature;
}

}  // namespace topomatch
