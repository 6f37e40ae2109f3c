// Per-face and per-vertex measures of a SurfaceMesh: areas, normals, bounding box, scale.
#pragma once

#include "mesh/surface_mesh.h"

#include <vector>

namespace topomatch {

struct BoundingBox {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  double diagonal() const { return (max - min).norm(); }
};

BoundingBox bounding_box(const SurfaceMesh& mesh);
std::vector<double> face_areas(const SurfaceMesh& mesh);
double total_area(const SurfaceMesh& mesh);
std::vector<Vec3> face_normals(const SurfaceMesh& mesh);    // unit; zero for a zero-area face
std::vector<Vec3> vertex_normals(const SurfaceMesh& mesh);  // area-weighted face normals, unit
// Barycentric vertex areas: a third of each incident face. Sums to total_area.
std::vector<double> vertex_areas(const SurfaceMesh& mesh);
// Area-weighted centroid of the surface.
Vec3 surface_centroid(const SurfaceMesh& mesh);
// Copy of the mesh translated to its surface centroid and scaled to total area 1: the
// normalisation every scale-invariant descriptor starts from.
SurfaceMesh normalized_to_unit_area(const SurfaceMesh& mesh);

}  // namespace topomatch
