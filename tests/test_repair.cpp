// Repair of triangle soups: each step on its own, and the guarantee that the result is valid.
#include "core/error.h"
#include "mesh/repair.h"
#include "mesh/topology.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace topomatch {
namespace {

TriangleSoup soup(std::vector<std::array<double, 3>> p, std::vector<std::array<uint32_t, 3>> t) {
  TriangleSoup s;
  s.positions = std::move(p);
  s.triangles = std::move(t);
  return s;
}

TriangleSoup cube_soup() {
  return soup({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
              {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
               {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}});
}

// Every face gets its own three vertices, as an STL file stores them.
TriangleSoup unwelded(const TriangleSoup& in) {
  TriangleSoup out;
  for (const auto& t : in.triangles) {
    const uint32_t b = static_cast<uint32_t>(out.positions.size());
    for (uint32_t v : t) out.positions.push_back(in.positions[v]);
    out.triangles.push_back({b, b + 1, b + 2});
  }
  return out;
}

double signed_volume(const SurfaceMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles())
    v += m.position(Vertex(t[0])).dot(m.position(Vertex(t[1])).cross(m.position(Vertex(t[2]))));
  return v / 6;
}

TEST(Repair, clean_cube_is_unchanged) {
  const RepairedMesh r = repair_mesh(cube_soup());
  EXPECT_TRUE(r.mesh.is_valid());
  EXPECT_EQ(r.mesh.n_vertices(), 8u);
  EXPECT_EQ(r.mesh.n_faces(), 12u);
  EXPECT_EQ(r.report.vertices_welded, 0u);
  EXPECT_EQ(r.report.faces_flipped, 0u);
  EXPECT_NEAR(signed_volume(r.mesh), 1.0, 1e-12);
  EXPECT_TRUE(mesh_topology(r.mesh).closed);
}

TEST(Repair, welds_stl_style_vertices_within_tolerance) {
  TriangleSoup s = unwelded(cube_soup());
  std::mt19937_64 rng(7);
  for (auto& p : s.positions)
    for (double& x : p) x += (static_cast<double>(rng() % 1000) / 1000.0 - 0.5) * 1e-9;  // far below 1e-7 * diag
  const RepairedMesh r = repair_mesh(s);
  EXPECT_EQ(r.mesh.n_vertices(), 8u);
  EXPECT_EQ(r.report.vertices_welded, 36u - 8u);
  EXPECT_TRUE(mesh_topology(r.mesh).closed);
  EXPECT_EQ(mesh_topology(r.mesh).genus, 0);
}

TEST(Repair, weld_off_keeps_stl_faces_apart) {
  RepairOptions o;
  o.weld_vertices = false;
  const RepairedMesh r = repair_mesh(unwelded(cube_soup()), o);
  EXPECT_EQ(r.mesh.n_vertices(), 36u);
  EXPECT_EQ(mesh_topology(r.mesh).components, 12u);
}

TEST(Repair, exact_weld_with_zero_tolerance) {
  RepairOptions o;
  o.weld_tolerance = 0;
  const RepairedMesh r = repair_mesh(unwelded(cube_soup()), o);
  EXPECT_EQ(r.mesh.n_vertices(), 8u);
}

// Pairs of unreferenced vertices (they are welded too, and leave the bounding box alone) at a
// distance just under or just over the tolerance. Their midpoints step by 3.01 tol along the
// diagonal, so against a grid of cells about tol wide the pairs straddle cell boundaries in every
// phase, on one, two or three axes at once; the pairs stay more than tol apart from each other.
TriangleSoup pairs_at_distance(double tol, double distance_in_tols) {
  TriangleSoup s = soup({{0, 0, 0}, {3, 0, 0}, {0, 4, 0}}, {{0, 1, 2}});  // diagonal 5
  const std::vector<std::array<double, 3>> dirs = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1},  {1, 1, 0},  {0, 1, -1},
                                                   {1, 0, 1}, {1, 1, 1}, {1, -1, 1}, {-2, 1, 3}, {3, 1, 0.5}};
  for (int i = 0; i < 600; ++i) {
    const auto& d = dirs[i % dirs.size()];
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double half = 0.5 * distance_in_tols * tol / len;
    const double c = 1 + 3.01 * tol * i;
    s.positions.push_back({c - half * d[0], c - half * d[1], c - half * d[2]});
    s.positions.push_back({c + half * d[0], c + half * d[1], c + half * d[2]});
  }
  return s;
}

