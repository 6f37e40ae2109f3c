// Repair of a triangle soup into something SurfaceMesh::from_triangles accepts: welded,
// without degenerate or duplicate faces, edge- and vertex-manifold, consistently oriented,
// optionally reduced to its largest connected component. Every step is counted in the report.
#pragma once

#include "io/triangle_soup.h"
#include "mesh/surface_mesh.h"

#include <cstdint>

namespace topomatch {

struct RepairOptions {
  bool weld_vertices = true;
  double weld_tolerance = 1e-7;  // relative to the bounding-box diagonal; 0 welds exact copies only
  bool remove_degenerate_faces = true;
  bool remove_duplicate_faces = true;
  bool split_non_manifold = true;  // must stay on for from_triangles to succeed on such input
  bool fix_orientation = true;
  bool keep_largest_component = false;  // false keeps every component
};

struct RepairReport {
  uint32_t input_vertices = 0;
  uint32_t input_faces = 0;
  uint32_t vertices_welded = 0;          // vertices merged into another
  uint32_t degenerate_faces_removed = 0; // repeated corner or zero area
  uint32_t duplicate_faces_removed = 0;  // same vertex set as an earlier face
  uint32_t non_manifold_edges_split = 0;
  uint32_t non_manifold_vertices_split = 0;
  uint32_t faces_flipped = 0;            // to make orientation consistent
  uint32_t components_removed = 0;       // with keep_largest_component
  uint32_t unreferenced_vertices_removed = 0;
  bool orientable = true;                // false if some component is not orientable
};

struct RepairedMesh {
  SurfaceMesh mesh;
  RepairReport report;
};

// Throws Error(kNonFinite) if a coordinate is NaN/Inf, Error(kEmptyMesh) if no face survives.
RepairedMesh repair_mesh(const TriangleSoup& soup, const RepairOptions& options = {});

}  // namespace topomatch
