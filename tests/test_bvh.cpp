// The BVH ray caster: closest hits equal a brute-force scan over every triangle (face and
// distance, bit for bit) on thousands of random rays on real and generated meshes, rays through
// shared edges and vertices do not slip through, the ignored face and the t range are honoured,
// and bad input is an error, not a crash.
#include "core/error.h"
#include "geometry/bvh.h"
#include "io/mesh_io.h"
#include "mesh/repair.h"
#include "support/error_code.h"
#include "support/meshes.h"
#include "support/shared_data.h"
#include "synth/articulated.h"
#include "synth/primitives.h"

#include <gtest/gtest.h>
#include "support/missing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

namespace topomatch {
namespace {

using testing::code_of;

// The reference: every triangle, nearest t, lowest face index among equal t.
RayHit brute_force(const SurfaceMesh& mesh, const Ray& ray) {
  RayHit best;
  best.t = ray.t_max;
  for (uint32_t f = 0; f < mesh.n_faces(); ++f) {
    if (f == ray.ignore.idx) continue;
    const auto& t = mesh.triangles()[f];
    double hit_t, u, v;
    if (!ray_triangle_intersect(ray.origin, ray.direction, mesh.position(Vertex(t[0])), mesh.position(Vertex(t[1])),
                                mesh.position(Vertex(t[2])), ray.t_min, best.t, hit_t, u, v))
      continue;
    if (hit_t < best.t || !best.face.is_valid()) {
      best.face = Face(f);
      best.t = hit_t;
    }
  }
  if (!best.face.is_valid()) best.t = HUGE_VAL;
  return best;
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Vec3 d;
  do d = Vec3(g(rng), g(rng), g(rng));
  while (d.norm() < 1e-6);
  return d.normalized();
}

// Random rays of three families: from points around the bounding box in random directions,
// from face centroids inward with the face ignored (the SDF's rays), and from vertices (rays
// that start on shared edges and corners). Returns the number of rays that hit something.
uint32_t compare_with_brute_force(const SurfaceMesh& mesh, uint32_t rays, uint64_t seed) {
  const Bvh bvh(mesh);
  std::mt19937_64 rng(seed);
  Vec3 lo = mesh.position(Vertex(0)), hi = lo;
  for (const Vec3& p : mesh.positions()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  std::uniform_real_distribution<double> unit(0, 1);
  uint32_t hits = 0;
  for (uint32_t i = 0; i < rays; ++i) {
    Ray ray;
    const uint32_t family = i % 3;
    if (family == 0) {
      for (int k = 0; k < 3; ++k) ray.origin[k] = lo[k] + (hi[k] - lo[k]) * (1.4 * unit(rng) - 0.2);
      ray.direction = random_unit(rng) * (0.5 + unit(rng));
    } else if (family == 1) {
      const uint32_t f = static_cast<uint32_t>(rng() % mesh.n_faces());
      const auto& t = mesh.triangles()[f];
      const Vec3 a = mesh.position(Vertex(t[0])), b = mesh.position(Vertex(t[1])), c = mesh.position(Vertex(t[2]));
      ray.origin = (a + b + c) / 3.0;
      const Vec3 n = (b - a).cross(c - a).normalized();
      Vec3 d = random_unit(rng);
      if (d.dot(n) > 0) d = -d;
      ray.direction = d;
      ray.ignore = Face(f);
    } else {
      ray.origin = mesh.position(Vertex(static_cast<uint32_t>(rng() % mesh.n_vertices())));
      ray.direction = random_unit(rng);
      ray.t_min = 1e-9;
    }
    if (i % 7 == 0) ray.t_max = 0.3 * (hi - lo).norm();
    const RayHit fast = bvh.closest_hit(ray);
    const RayHit slow = brute_force(mesh, ray);
    EXPECT_EQ(fast.face.idx, slow.face.idx) << "ray " << i;
    EXPECT_EQ(fast.t, slow.t) << "ray " << i;
    if (fast.hit()) ++hits;
  }
  return hits;
}

SurfaceMesh real_mesh(const std::string& set, const std::string& file) {
  for (const auto& r : testing::labelled_set(set))
    if (r.path.size() >= file.size() && r.path.compare(r.path.size() - file.size(), file.size(), file) == 0)
      return repair_mesh(read_mesh_file(r.path, MeshFormat::kAuto)).mesh;
  return SurfaceMesh();
}

// Axis-aligned input, where every centroid of a face shares its coordinate along one axis (the
// pattern that made the weld quadratic): the binned SAH skips the zero-extent axis and the median
// fallback breaks ties by index, so the build stays n log n. A 300 x 300 grid in each axis plane
// and a 100 x 100-subdivided cube (60000 faces on six planes) build and answer exactly.
TEST(Bvh, axis_aligned_grids_and_boxes_build_and_answer_like_brute_force) {
  TriangleSoup plane = grid_plane(1.0, 1.0, 300, 300);  // z = 0
  for (int axis = 0; axis < 3; ++axis) {
    SCOPED_TRACE(axis);
    TriangleSoup s = plane;
    for (auto& p : s.positions) std::rotate(p.begin(), p.begin() + (2 - axis), p.end());  // the plane normal to axis
    const SurfaceMesh mesh = testing::make_mesh(s);
    const Bvh bvh(mesh);
    EXPECT_LT(bvh.depth(), 64u);
    // Rays from one side of the plane towards it (compare_with_brute_force's start in its plane).
    std::mt19937_64 rng(7 + axis);
    std::uniform_real_distribution<double> across(-0.7, 0.7);
    uint32_t hits = 0;
    for (int i = 0; i < 40; ++i) {
      Ray ray;
      for (int k = 0; k < 3; ++k) ray.origin[k] = k == axis ? 0.5 : across(rng);
      ray.direction = random_unit(rng);
      ray.direction[axis] = -std::abs(ray.direction[axis]) - 0.2;
      const RayHit fast = bvh.closest_hit(ray);
      const RayHit slow = brute_force(mesh, ray);
      EXPECT_EQ(fast.face.idx, slow.face.idx) << "ray " << i;
      EXPECT_EQ(fast.t, slow.t) << "ray " << i;
      hits += fast.hit() ? 1 : 0;
    }
    EXPECT_GT(hits, 0u);
  }
  const SurfaceMesh box = testing::make_mesh(cube(2.0, 100));
  const Bvh bvh(box);
  EXPECT_LT(bvh.depth(), 64u);
  EXPECT_GT(compare_with_brute_force(box, 60, 3), 0u);
}

TEST(Bvh, closest_hits_equal_brute_force_on_a_generated_creature) {
  CreatureOptions o;
  o.creature = CreatureClass::kOctopus;
  o.resolution = 48;
  const SurfaceMesh mesh = repair_mesh(make_creature(o)).mesh;
  const uint32_t hits = compare_with_brute_force(mesh, 3000, 7);
  std::printf("  octopus: %u faces, %u of 3000 rays hit\n", mesh.n_faces(), hits);
  EXPECT_GT(hits, 1500u);  // the inward and vertex families hit almost always
}

TEST(Bvh, closest_hits_equal_brute_force_on_real_meshes) {
  const SurfaceMesh cat = real_mesh("tosca5k", "/cat0.off");
  const SurfaceMesh shrec = real_mesh("shrec07-watertight", "/001.off");
  if (cat.n_faces() == 0 || shrec.n_faces() == 0) TM_SKIP_IF_MISSING("real meshes not found under $TOPOMATCH_DATA_DIR");
  for (const SurfaceMesh* m : {&cat, &shrec}) {
    const Bvh bvh(*m);
    const uint32_t hits = compare_with_brute_force(*m, 4000, 11);
    std::printf("  %u faces, %u nodes, depth %u: %u of 4000 rays hit\n", m->n_faces(), bvh.n_nodes(), bvh.depth(),
                hits);
    EXPECT_GT(hits, 2000u);
    EXPECT_LE(bvh.depth(), 64u);
  }
}

TEST(Bvh, rays_through_shared_edges_and_vertices_do_not_slip_through) {
  // A 10 x 10 grid of squares split into triangles: rays straight down through every vertex and
  // every edge midpoint must hit (a crack would let some through).
  const SurfaceMesh plane = testing::make_mesh(grid_plane(1.0, 1.0, 10, 10));
  const Bvh bvh(plane);
  uint32_t rays = 0, misses = 0;
  for (const Vec3& p : plane.positions()) {
    for (const Vec3& off : {Vec3(0, 0, 0), Vec3(0.05, 0, 0), Vec3(0, 0.05, 0), Vec3(0.05, 0.05, 0)}) {
      const Vec3 target = p + off;
      if (target.x() > 0.5 + 1e-12 || target.y() > 0.5 + 1e-12) continue;
      for (const Vec3& dir : {Vec3(0, 0, -1), Vec3(0.3, -0.2, -1)}) {
        Ray ray;
        ray.direction = dir;
        ray.origin = target - 2.0 * dir;  // arrives at target at t = 2
        const RayHit h = bvh.closest_hit(ray);
        ++rays;
        if (!h.hit()) {
          ++misses;
          continue;
        }
        EXPECT_NEAR(h.t, 2.0, 1e-12);
        EXPECT_EQ(h.face.idx, brute_force(plane, ray).face.idx);
      }
    }
  }
  EXPECT_GT(rays, 400u);
  EXPECT_EQ(misses, 0u);
}

TEST(Bvh, known_distances_ignored_face_and_t_range) {
  const SurfaceMesh cube = testing::make_mesh(topomatch::cube(2.0, 3));  // [-1, 1]^3
  const Bvh bvh(cube);
  Ray ray;
  ray.origin = Vec3(0.1, 0.2, 0.05);
  ray.direction = Vec3(2, 0, 0);  // t in units of the direction's length
  RayHit h = bvh.closest_hit(ray);
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.t, 0.45, 1e-12);
  const Vec3 p = ray.origin + h.t * ray.direction;
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  // The hit barycentrics reproduce the point.
  const auto& t = cube.triangles()[h.face.idx];
  const Vec3 q = (1 - h.u - h.v) * cube.position(Vertex(t[0])) + h.u * cube.position(Vertex(t[1])) +
                 h.v * cube.position(Vertex(t[2]));
  EXPECT_NEAR((p - q).norm(), 0.0, 1e-12);
  // Ignoring that face: the ray now leaves through the next triangle on the x = 1 side or
  // through nothing; never the same face.
  ray.ignore = h.face;
  const RayHit h2 = bvh.closest_hit(ray);
  EXPECT_NE(h2.face.idx, h.face.idx);
  // t range: a t_max short of the wall gives no hit; t_min past the +x wall from outside.
  ray.ignore = Face();
  ray.t_max = 0.4;
  EXPECT_FALSE(bvh.closest_hit(ray).hit());
  ray.origin = Vec3(-3, 0.1, 0.2);
  ray.direction = Vec3(1, 0, 0);
  ray.t_max = HUGE_VAL;
  EXPECT_NEAR(bvh.closest_hit(ray).t, 2.0, 1e-12);  // enters at x = -1
  ray.t_min = 2.5;
  EXPECT_NEAR(bvh.closest_hit(ray).t, 4.0, 1e-12);  // leaves at x = +1
  ray.direction = Vec3(-1, 0, 0);
  ray.t_min = 0;
  EXPECT_FALSE(bvh.closest_hit(ray).hit());  // pointing away
}

TEST(Bvh, bad_input_is_an_error_and_empty_meshes_hit_nothing) {
  const SurfaceMesh sphere = testing::make_mesh(icosphere(2));
  const Bvh bvh(sphere);
  Ray ray;
  ray.direction = Vec3::Zero();
  EXPECT_EQ(code_of([&] { bvh.closest_hit(ray); }), ErrorCode::kInvalidArgument);
  ray.direction = Vec3(0, 0, std::nan(""));
  EXPECT_EQ(code_of([&] { bvh.closest_hit(ray); }), ErrorCode::kInvalidArgument);
  ray.direction = Vec3(1, 0, 0);
  ray.origin = Vec3(HUGE_VAL, 0, 0);
  EXPECT_EQ(code_of([&] { bvh.closest_hit(ray); }), ErrorCode::kInvalidArgument);
  ray.origin = Vec3::Zero();
  ray.t_min = std::nan("");
  EXPECT_EQ(code_of([&] { bvh.closest_hit(ray); }), ErrorCode::kInvalidArgument);
  ray.t_min = 0;
  ray.ignore = Face(sphere.n_faces());
  EXPECT_EQ(code_of([&] { bvh.closest_hit(ray); }), ErrorCode::kInvalidArgument);
  ray.ignore = Face();
  EXPECT_TRUE(bvh.closest_hit(ray).hit());
  ray.t_min = 5;
  ray.t_max = 1;  // empty range
  EXPECT_FALSE(bvh.closest_hit(ray).hit());

  BvhOptions o;
  o.max_leaf_size = 0;
  EXPECT_EQ(code_of([&] { Bvh b(sphere, o); }), ErrorCode::kInvalidArgument);
  o = {};
  o.bins = 1;
  EXPECT_EQ(code_of([&] { Bvh b(sphere, o); }), ErrorCode::kInvalidArgument);

  const SurfaceMesh nan_mesh =
      SurfaceMesh::from_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, std::nan(""), 0)}, {{0, 1, 2}});
  EXPECT_EQ(code_of([&] { Bvh b(nan_mesh); }), ErrorCode::kNonFinite);

  const SurfaceMesh empty;
  const Bvh none(empty);
  EXPECT_EQ(none.n_nodes(), 0u);
  ray = Ray{};
  EXPECT_FALSE(none.closest_hit(ray).hit());
  EXPECT_EQ(none.closest_hit(ray).t, HUGE_VAL);
}

TEST(Bvh, one_leaf_per_triangle_and_wide_leaves_give_the_same_answers) {
  const SurfaceMesh torus = testing::make_mesh(topomatch::torus(1.0, 0.3, 48, 16));
  BvhOptions narrow;
  narrow.max_leaf_size = 1;
  narrow.bins = 2;
  BvhOptions wide;
  wide.max_leaf_size = 64;
  const Bvh a(torus, narrow), b(torus, wide);
  EXPECT_GT(a.n_nodes(), b.n_nodes());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    Ray ray;
    ray.origin = Vec3(u(rng), u(rng), u(rng));
    ray.direction = random_unit(rng);
    const RayHit x = a.closest_hit(ray), y = b.closest_hit(ray);
    EXPECT_EQ(x.face.idx, y.face.idx);
    EXPECT_EQ(x.t, y.t);
  }
}

}  // namespace
}  // namespace topomatch