TEST(Repair, weld_merges_exactly_the_pairs_within_tolerance_across_cell_boundaries) {
  RepairOptions o;
  o.weld_tolerance = 1e-3;
  const double tol = o.weld_tolerance * 5.0;  // the same product repair forms
  const RepairedMesh in = repair_mesh(pairs_at_distance(tol, 0.999), o);
  EXPECT_EQ(in.report.vertices_welded, 600u);
  const RepairedMesh out = repair_mesh(pairs_at_distance(tol, 1.001), o);
  EXPECT_EQ(out.report.vertices_welded, 0u);
  // Far from the origin (cells counted from 0 in units of tol run into the millions).
  TriangleSoup far = pairs_at_distance(tol, 0.999);
  for (auto& p : far.positions)
    for (double& x : p) x += 2e4;
  EXPECT_EQ(repair_mesh(far, o).report.vertices_welded, 600u);
  // A chain of 0.999 tol steps is one cluster, represented by its lowest index.
  TriangleSoup chain = soup({{0, 0, 0}, {3, 0, 0}, {0, 4, 0}}, {{0, 1, 2}, {3, 4, 5}});
  for (int i = 0; i < 3; ++i) chain.positions.push_back({1 + 0.999 * tol * i, 1, 0});
  const RepairedMesh c = repair_mesh(chain, o);
  EXPECT_EQ(c.report.vertices_welded, 2u);
  EXPECT_EQ(c.mesh.n_faces(), 1u);  // the chain's face collapsed
  EXPECT_EQ(c.report.degenerate_faces_removed, 1u);
}

TEST(Repair, drops_degenerate_and_duplicate_faces) {
  TriangleSoup s = cube_soup();
  s.triangles.push_back({0, 0, 1});           // repeated corner
  s.positions.push_back({0.5, 0, 0});         // collinear with 0 and 1
  s.triangles.push_back({0, 1, 8});           // zero area
  s.triangles.push_back({0, 2, 1});           // exact duplicate
  s.triangles.push_back({0, 1, 2});           // duplicate with the other orientation
  const RepairedMesh r = repair_mesh(s);
  EXPECT_EQ(r.report.degenerate_faces_removed, 2u);
  EXPECT_EQ(r.report.duplicate_faces_removed, 2u);
  EXPECT_EQ(r.mesh.n_faces(), 12u);
  EXPECT_EQ(r.report.unreferenced_vertices_removed, 0u);  // vertex 8 was referenced, by a dropped face
  EXPECT_EQ(r.mesh.n_vertices(), 8u);
  EXPECT_TRUE(mesh_topology(r.mesh).closed);
}

TEST(Repair, zero_area_cap_is_split_away_and_the_surface_stays_closed) {
  // Cube whose bottom diagonal 0-2 has its midpoint m as a vertex on one side only: the face
  // (2, 0, m) has zero area. Dropping it would open a hole; splitting the face across 0-2 does not.
  TriangleSoup s = cube_soup();
  s.positions.push_back({0.5, 0.5, 0});  // m = 8
  s.triangles[1] = {0, 3, 8};
  s.triangles.push_back({8, 3, 2});
  s.triangles.push_back({2, 0, 8});
  const RepairedMesh r = repair_mesh(s);
  EXPECT_EQ(r.report.degenerate_faces_removed, 1u);
  EXPECT_TRUE(mesh_topology(r.mesh).closed);
  EXPECT_EQ(r.mesh.n_faces(), 14u);
  EXPECT_EQ(r.mesh.n_vertices(), 9u);
  EXPECT_NEAR(signed_volume(r.mesh), 1.0, 1e-12);
}

TEST(Repair, clean_mesh_keeps_its_vertex_numbering) {
  const TriangleSoup s = cube_soup();
  const RepairedMesh r = repair_mesh(s);
  for (uint32_t v = 0; v < 8; ++v)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(r.mesh.position(Vertex(v))[k], s.positions[v][k]);
  EXPECT_EQ(r.mesh.triangles(), s.triangles);
}

TEST(Repair, fixes_flipped_faces_and_orients_outward) {
  TriangleSoup s = cube_soup();
  std::swap(s.triangles[3][1], s.triangles[3][2]);
  std::swap(s.triangles[7][1], s.triangles[7][2]);
  const RepairedMesh r = repair_mesh(s);
  EXPECT_EQ(r.report.faces_flipped, 2u);
  EXPECT_NEAR(signed_volume(r.mesh), 1.0, 1e-12);
  // All faces inside out: the whole component is flipped back to outward.
  TriangleSoup inside = cube_soup();
  for (auto& t : inside.triangles) std::swap(t[1], t[2]);
  const RepairedMesh r2 = repair_mesh(inside);
  EXPECT_EQ(r2.report.faces_flipped, 12u);
  EXPECT_NEAR(signed_volume(r2.mesh), 1.0, 1e-12);
}

TEST(Repair, splits_edge_shared_by_three_faces) {
  // A "book" of three pages on the spine 0-1.
  TriangleSoup s = soup({{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}},
                        {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  const RepairedMesh r = repair_mesh(s);
  EXPECT_TRUE(r.mesh.is_valid());
  EXPECT_EQ(r.report.non_manifold_edges_split, 1u);
  EXPECT_EQ(r.mesh.n_faces(), 3u);
  EXPECT_GT(r.mesh.n_vertices(), 5u);
}

TEST(Repair, splits_vertex_joining_two_cones) {
  // Two tetrahedra sharing only vertex 0.
  TriangleSoup s = soup({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}},
                        {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 4, 5}, {0, 6, 4}, {0, 5, 6}, {4, 6, 5}});
  const RepairedMesh r = repair_mesh(s);
  EXPECT_TRUE(r.mesh.is_valid());
  EXPECT_EQ(r.report.non_manifold_vertices_split, 1u);
  EXPECT_EQ(r.mesh.n_vertices(), 8u);
  const MeshTopology t = mesh_topology(r.mesh);
  EXPECT_EQ(t.components, 2u);
  EXPECT_TRUE(t.closed);
}

