#include "support/meshes.h"
#include "core/error.h"
#include "geodesic/dijkstra.h"
#include "geometry/curvature.h"
#include "geometry/measures.h"
#include "match/ground_distance.h"
#include "mesh/surface_mesh.h"
#include "signature/bdla_features.h"
#include "synth/articulated.h"
#include "synth/primitives.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace topomatch {
namespace {

using testing::make_mesh;

SurfaceMesh transformed(const SurfaceMesh& mesh, const Eigen::Matrix3d& rotation, double scale, const Vec3& shift) {
  std::vector<Vec3> p;
  for (const Vec3& x : mesh.positions()) p.push_back(scale * (rotation * x) + shift);
  return SurfaceMesh::from_triangles(std::move(p), mesh.triangles());
}

// Vertices of `inside` with a neighbour outside `inside` and outside `taken` (Eq. 5.5's ring).
std::vector<uint32_t> ring_of(const SurfaceMesh& mesh, const std::vector<uint8_t>& inside,
                              const std::vector<uint8_t>& taken) {
  std::vector<uint32_t> ring;
  for (uint32_t v = 0; v < mesh.n_vertices(); ++v) {
    if (!inside[v]) continue;
    bool boundary = false;
    mesh.for_each_neighbor(Vertex(v), [&](Vertex w) { boundary |= !inside[w.idx] && !taken[w.idx]; });
    if (boundary) ring.push_back(v);
  }
  return ring;
}

// A hand-made BDLA partition: tips by farthest-point sampling from the vertex nearest the
// centroid, each with a protrusion region (geodesic ball of radius r1 * sqrt(area)) and a segment
// region (the shell r1..r2) grown from its ring, the rest the final region.
BdlaResult synthetic_regions(const SurfaceMesh& mesh, int tips, double r1, double r2) {
  const uint32_t n = mesh.n_vertices();
  const double unit = std::sqrt(total_area(mesh));
  const Vec3 c = surface_centroid(mesh);
  uint32_t start = 0;
  for (uint32_t v = 1; v < n; ++v)
    if ((mesh.position(Vertex(v)) - c).norm() < (mesh.position(Vertex(start)) - c).norm()) start = v;
  DijkstraSolver solver(mesh);
  std::vector<Vertex> chosen = {Vertex(start)};
  std::vector<uint32_t> tip;
  for (int t = 0; t < tips; ++t) {
    solver.run(chosen);
    uint32_t far = 0;
    for (uint32_t v = 1; v < n; ++v)
      if (solver.distance(Vertex(v)) > solver.distance(Vertex(far))) far = v;
    if (t == 0) chosen.clear();
    chosen.push_back(Vertex(far));
    tip.push_back(far);
  }
  BdlaResult result;
  std::vector<uint8_t> taken(n, 0);
  std::vector<std::vector<double>> field;
  for (uint32_t t : tip) {
    solver.run(Vertex(t));
    field.push_back(solver.distances());
  }
  std::vector<uint32_t> segment_index;
  for (size_t t = 0; t < tip.size(); ++t) {
    BoundedRegion pr;
    pr.kind = RegionKind::kProtrusion;
    pr.tip = tip[t];
    std::vector<uint8_t> inside(n, 0);
    for (uint32_t v = 0; v < n; ++v)
      if (!taken[v] && field[t][v] < r1 * unit) inside[v] = 1, pr.vertices.push_back(v);
    for (uint32_t v : pr.vertices) taken[v] = 1;
    pr.ring = ring_of(mesh, inside, taken);
    result.regions.push_back(pr);
  }
  for (size_t t = 0; t < tip.size(); ++t) {
    BoundedRegion sr;
    sr.kind = RegionKind::kSegment;
    std::vector<uint8_t> inside(n, 0);
    for (uint32_t v = 0; v < n; ++v)
      if (!taken[v] && field[t][v] < r2 * unit) inside[v] = 1, sr.vertices.push_back(v);
    for (uint32_t v : sr.vertices) taken[v] = 1;
    sr.ring = ring_of(mesh, inside, taken);
    result.regions[t].parent = static_cast<uint32_t>(result.regions.size());
    sr.children = {static_cast<uint32_t>(t)};
    result.regions.push_back(sr);
  }
  BoundedRegion body;
  body.kind = RegionKind::kFinal;
  for (uint32_t v = 0; v < n; ++v)
    if (!taken[v]) body.vertices.push_back(v);
  for (size_t r = tip.size(); r < result.regions.size(); ++r) body.children.push_back(static_cast<uint32_t>(r));
  result.regions.push_back(body);
  result.region_of_vertex.assign(n, 0);
  for (size_t r = 0; r < result.regions.size(); ++r)
    for (uint32_t v : result.regions[r].vertices) result.region_of_vertex[v] = static_cast<uint32_t>(r);
  return result;
}

SurfaceMesh biped(double resolution) {
  CreatureOptions o;
  o.creature = CreatureClass::kBiped;
  o.pose_amplitude = 0.3;
  o.seed = 7;
  o.resolution = resolution;
  return make_mesh(make_creature(o));
}

// The 6k-vertex biped and its partition, built once for the tests that share them.
const SurfaceMesh& shared_biped() {
  static const SurfaceMesh mesh = biped(48);
  return mesh;
}
const BdlaResult& shared_regions() {
  static const BdlaResult regions = synthetic_regions(shared_biped(), 5, 0.12, 0.3);
  return regions;
}

void expect_well_formed(const BdlaSignature& s) {
  ASSERT_FALSE(s.features.empty());
  double total = 0;
  for (const BdlaFeature& f : s.features) {
    EXPECT_GT(f.weight, 0.0);
    total += f.weight;
    EXPECT_GE(f.geodesic_sum, 0.0);
    EXPECT_LE(f.geodesic_sum, 1.0);
    double area = 0;
    for (int b = 0; b < kHistogramBands; ++b) {
      EXPECT_GE(f.k[b], 0.0);
      EXPECT_LE(f.k[b], 1.0);
      EXPECT_GE(f.h[b], 0.0);
      EXPECT_LE(f.h[b], 1.0);
      EXPECT_GE(f.a[b], 0.0);
      area += f.a[b];
    }
    EXPECT_NEAR(area, 1.0, 1e-12);
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
}

struct FeatureDifference {
  double weight = 0, geodesic = 0, k = 0, a = 0, h = 0, ground = 0;
};

FeatureDifference difference(const BdlaFeature& x, const BdlaFeature& y) {
  FeatureDifference d;
  d.weight = std::abs(x.weight - y.weight);
  d.geodesic = std::abs(x.geodesic_sum - y.geodesic_sum);
  for (int b = 0; b < kHistogramBands; ++b) {
    d.k = std::max(d.k, std::abs(x.k[b] - y.k[b]));
    d.a = std::max(d.a, std::abs(x.a[b] - y.a[b]));
    d.h = std::max(d.h, std::abs(x.h[b] - y.h[b]));
  }
  d.ground = ground_distance(x, y);
  return d;
}

void expect_same_features(const BdlaSignature& s, const BdlaSignature& t, double tolerance) {
  ASSERT_EQ(s.features.size(), t.features.size());
  for (size_t i = 0; i < s.features.size(); ++i) {
    const FeatureDifference d = difference(s.features[i], t.features[i]);
    EXPECT_EQ(s.features[i].kind, t.features[i].kind);
    EXPECT_EQ(s.features[i].vertex, t.features[i].vertex) << "feature " << i;
    EXPECT_LE(d.weight, tolerance) << "feature " << i;
    EXPECT_LE(d.geodesic, tolerance) << "feature " << i;
    EXPECT_LE(d.k, tolerance) << "feature " << i;
    EXPECT_LE(d.a, tolerance) << "feature " << i;
    EXPECT_LE(d.h, tolerance) << "feature " << i;
  }
}

TEST(BdlaFeatures, weights_sum_to_one_and_histograms_are_in_range) {
  const SurfaceMesh& mesh = shared_biped();
  const BdlaResult& regions = shared_regions();
  const BdlaSignature s = bdla_signature(mesh, regions);
  expect_well_formed(s);
  // 5 tips and 10 rings; the protrusion point is followed by its region's ring.
  ASSERT_EQ(s.features.size(), 15u);
  EXPECT_EQ(s.features[0].kind, FeatureKind::kPoint);
  EXPECT_EQ(s.features[0].vertex, regions.regions[0].tip);
  EXPECT_EQ(s.features[1].kind, FeatureKind::kRing);
  // Tips are the extremities: the largest normalised geodesic sum belongs to one of them.
  double best_point = 0, best_ring = 0;
  for (const BdlaFeature& f : s.features) {
    double& best = f.kind == FeatureKind::kPoint ? best_point : best_ring;
    best = std::max(best, f.geodesic_sum);
  }
  EXPECT_DOUBLE_EQ(best_point, 1.0);
  EXPECT_LT(best_ring, 1.0);
  // A segment ring (between a limb shell and the body) outweighs the fingertip-like tip point.
  EXPECT_GT(s.features[11].weight, s.features[0].weight);
  BdlaFeatureOptions other;
  other.component_weighting = ComponentWeighting::kArea;
  other.curvature = CurvatureAveraging::kMeanOfNormalized;
  expect_well_formed(bdla_signature(mesh, regions, other));
  // A centre given by the caller skips the search and gives the same features.
  BdlaFeatureOptions given;
  IntegralGeodesicSolver centre_solver(mesh, given.centre.integral);
  given.known_centre = sampled_surface_centre(centre_solver, mesh, given.centre, given.centre_samples).centre;
  const BdlaSignature t = bdla_signature(mesh, regions, given);
  ASSERT_EQ(t.features.size(), s.features.size());
  for (size_t i = 0; i < s.features.size(); ++i) EXPECT_EQ(t.features[i].geodesic_sum, s.features[i].geodesic_sum);
  given.known_centre = Vertex(mesh.n_vertices());
  EXPECT_THROW(bdla_signature(mesh, regions, given), Error);
}

TEST(BdlaFeatures, effective_area_follows_the_region_tree) {
  // Capsule along z cut by height: tip region (top cap), a segment shell below it, the rest final.
  const SurfaceMesh mesh = make_mesh(capsule(0.5, 2.0, 32, 48, 12));
  const uint32_t n = mesh.n_vertices();
  BdlaResult b;
  BoundedRegion pr, sr, fin;
  pr.kind = RegionKind::kProtrusion;
  sr.kind = RegionKind::kSegment;
  std::vector<uint8_t> in_pr(n, 0), in_sr(n, 0), none(n, 0);
  uint32_t top = 0;
  for (uint32_t v = 0; v < n; ++v) {
    const double z = mesh.position(Vertex(v)).z();
    if (z > mesh.position(Vertex(top)).z()) top = v;
    if (z > 1.0) pr.vertices.push_back(v), in_pr[v] = 1;
    else if (z > 0.0) sr.vertices.push_back(v), in_sr[v] = 1;
    else fin.vertices.push_back(v);
  }
  pr.tip = top;
  pr.ring = ring_of(mesh, in_pr, none);
  sr.ring = ring_of(mesh, in_sr, in_pr);
  pr.parent = 1;
  sr.children = {0};
  fin.children = {1};
  b.regions = {pr, sr, fin};
  // Heat distances: on this cylinder's staggered rings an edge path along z zig-zags and the
  // edge graph overestimates c(U) by a third.
  BdlaFeatureOptions o;
  o.distances = GeodesicSolver::kHeatMethod;
  const BdlaSignature s = bdla_signature(mesh, b, o);
  expect_well_formed(s);
  ASSERT_EQ(s.features.size(), 3u);
  // Our reading of Eq. 5.9: each region's area is shared equally by the features on it.
  const std::vector<double> va = mixed_voronoi_areas(mesh);
  double a[3] = {0, 0, 0}, total = 0;
  for (int r = 0; r < 3; ++r)
    for (uint32_t v : b.regions[r].vertices) a[r] += va[v];
  total = a[0] + a[1] + a[2];
  EXPECT_EQ(s.features[0].kind, FeatureKind::kPoint);
  EXPECT_NEAR(s.features[0].weight, a[0] / 2 / total, 1e-12);
  EXPECT_NEAR(s.features[1].weight, (a[0] / 2 + a[1] / 2) / total, 1e-12);
  EXPECT_NEAR(s.features[2].weight, (a[1] / 2 + a[2]) / total, 1e-12);
  // A ring's A histogram starts on both sides of it: its first band is not empty, and the
  // tip point's bands of a capsule's straight part hold equal areas (a cylinder of constant
  // circumference), so their curvature is 0 and their spread equals the radius over c(U).
  EXPECT_GT(s.features[2].a[0], 0.0);
  const BdlaFeature& tip = s.features[0];
  const double c = 2.0 + 0.5 * 3.14159265358979323846;  // c(U): top pole to bottom pole
  double straight = 0;
  for (int band = 8; band <= 11; ++band) {  // bands fully inside the straight part
    straight += tip.a[band];
    EXPECT_LT(tip.k[band], 0.02) << band;
    EXPECT_NEAR(tip.h[band], 0.5 / c, 0.03) << band;
  }
  // Four bands of the cylinder, each c / 20 long, over the capsule's area 3 pi (r = 0.5).
  EXPECT_NEAR(straight, 4 * (c / 20) * 2 * 3.14159265358979323846 * 0.5 / (3 * 3.14159265358979323846), 0.02);
}

TEST(BdlaFeatures, sphere_without_regions_gets_one_centre_feature) {
  const SurfaceMesh mesh = make_mesh(icosphere(3));
  BdlaResult b;
  BoundedRegion fin;
  for (uint32_t v = 0; v < mesh.n_vertices(); ++v) fin.vertices.push_back(v);
  b.regions = {fin};
  for (const BdlaResult& r : {b, BdlaResult{}}) {
    const BdlaSignature s = bdla_signature(mesh, r);
    expect_well_formed(s);
    ASSERT_EQ(s.features.size(), 1u);
    EXPECT_EQ(s.features[0].kind, FeatureKind::kPoint);
    EXPECT_EQ(s.features[0].weight, 1.0);
    EXPECT_EQ(s.features[0].geodesic_sum, 0.0);
    // From any point of a sphere the bands hold (cos) areas peaking at the equator, band 10.
    EXPECT_GT(s.features[0].a[9], 3 * s.features[0].a[0]);
  }
}

TEST(BdlaFeatures, zero_area_regions_lose_their_features_but_stay_well_formed) {
  TriangleSoup soup = icosphere(2);
  const uint32_t lonely = static_cast<uint32_t>(soup.positions.size());
  soup.positions.push_back({5.0, 0.0, 0.0});  // an isolated vertex: no area, reaches nothing
  const SurfaceMesh mesh = make_mesh(soup);
  BdlaResult b;
  BoundedRegion pr, fin;
  pr.kind = RegionKind::kProtrusion;
  pr.tip = lonely;
  pr.vertices = {lonely};
  pr.ring = {lonely};
  for (uint32_t v = 0; v < lonely; ++v) fin.vertices.push_back(v);
  b.regions = {pr, fin};
  const BdlaSignature s = bdla_signature(mesh, b);
  expect_well_formed(s);
  ASSERT_EQ(s.features.size(), 1u);  // the tip's share of a zero area is 0: only the ring is left
  EXPECT_EQ(s.features[0].kind, FeatureKind::kRing);
  EXPECT_EQ(s.features[0].a[0], 1.0);
}

TEST(BdlaFeatures, rejects_regions_that_do_not_fit_the_mesh) {
  const SurfaceMesh mesh = make_mesh(icosphere(1));
  BoundedRegion pr, fin;
  pr.kind = RegionKind::kProtrusion;
  pr.tip = 0;
  pr.vertices = {0};
  pr.ring = {0};
  fin.vertices = {1, 2};
  const auto code = [&](BdlaResult b) {
    try {
      bdla_signature(mesh, b);
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::kInternal;
  };
  BdlaResult ok;
  ok.regions = {pr, fin};
  EXPECT_NO_THROW(bdla_signature(mesh, ok));
  BdlaResult b = ok;
  b.regions[0].tip = mesh.n_vertices();
  EXPECT_EQ(code(b), ErrorCode::kInvalidArgument);
  b = ok;
  b.regions[0].ring = {1000000};
  EXPECT_EQ(code(b), ErrorCode::kInvalidArgument);
  b = ok;
  b.regions[0].parent = 0;  // itself
  EXPECT_EQ(code(b), ErrorCode::kInvalidArgument);
  b = ok;
  b.regions[0].parent = 7;
  EXPECT_EQ(code(b), ErrorCode::kInvalidArgument);
  b = ok;
  std::swap(b.regions[0], b.regions[1]);  // final region not last
  EXPECT_EQ(code(b), ErrorCode::kInvalidArgument);
  b = ok;
  b.regions[1].vertices = {mesh.n_vertices()};
  EXPECT_EQ(code(b), ErrorCode::kInvalidArgument);
  BdlaFeatureOptions bad;
  bad.min_component_fraction = 1.0;
  EXPECT_THROW(bdla_signature(mesh, ok, bad), Error);
  EXPECT_THROW(bdla_signature(SurfaceMesh(), BdlaResult{}), Error);
}

TEST(BdlaFeatures, is_deterministic_to_the_byte) {
  const SurfaceMesh& mesh = shared_biped();
  const BdlaResult& regions = shared_regions();
  const BdlaSignature s = bdla_signature(mesh, regions), t = bdla_signature(mesh, regions);
  ASSERT_EQ(s.features.size(), t.features.size());
  for (size_t i = 0; i < s.features.size(); ++i) {
    const BdlaFeature &x = s.features[i], &y = t.features[i];
    EXPECT_EQ(x.kind, y.kind);
    EXPECT_EQ(x.vertex, y.vertex);
    EXPECT_EQ(x.region, y.region);
    EXPECT_EQ(std::memcmp(&x.weight, &y.weight, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&x.geodesic_sum, &y.geodesic_sum, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(x.k.data(), y.k.data(), sizeof(x.k)), 0);
    EXPECT_EQ(std::memcmp(x.a.data(), y.a.data(), sizeof(x.a)), 0);
    EXPECT_EQ(std::memcmp(x.h.data(), y.h.data(), sizeof(x.h)), 0);
    EXPECT_EQ(std::memcmp(x.position.data(), y.position.data(), sizeof(x.position)), 0);
  }
}

TEST(BdlaFeatures, invariant_under_rotation_translation_and_scale) {
  const SurfaceMesh& mesh = shared_biped();
  const BdlaResult& regions = shared_regions();  // vertex ids carry over
  const BdlaSignature s = bdla_signature(mesh, regions);
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()) * Eigen::AngleAxisd(2.1, Vec3::UnitX()))
          .toRotationMatrix();
  const SurfaceMesh moved = transformed(mesh, rotation, 3.7, Vec3(12.5, -3.25, 40.0));
  const BdlaSignature t = bdla_signature(moved, regions);
  expect_same_features(s, t, 1e-9);
  const SurfaceMesh small = transformed(mesh, Eigen::Matrix3d::Identity(), 0.013, Vec3::Zero());
  expect_same_features(s, bdla_signature(small, regions), 1e-9);
}

TEST(BdlaFeatures, other_distance_solvers_give_valid_and_invariant_features) {
  const SurfaceMesh& mesh = shared_biped();
  const BdlaResult& regions = shared_regions();
  const SurfaceMesh moved = transformed(mesh, Eigen::AngleAxisd(1.1, Vec3::UnitZ()).toRotationMatrix(), 2.5,
                                        Vec3(1, 2, 3));
  const BdlaSignature reference = bdla_signature(mesh, regions);
  for (GeodesicSolver solver : {GeodesicSolver::kHeatMethod, GeodesicSolver::kFastMarching}) {
    BdlaFeatureOptions o;
    o.distances = solver;
    const BdlaSignature s = bdla_signature(mesh, regions, o);
    expect_well_formed(s);
    expect_same_features(s, bdla_signature(moved, regions, o), 1e-6);
    // Better geodesics move the bands a little, not the features' meaning.
    ASSERT_EQ(s.features.size(), reference.features.size());
    for (size_t i = 0; i < s.features.size(); ++i)
      EXPECT_LT(ground_distance(s.features[i], reference.features[i]), 0.05) << i;
  }
}

TEST(BdlaFeatures, stable_under_retessellation) {
  const SurfaceMesh& coarse = shared_biped();
  const SurfaceMesh fine = biped(72);
  ASSERT_GT(fine.n_vertices(), 2 * coarse.n_vertices());
  const BdlaSignature s = bdla_signature(coarse, shared_regions());
  const BdlaSignature t = bdla_signature(fine, synthetic_regions(fine, 5, 0.12, 0.3));
  ASSERT_EQ(s.features.size(), t.features.size());
  const double unit = std::sqrt(total_area(coarse));
  FeatureDifference worst;
  for (const BdlaFeature& x : s.features) {
    // Match by kind and position (the farthest-point order of symmetric tips may differ).
    const BdlaFeature* best = nullptr;
    double best_d = kInfiniteDistance;
    for (const BdlaFeature& y : t.features) {
      const double d = (Vec3(x.position[0], x.position[1], x.position[2]) -
                        Vec3(y.position[0], y.position[1], y.position[2])).norm();
      if (y.kind == x.kind && d < best_d) best_d = d, best = &y;
    }
    ASSERT_NE(best, nullptr);
    EXPECT_LT(best_d, 0.1 * unit);
    const FeatureDifference d = difference(x, *best);
    worst.weight = std::max(worst.weight, d.weight);
    worst.geodesic = std::max(worst.geodesic, d.geodesic);
    worst.k = std::max(worst.k, d.k);
    worst.a = std::max(worst.a, d.a);
    worst.h = std::max(worst.h, d.h);
    worst.ground = std::max(worst.ground, d.ground);
  }
  std::printf("re-tessellation %u -> %u vertices: max |dw| %.4f |dG| %.4f |dK| %.4f |dA| %.4f |dH| %.4f d %.4f\n",
              coarse.n_vertices(), fine.n_vertices(), worst.weight, worst.geodesic, worst.k, worst.a, worst.h,
              worst.ground);
  EXPECT_LT(worst.weight, 0.01);
  EXPECT_LT(worst.geodesic, 0.05);
  EXPECT_LT(worst.a, 0.03);
  EXPECT_LT(worst.ground, 0.05);
}

}  // namespace
}  // namespace topomatch
