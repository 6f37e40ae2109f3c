// The quadric simplifier: on real meshes and a densely subdivided one, the proxy meets its budget,
// is a valid manifold with the input's components, boundary loops and Euler characteristics, keeps
// the area and stays near the surface both ways, has no degenerate face, is deterministic to the
// byte and keeps the heat kernel signature; small, open and many-component meshes, the callback,
// max_error, endpoint placement and bad input.
#include "core/error.h"
#include "geometry/measures.h"
#include "io/mesh_io.h"
#include "mesh/repair.h"
#include "mesh/simplify.h"
#include "mesh/topology.h"
#include "signature/heat_kernel.h"
#include "support/error_code.h"
#include "support/meshes.h"
#include "support/shared_data.h"
#include "synth/primitives.h"

#include <gtest/gtest.h>
#include "support/missing.h"
#include "support/subdivide.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace topomatch {
namespace {

using testing::code_of;
using testing::make_mesh;

std::string data_path(const std::string& set, const std::string& name) {
  const std::string dir = testing::shared_data_dir();
  return dir.empty() ? "" : dir + "/" + set + "/meshes/" + name + ".off";
}

// The repaired mesh of DIR/<set>/meshes/<name>.off, or an empty mesh when the set is absent.
SurfaceMesh load(const std::string& set, const std::string& name) {
  for (const auto& row : testing::labelled_set(set))
    if (row.path == data_path(set, name)) return repair_mesh(read_mesh_file(row.path, MeshFormat::kAuto)).mesh;
  return SurfaceMesh();
}

using testing::subdivided;

// Sorted (Euler characteristic, boundary loops) of every component with faces.
std::vector<std::pair<int64_t, int64_t>> component_topology(const SurfaceMesh& m) {
  const VertexComponents vc = vertex_components(m);
  std::vector<int64_t> chi(vc.count, 0), loops(vc.count, 0);
  std::vector<char> has_face(vc.count, 0);
  for (uint32_t v = 0; v < m.n_vertices(); ++v) ++chi[vc.label[v]];
  for (uint32_t e = 0; e < m.n_edges(); ++e) --chi[vc.label[m.to_vertex(m.halfedge(Edge(e), 0)).idx]];
  for (const auto& t : m.triangles()) ++chi[vc.label[t[0]]], has_face[vc.label[t[0]]] = 1;
  std::vector<char> seen(m.n_halfedges(), 0);
  for (uint32_t h = 0; h < m.n_halfedges(); ++h) {
    if (seen[h] || !m.is_boundary(Halfedge(h))) continue;
    ++loops[vc.label[m.to_vertex(Halfedge(h)).idx]];
    for (Halfedge x(h); !seen[x.idx]; x = m.next(x)) seen[x.idx] = 1;
  }
  std::vector<std::pair<int64_t, int64_t>> out;
  for (uint32_t c = 0; c < vc.count; ++c)
    if (has_face[c]) out.push_back({chi[c], loops[c]});
  std::sort(out.begin(), out.end());
  return out;
}

// Twice the area over the longest edge squared: 0.866 for an equilateral triangle, 0 for a degenerate one.
double smallest_face_shape(const SurfaceMesh& m) {
  double worst = HUGE_VAL;
  for (const auto& t : m.triangles()) {
    const Vec3 a = m.positions()[t[0]], b = m.positions()[t[1]], c = m.positions()[t[2]];
    const double l = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    worst = std::min(worst, (b - a).cross(c - a).norm() / l);
  }
  return worst;
}

// Two faces on the same three vertices: a closed component flattened to a doubled triangle.
bool has_doubled_face(const SurfaceMesh& m) {
  std::vector<std::array<uint32_t, 3>> sorted = m.triangles();
  for (auto& t : sorted) std::sort(t.begin(), t.end());
  std::sort(sorted.begin(), sorted.end());
  return std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
}

// Ericson, Real-Time Collision Detection, Sec. 5.1.5: the point of triangle abc closest to p.
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Exact distance from points to a mesh's surface: the triangles in a uniform grid of about two per
// cell, each in every cell its bounding box meets, searched in growing shells of cells around the
// point until the nearest triangle found is nearer than any cell not yet searched.
class SurfaceDistance {
 public:
  explicit SurfaceDistance(const SurfaceMesh& mesh) : mesh_(mesh) {
    const auto& p = mesh.positions();
    lo_ = hi_ = p[0];
    for (const Vec3& q : p) lo_ = lo_.cwiseMin(q), hi_ = hi_.cwiseMax(q);
    n_ = std::max(1, static_cast<int>(std::cbrt(mesh.n_faces() / 2.0)));
    cell_ = (hi_ - lo_).maxCoeff() / n_ * (1 + 1e-9) + 1e-300;
    std::vector<std::vector<uint32_t>> cells(static_cast<size_t>(n_) * n_ * n_);
    for (uint32_t f = 0; f < mesh.n_faces(); ++f) {
      const auto& t = mesh.triangles()[f];
      const Vec3 a = p[t[0]].cwiseMin(p[t[1]]).cwiseMin(p[t[2]]), b = p[t[0]].cwiseMax(p[t[1]]).cwiseMax(p[t[2]]);
      for (int x = coordinate(a, 0); x <= coordinate(b, 0); ++x)
        for (int y = coordinate(a, 1); y <= coordinate(b, 1); ++y)
          for (int z = coordinate(a, 2); z <= coordinate(b, 2); ++z) cells[index(x, y, z)].push_back(f);
    }
    start_.push_back(0);
    for (const auto& c : cells) {
      items_.insert(items_.end(), c.begin(), c.end());
      start_.push_back(static_cast<uint32_t>(items_.size()));
    }
  }
  double operator()(const Vec3& q) const {
    const int c[3] = {coordinate(q, 0), coordinate(q, 1), coordinate(q, 2)};
    double best = HUGE_VAL;
    for (int r = 0; r <= n_; ++r) {
      for (int x = std::max(0, c[0] - r); x <= std::min(n_ - 1, c[0] + r); ++x)
        for (int y = std::max(0, c[1] - r); y <= std::min(n_ - 1, c[1] + r); ++y)
          for (int z = std::max(0, c[2] - r); z <= std::min(n_ - 1, c[2] + r); ++z) {
            if (std::max({std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2])}) != r) continue;
            const size_t s = index(x, y, z);
            for (uint32_t k = start_[s]; k < start_[s + 1]; ++k) {
              const auto v = mesh_.face_vertices(Face(items_[k]));
              const Vec3 p = closest_on_triangle(q, mesh_.position(v[0]), mesh_.position(v[1]), mesh_.position(v[2]));
              best = std::min(best, (p - q).norm());
            }
          }
      if (best <= r * cell_) break;
    }
    return best;
  }

 private:
  int coordinate(const Vec3& q, int k) const {
    return std::clamp(static_cast<int>(std::floor((q[k] - lo_[k]) / cell_)), 0, n_ - 1);
  }
  size_t index(int x, int y, int z) const { return (static_cast<size_t>(x) * n_ + y) * n_ + z; }
  const SurfaceMesh& mesh_;
  Vec3 lo_, hi_;
  int n_ = 1;
  double cell_ = 1;
  std::vector<uint32_t> start_, items_;
};