TEST(Repair, splits_bowtie_of_two_open_triangles) {
  TriangleSoup s = soup({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}});
  const RepairedMesh r = repair_mesh(s);
  EXPECT_TRUE(r.mesh.is_valid());
  EXPECT_EQ(r.mesh.n_vertices(), 6u);
}

TEST(Repair, cuts_a_moebius_strip_into_a_valid_open_mesh) {
  TriangleSoup s;
  const int n = 24;
  for (int i = 0; i < n; ++i) {
    const double u = 2 * M_PI * i / n;
    for (int side = -1; side <= 1; side += 2) {
      const double w = 0.3 * side;
      s.positions.push_back({(1 + w * std::cos(u / 2)) * std::cos(u), (1 + w * std::cos(u / 2)) * std::sin(u),
                             w * std::sin(u / 2)});
    }
  }
  for (int i = 0; i < n; ++i) {
    uint32_t a = 2 * i, b = 2 * i + 1;
    uint32_t c = 2 * ((i + 1) % n), d = 2 * ((i + 1) % n) + 1;
    if (i == n - 1) std::swap(c, d);  // the half twist
    s.triangles.push_back({a, b, d});
    s.triangles.push_back({a, d, c});
  }
  const RepairedMesh r = repair_mesh(s);
  EXPECT_TRUE(r.mesh.is_valid());
  EXPECT_FALSE(r.report.orientable);
  EXPECT_EQ(r.mesh.n_faces(), static_cast<uint32_t>(2 * n));
}

TEST(Repair, keeps_largest_component_on_request) {
  TriangleSoup s = cube_soup();
  const uint32_t b = static_cast<uint32_t>(s.positions.size());
  for (auto p : std::vector<std::array<double, 3>>{{5, 0, 0}, {6, 0, 0}, {5, 1, 0}, {5, 0, 1}}) s.positions.push_back(p);
  for (auto t : std::vector<std::array<uint32_t, 3>>{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}})
    s.triangles.push_back({b + t[0], b + t[1], b + t[2]});
  EXPECT_EQ(mesh_topology(repair_mesh(s).mesh).components, 2u);
  RepairOptions o;
  o.keep_largest_component = true;
  const RepairedMesh r = repair_mesh(s, o);
  EXPECT_EQ(r.report.components_removed, 1u);
  EXPECT_EQ(r.mesh.n_faces(), 12u);
  EXPECT_EQ(r.mesh.n_vertices(), 8u);
}

TEST(Repair, removes_unreferenced_vertices) {
  TriangleSoup s = cube_soup();
  s.positions.push_back({9, 9, 9});
  const RepairedMesh r = repair_mesh(s);
  EXPECT_EQ(r.report.unreferenced_vertices_removed, 1u);
  EXPECT_EQ(r.mesh.n_vertices(), 8u);
}

TEST(Repair, rejects_nan_empty_and_fully_degenerate_input) {
  auto code_of = [](const TriangleSoup& s) {
    try {
      repair_mesh(s);
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::kInternal;
  };
  TriangleSoup nan = cube_soup();
  nan.positions[3][1] = std::nan("");
  EXPECT_EQ(code_of(nan), ErrorCode::kNonFinite);
  EXPECT_EQ(code_of(soup({{0, 0, 0}}, {})), ErrorCode::kEmptyMesh);
  EXPECT_EQ(code_of(soup({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1, 2}})), ErrorCode::kEmptyMesh);
  EXPECT_EQ(code_of(soup({{1, 1, 1}, {1, 1, 1}, {1, 1, 1}}, {{0, 1, 2}})), ErrorCode::kEmptyMesh);
  EXPECT_EQ(code_of(soup({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1, 7}})), ErrorCode::kOutOfRange);
}

TEST(Repair, random_soups_always_give_a_valid_mesh_or_a_clean_error) {
  std::mt19937_64 rng(12345);
  for (int trial = 0; trial < 300; ++trial) {
    TriangleSoup s;
    const uint32_t nv = 3 + rng() % 12, nf = 1 + rng() % 30;
    for (uint32_t i = 0; i < nv; ++i)
      s.positions.push_back({static_cast<double>(rng() % 3), static_cast<double>(rng() % 3), static_cast<double>(rng() % 3)});
    for (uint32_t f = 0; f < nf; ++f)
      s.triangles.push_back({static_cast<uint32_t>(rng() % nv), static_cast<uint32_t>(rng() % nv), static_cast<uint32_t>(rng() % nv)});
    try {
      const RepairedMesh r = repair_mesh(s);
      EXPECT_TRUE(r.mesh.is_valid()) << "trial " << trial;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kEmptyMesh) << "trial " << trial << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace topomatch
