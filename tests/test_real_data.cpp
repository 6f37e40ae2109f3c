// Every mesh of the real evaluation sets loads, repairs and has the topology the sets' README
// states: SHREC 2007 watertight models are closed, manifold, one component (cups genus 1, chairs
// genus 1-4, the rest mostly genus 0); TOSCA models are closed single components.
#include "geodesic/surface_centre.h"
#include "geometry/measures.h"
#include "io/mesh_io.h"
#include "mesh/repair.h"
#include "mesh/topology.h"
#include "support/shared_data.h"

#include "support/missing.h"
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

namespace topomatch {
namespace {

struct SetSummary {
  size_t meshes = 0;
  std::map<std::string, std::map<int64_t, int>> genus_by_class;
};

// Meshes whose source files have holes (checked on the raw file: edges used by one face only).
bool open_in_source(const std::string& path) { return path.size() >= 15 && path.compare(path.size() - 15, 15, "/victoria10.off") == 0; }

SetSummary check_set(const std::string& set, size_t expected_count) {
  SetSummary summary;
  const auto rows = topomatch::testing::labelled_set(set);
  if (rows.empty()) return summary;
  EXPECT_EQ(rows.size(), expected_count);
  for (const auto& row : rows) {
    SCOPED_TRACE(row.path);
    try {
      const TriangleSoup soup = read_mesh_file(row.path, MeshFormat::kAuto);
      const RepairedMesh r = repair_mesh(soup);
      EXPECT_TRUE(r.mesh.is_valid());
      const MeshTopology t = mesh_topology(r.mesh);
      EXPECT_EQ(t.components, 1u);
      EXPECT_EQ(t.closed, !open_in_source(row.path)) << t.boundary_loops << " boundary loops";
      EXPECT_EQ(r.report.non_manifold_edges_split, 0u);
      EXPECT_GT(total_area(r.mesh), 0.0);
      ++summary.genus_by_class[row.label][t.genus];
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
    ++summary.meshes;
  }
  return summary;
}

TEST(RealData, shrec07_watertight_meshes_are_closed_single_components) {
  const SetSummary s = check_set("shrec07-watertight", 400);
  if (s.meshes == 0) TM_SKIP_IF_MISSING("shrec07-watertight not found under $TOPOMATCH_DATA_DIR (scripts/test.sh unpacks it)");
  ASSERT_EQ(s.genus_by_class.size(), 20u);
  // Cups have a handle, except four whose source files are genus 0 (025, 030, 035, 040: checked on
  // the raw files' Euler characteristic); chairs have genus 1 to 4.
  const std::map<int64_t, int> cups = {{0, 4}, {1, 16}};
  EXPECT_EQ(s.genus_by_class.at("cup"), cups);
  for (const auto& [genus, n] : s.genus_by_class.at("chair")) {
    EXPECT_GE(genus, 1) << n << " chairs";
    EXPECT_LE(genus, 4) << n << " chairs";
  }
  int genus0 = 0;
  for (const auto& [label, hist] : s.genus_by_class) {
    auto it = hist.find(0);
    if (it != hist.end()) genus0 += it->second;
  }
  EXPECT_GT(genus0, 200) << "most models are genus 0";
}

TEST(RealData, tosca_meshes_are_closed_single_components) {
  const SetSummary s = check_set("tosca5k", 81);
  if (s.meshes == 0) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR (scripts/test.sh unpacks it)");
  EXPECT_EQ(s.genus_by_class.size(), 9u);
}

// The thesis's hierarchical centre search against the exact argmin of the integral geodesic, on
// the smallest real meshes of each set (the exact search costs one distance field per vertex).
TEST(RealData, hierarchical_centre_is_within_one_percent_of_the_exact_minimum) {
  std::vector<std::pair<size_t, std::string>> by_size;
  for (const std::string set : {"shrec07-watertight", "tosca5k"}) {
    std::vector<std::pair<size_t, std::string>> sizes;
    for (const auto& row : topomatch::testing::labelled_set(set))
      sizes.push_back({read_mesh_file(row.path, MeshFormat::kAuto).positions.size(), row.path});
    std::sort(sizes.begin(), sizes.end());
    for (size_t i = 0; i < std::min<size_t>(3, sizes.size()); ++i) by_size.push_back(sizes[i]);
  }
  if (by_size.empty()) TM_SKIP_IF_MISSING("real data not found under $TOPOMATCH_DATA_DIR");
  for (const auto& [n, path] : by_size) {
    SCOPED_TRACE(path);
    const SurfaceMesh mesh = repair_mesh(read_mesh_file(path, MeshFormat::kAuto)).mesh;
    const SurfaceCentre h = hierarchical_surface_centre(mesh);
    const SurfaceCentre e = exact_surface_centre(mesh);
    IntegralGeodesicSolver solver(mesh, SurfaceCentreOptions().integral);
    const SurfaceCentre s = sampled_surface_centre(solver, mesh);
    EXPECT_LE(h.integral_geodesic, e.integral_geodesic * 1.01) << n << " vertices";
    EXPECT_LE(s.integral_geodesic, e.integral_geodesic * 1.01) << n << " vertices, sampled";
    EXPECT_LT(s.evaluations, h.evaluations);
    EXPECT_GE(h.integral_geodesic, e.integral_geodesic * (1 - 1e-12));
    EXPECT_LT(h.evaluations, e.evaluations);
  }
}

}  // namespace
}  // namespace topomatch