struct Deviation {
  double to_original = 0;  // max over proxy vertices of the distance to the original surface
  double to_proxy = 0;     // max over original vertices of the distance to the proxy surface
};

// Both one-sided Hausdorff distances over the vertices, relative to the original's diagonal.
Deviation deviation(const SurfaceMesh& original, const SimplifyResult& r) {
  Deviation d;
  const SurfaceDistance to_original(original), to_proxy(r.mesh);
  for (const Vec3& p : r.mesh.positions()) d.to_original = std::max(d.to_original, to_original(p));
  for (const Vec3& p : original.positions()) d.to_proxy = std::max(d.to_proxy, to_proxy(p));
  const double diagonal = bounding_box(original).diagonal();
  d.to_original /= diagonal;
  d.to_proxy /= diagonal;
  return d;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Everything a proxy must satisfy; returns its deviation for the caller's own bounds.
Deviation expect_good_proxy(const SurfaceMesh& original, const SimplifyResult& r, uint32_t target,
                            double max_deviation) {
  const uint32_t n = r.mesh.n_vertices();
  EXPECT_LE(n, target);
  EXPECT_GE(n, target - target / 50) << "more than 2% below the budget";
  EXPECT_EQ(r.collapses, original.n_vertices() - n);
  EXPECT_TRUE(r.mesh.is_valid());
  EXPECT_EQ(component_topology(r.mesh), component_topology(original));
  const MeshTopology a = mesh_topology(original), b = mesh_topology(r.mesh);
  EXPECT_EQ(b.genus, a.genus);
  EXPECT_EQ(b.boundary_loops, a.boundary_loops);
  const double area = total_area(original), proxy_area = total_area(r.mesh);
  EXPECT_NEAR(proxy_area / area, 1.0, 0.02);
  const double shape = smallest_face_shape(r.mesh);
  EXPECT_GE(shape, std::min(1e-3, smallest_face_shape(original))) << "a degenerate face";
  EXPECT_FALSE(has_doubled_face(r.mesh));
  // The maps: every proxy vertex stands at or next to an original vertex merged into it.
  EXPECT_EQ(r.original_vertex.size(), n);
  EXPECT_EQ(r.proxy_vertex.size(), original.n_vertices());
  bool maps_in_range = r.original_vertex.size() == n && r.proxy_vertex.size() == original.n_vertices();
  for (uint32_t v = 0; maps_in_range && v < n; ++v) {
    maps_in_range = r.original_vertex[v] < original.n_vertices();
    EXPECT_TRUE(maps_in_range) << "proxy vertex " << v;
    if (maps_in_range) {
      EXPECT_EQ(r.proxy_vertex[r.original_vertex[v]], v);
    }
  }
  for (uint32_t p : r.proxy_vertex) maps_in_range = maps_in_range && p < n;
  EXPECT_TRUE(maps_in_range);
  if (!maps_in_range) return {HUGE_VAL, HUGE_VAL};
  const Deviation d = deviation(original, r);
  EXPECT_LT(d.to_original, max_deviation);
  EXPECT_LT(d.to_proxy, max_deviation);
  std::printf(
      "  %6u -> %5u vertices: area %+.3f%%, deviation %.4f%% / %.4f%% of the diagonal, smallest face shape %.4f, "
      "max collapse error %.5f\n",
      original.n_vertices(), n, 100 * (proxy_area / area - 1), 100 * d.to_original, 100 * d.to_proxy, shape,
      r.max_error);
  return d;
}

SimplifyOptions budget(uint32_t target) {
  SimplifyOptions o;
  o.target_vertices = target;
  return o;
}

TEST(Simplify, real_meshes_keep_budget_topology_area_and_shape) {
  // tosca5k at 5k vertices (victoria10 has holes) and SHREC 2007 models of genus 0 to 4 at 5k-28k.
  const std::vector<std::pair<std::string, std::string>> picks = {
      {"tosca5k", "cat0"},
      {"tosca5k", "david0"},
      {"tosca5k", "victoria10"},
      {"shrec07-watertight", "024"} /* cup, genus 1 */,
      {"shrec07-watertight", "112"} /* chair */,
      {"shrec07-watertight", "305"} /* bust, 28k vertices */,
      {"shrec07-watertight", "284"} /* armadillo */,
      {"shrec07-watertight", "123"} /* octopus */};
  size_t found = 0;
  for (const auto& [set, name] : picks) {
    const SurfaceMesh mesh = load(set, name);
    if (mesh.n_vertices() == 0) continue;
    ++found;
    SCOPED_TRACE(set + "/" + name);
    const uint32_t target = std::max(1000u, mesh.n_vertices() / 4);
    const auto t0 = std::chrono::steady_clock::now();
    const SimplifyResult r = simplify_mesh(mesh, budget(target));
    std::printf("  %s/%s in %.1f ms (genus %lld)\n", set.c_str(), name.c_str(), 1e3 * seconds_since(t0),
                static_cast<long long>(mesh_topology(mesh).genus));
    expect_good_proxy(mesh, r, target, 0.0075);
  }
  if (found == 0) TM_SKIP_IF_MISSING("tosca5k and shrec07-watertight not found under $TOPOMATCH_DATA_DIR");
  EXPECT_EQ(found, picks.size());
}

TEST(Simplify, densely_subdivided_mesh_comes_back_to_its_budget) {
  const SurfaceMesh base = load("tosca5k", "horse0");
  if (base.n_vertices() == 0) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  for (const bool loop : {true, false}) {
    SCOPED_TRACE(loop ? "Loop" : "midpoint");
    const SurfaceMesh dense = subdivided(subdivided(base, loop), loop);
    ASSERT_GT(dense.n_vertices(), 79000u);
    const auto t0 = std::chrono::steady_clock::now();
    const SimplifyResult r = simplify_mesh(dense, budget(5000));
    std::printf("  horse0 %s-subdivided twice, %u vertices, to 5000 in %.1f ms\n", loop ? "Loop" : "midpoint",
                dense.n_vertices(), 1e3 * seconds_since(t0));
    expect_good_proxy(dense, r, 5000, 0.005);
  }
}

// The heat kernel signature of a 5k proxy of the 80k-vertex subdivided mesh against the 5k original,
// beside the distances from the original to another pose of its class and to another class.
TEST(Simplify, proxy_keeps_the_heat_kernel_signature) {
  struct Case {
    const char *model, *pose, *other;
  };
  const std::vector<Case> cases = {{"cat0", "cat1", "dog0"}, {"david0", "david1", "horse0"}};
  bool any = false;
  for (const Case& c : cases) {
    const SurfaceMesh original = load("tosca5k", c.model), pose = load("tosca5k", c.pose),
                      other = load("tosca5k", c.other);
    if (original.n_vertices() == 0) continue;
    any = true;
    SCOPED_TRACE(c.model);
    const HeatSignature s_original = heat_kernel_signature(original), s_pose = heat_kernel_signature(pose),
                        s_other = heat_kernel_signature(other);
    const double to_pose = heat_kernel_distance(s_original, s_pose),
                 to_other = heat_kernel_distance(s_original, s_other);
    for (const bool loop : {false, true}) {
      const SurfaceMesh dense = subdivided(subdivided(original, loop), loop);
      const SimplifyResult r = simplify_mesh(dense, budget(5000));
      const HeatSignature s_proxy = heat_kernel_signature(r.mesh);
      const double proxy = heat_kernel_distance(s_proxy, s_original);
      const double proxy_other = heat_kernel_distance(s_proxy, s_other);
      std::printf(
          "  %-6s heat distance: proxy of the %-8s 80k mesh %.4f; original to %s %.4f, to %s %.4f; proxy to %s %.4f\n",
          c.model, loop ? "Loop" : "midpoint", proxy, c.pose, to_pose, c.other, to_other, c.other, proxy_other);
      EXPECT_LT(proxy, proxy_other);
      EXPECT_LT(proxy, to_other);
      // The proxy stands for the same shape: far nearer to it than another pose is (Loop's smoothing
      // changes the shape a little itself).
      EXPECT_LT(proxy, 0.5 * to_pose);
    }
  }
  if (!any) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
}

TEST(Simplify, is_deterministic_to_the_byte) {
  const SurfaceMesh mesh = make_mesh(torus(1.0, 0.3, 120, 40));
  const SimplifyResult a = simplify_mesh(mesh, budget(700)), b = simplify_mesh(mesh, budget(700));
  ASSERT_EQ(a.mesh.n_vertices(), b.mesh.n_vertices());
  ASSERT_EQ(a.mesh.n_faces(), b.mesh.n_faces());
  EXPECT_EQ(std::memcmp(a.mesh.positions().data(), b.mesh.positions().data(), a.mesh.n_vertices() * sizeof(Vec3)), 0);
  EXPECT_EQ(a.mesh.triangles(), b.mesh.triangles());
  EXPECT_EQ(a.original_vertex, b.original_vertex);
  EXPECT_EQ(a.proxy_vertex, b.proxy_vertex);
  EXPECT_EQ(a.max_error, b.max_error);
  expect_good_proxy(mesh, a, 700, 0.005);
}

TEST(Simplify, mesh_within_budget_is_returned_unchanged) {
  const SurfaceMesh mesh = make_mesh(icosphere(3));  // 642 vertices
  for (const uint32_t target : {642u, 5000u}) {
    const SimplifyResult r = simplify_mesh(mesh, budget(target));
    EXPECT_EQ(r.mesh.positions(), mesh.positions());
    EXPECT_EQ(r.mesh.triangles(), mesh.triangles());
    EXPECT_EQ(r.collapses, 0u);
    EXPECT_EQ(r.max_error, 0.0);
    for (uint32_t v = 0; v < mesh.n_vertices(); ++v) {
      EXPECT_EQ(r.original_vertex[v], v);
      EXPECT_EQ(r.proxy_vertex[v], v);
    }
  }
  EXPECT_EQ(simplify_mesh(mesh, budget(641)).mesh.n_vertices(), 641u);
}

TEST(Simplify, check_callback_runs_and_stops_it) {
  const SurfaceMesh mesh = make_mesh(icosphere(5));  // 10242 vertices
  SimplifyOptions o = budget(500);
  int calls = 0;
  o.check = [&] { ++calls; };
  simplify_mesh(mesh, o);
  EXPECT_GE(calls, 3);
  for (const int stop_at : {1, 2}) {
    calls = 0;
    o.check = [&] {
      if (++calls == stop_at) fail(ErrorCode::kCancelled, "stopped");
    };
    EXPECT_EQ(code_of([&] { simplify_mesh(mesh, o); }), ErrorCode::kCancelled);
    EXPECT_EQ(calls, stop_at);
  }
}

TEST(Simplify, max_error_stops_before_the_budget) {
  const SurfaceMesh mesh = make_mesh(torus(1.0, 0.3, 120, 40));
  const SimplifyResult free = simplify_mesh(mesh, budget(100));
  EXPECT_EQ(free.mesh.n_vertices(), 100u);
  SimplifyOptions o = budget(100);
  o.max_error = free.max_error / 4;
  const SimplifyResult bounded = simplify_mesh(mesh, o);
  EXPECT_GT(bounded.mesh.n_vertices(), 150u);
  EXPECT_LT(bounded.mesh.n_vertices(), mesh.n_vertices() / 2) << "the flat-ish collapses still happen";
  EXPECT_LE(bounded.max_error, o.max_error);
  EXPECT_TRUE(bounded.mesh.is_valid());
  EXPECT_EQ(component_topology(bounded.mesh), component_topology(mesh));
}

TEST(Simplify, endpoint_placement_keeps_input_positions) {
  const SurfaceMesh mesh = make_mesh(torus(1.0, 0.3, 120, 40));
  SimplifyOptions o = budget(800);
  o.optimal_placement = false;
  const SimplifyResult r = simplify_mesh(mesh, o);
  for (uint32_t v = 0; v < r.mesh.n_vertices(); ++v)
    EXPECT_EQ(r.mesh.position(Vertex(v)), mesh.position(Vertex(r.original_vertex[v])));
  const Deviation endpoint = expect_good_proxy(mesh, r, 800, 0.005);
  const Deviation optimal = expect_good_proxy(mesh, simplify_mesh(mesh, budget(800)), 800, 0.005);
  EXPECT_LT(optimal.to_proxy, endpoint.to_proxy);
}

// Borders stay borders: every proxy vertex on a border is an original border vertex, where it was.
TEST(Simplify, open_surfaces_keep_their_borders) {
  const SurfaceMesh tube = make_mesh(open_cylinder(0.5, 2.0, 64, 60));
  const SurfaceMesh sheet = make_mesh(grid_plane(2.0, 1.0, 80, 40));
  for (const SurfaceMesh* mesh : {&tube, &sheet}) {
    const uint32_t target = mesh->n_vertices() / 8;
    const SimplifyResult r = simplify_mesh(*mesh, budget(target));
    expect_good_proxy(*mesh, r, target, 0.005);
    uint32_t border = 0;
    for (uint32_t v = 0; v < r.mesh.n_vertices(); ++v) {
      if (!r.mesh.is_boundary(Vertex(v))) continue;
      ++border;
      const Vertex u(r.original_vertex[v]);
      EXPECT_TRUE(mesh->is_boundary(u)) << "border vertex " << v;
      EXPECT_EQ(r.mesh.position(Vertex(v)), mesh->position(u)) << "border vertex " << v << " moved";
    }
    EXPECT_GT(border, 8u);
  }
}

// Small closed meshes, several components and very low budgets: always a valid mesh of the same
// topology, never a closed component below a tetrahedron.
TEST(Simplify, low_budgets_keep_every_component_valid) {
  TriangleSoup soup = torus(1.0, 0.4, 24, 12);
  const TriangleSoup extra[] = {icosphere(1, 0.3), tetrahedron(0.2), cube(0.5, 3), capped_cylinder(0.2, 1.0, 12, 6, 2)};
  double shift = 3;
  for (const TriangleSoup& s : extra) {
    const uint32_t base = static_cast<uint32_t>(soup.positions.size());
    for (auto q : s.positions) soup.positions.push_back({q[0] + shift, q[1], q[2]});
    for (auto t : s.triangles) soup.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    shift += 3;
  }
  const SurfaceMesh mesh = make_mesh(soup);
  const auto topology = component_topology(mesh);
  for (uint32_t target = mesh.n_vertices() - 1; target >= 4; target = target * 3 / 4) {
    SCOPED_TRACE(target);
    const SimplifyResult r = simplify_mesh(mesh, budget(target));
    ASSERT_TRUE(r.mesh.is_valid());
    EXPECT_EQ(component_topology(r.mesh), topology);
    EXPECT_GE(r.mesh.n_vertices(), std::min(mesh.n_vertices(), std::max(target, 4u * 5)));
    if (target >= 200) {
      EXPECT_EQ(r.mesh.n_vertices(), target);
    }
    EXPECT_GT(smallest_face_shape(r.mesh), 1e-3 * 0.999);
    EXPECT_FALSE(has_doubled_face(r.mesh));
  }
  // An isolated vertex stays, counts toward the budget and maps to itself.
  {
    std::vector<Vec3> p = make_mesh(icosphere(2)).positions();
    p.push_back(Vec3(5, 5, 5));
    const SurfaceMesh with_point = SurfaceMesh::from_triangles(p, make_mesh(icosphere(2)).triangles());
    const SimplifyResult r = simplify_mesh(with_point, budget(50));
    EXPECT_EQ(r.mesh.n_vertices(), 50u);
    const uint32_t last = r.mesh.n_vertices() - 1;
    EXPECT_TRUE(r.mesh.is_isolated(Vertex(last)));
    EXPECT_EQ(r.mesh.position(Vertex(last)), Vec3(5, 5, 5));
    EXPECT_EQ(r.original_vertex[last], with_point.n_vertices() - 1);
    EXPECT_EQ(r.proxy_vertex.back(), last);
  }
  // A closed component stops at a tetrahedron: the icosphere alone ends at 4 vertices.
  const SimplifyResult ico = simplify_mesh(make_mesh(icosphere(2)), budget(4));
  EXPECT_EQ(ico.mesh.n_vertices(), 4u);
  EXPECT_EQ(ico.mesh.n_faces(), 4u);
  EXPECT_EQ(mesh_topology(ico.mesh).euler_characteristic, 2);
}

TEST(Simplify, empty_tiny_and_bad_inputs_give_clear_errors) {
  const SurfaceMesh sphere = make_mesh(icosphere(2));
  EXPECT_EQ(code_of([&] { simplify_mesh(SurfaceMesh(), budget(100)); }), ErrorCode::kEmptyMesh);
  EXPECT_EQ(code_of([&] {
              simplify_mesh(SurfaceMesh::from_triangles({Vec3::Zero(), Vec3::UnitX()}, {}), budget(100));
            }),
            ErrorCode::kEmptyMesh);
  for (const uint32_t target : {0u, 1u, 3u})
    EXPECT_EQ(code_of([&] { simplify_mesh(sphere, budget(target)); }), ErrorCode::kInvalidArgument) << target;
  for (const double e : {-1e-3, static_cast<double>(NAN), HUGE_VAL}) {
    SimplifyOptions o = budget(10);
    o.max_error = e;
    EXPECT_EQ(code_of([&] { simplify_mesh(sphere, o); }), ErrorCode::kInvalidArgument) << e;
  }
  std::vector<Vec3> p = sphere.positions();
  p[7].y() = NAN;
  EXPECT_EQ(code_of([&] { simplify_mesh(SurfaceMesh::from_triangles(p, sphere.triangles()), budget(10)); }),
            ErrorCode::kNonFinite);
  // A lone triangle and a tetrahedron are already within any valid budget.
  const SurfaceMesh triangle = SurfaceMesh::from_triangles({Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY()}, {{0, 1, 2}});
  EXPECT_EQ(simplify_mesh(triangle, budget(4)).mesh.triangles(), triangle.triangles());
  const SurfaceMesh tet = make_mesh(tetrahedron());
  EXPECT_EQ(simplify_mesh(tet, budget(4)).mesh.triangles(), tet.triangles());
  // An open strip goes as far as it can without pinching its border: valid, still one disc.
  const SurfaceMesh strip = make_mesh(grid_plane(2.0, 1.0, 2, 1));  // 6 vertices, 4 triangles
  const SimplifyResult s = simplify_mesh(strip, budget(4));
  EXPECT_TRUE(s.mesh.is_valid());
  EXPECT_GE(s.mesh.n_vertices(), 4u);
  EXPECT_EQ(component_topology(s.mesh), component_topology(strip));
}

}  // namespace
}  // namespace topomatch
