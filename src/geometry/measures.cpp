#include "geometry/measures.h"

#include "core/error.h"

#include <cmath>

namespace topomatch {

BoundingBox bounding_box(const SurfaceMesh& mesh) {
  BoundingBox box;
  if (mesh.n_vertices() == 0) return box;
  box.min = box.max = mesh.position(Vertex(0));
  for (const Vec3& p : mesh.positions()) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

std::vector<double> face_areas(const SurfaceMesh& mesh) {
  std::vector<double> areas(mesh.n_faces());
  const auto& p = mesh.positions();
  for (uint32_t f = 0; f < mesh.n_faces(); ++f) {
    const auto& t = mesh.triangles()[f];
    areas[f] = 0.5 * (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).norm();
  }
  return areas;
}

double total_area(const SurfaceMesh& mesh) {
  double sum = 0;
  for (double a : face_areas(mesh)) sum += a;
  return sum;
}

std::vector<Vec3> face_normals(const SurfaceMesh& mesh) {
  std::vector<Vec3> normals(mesh.n_faces());
  const auto& p = mesh.positions();
  for (uint32_t f = 0; f < mesh.n_faces(); ++f) {
    const auto& t = mesh.triangles()[f];
    const Vec3 n = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    const double len = n.norm();
    normals[f] = len > 0 ? Vec3(n / len) : Vec3::Zero();
  }
  return normals;
}

std::vector<Vec3> vertex_normals(const SurfaceMesh& mesh) {
  std::vector<Vec3> normals(mesh.n_vertices(), Vec3::Zero());
  const auto& p = mesh.positions();
  for (uint32_t f = 0; f < mesh.n_faces(); ++f) {
    const auto& t = mesh.triangles()[f];
    const Vec3 n = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);  // length = 2 * area: area weighting
    for (uint32_t v : t) normals[v] += n;
  }
  for (Vec3& n : normals) {
    const double len = n.norm();
    if (len > 0) n /= len;
  }
  return normals;
}

std::vector<double> vertex_areas(const SurfaceMesh& mesh) {
  std::vector<double> areas(mesh.n_vertices(), 0.0);
  const std::vector<double> fa = face_areas(mesh);
  for (uint32_t f = 0; f < mesh.n_faces(); ++f)
    for (uint32_t v : mesh.triangles()[f]) areas[v] += fa[f] / 3.0;
  return areas;
}

Vec3 surface_centroid(const SurfaceMesh& mesh) {
  Vec3 c = Vec3::Zero();
  double area = 0;
  const auto& p = mesh.positions();
  const std::vector<double> fa = face_areas(mesh);
  for (uint32_t f = 0; f < mesh.n_faces(); ++f) {
    const auto& t = mesh.triangles()[f];
    c += fa[f] * (p[t[0]] + p[t[1]] + p[t[2]]) / 3.0;
    area += fa[f];
  }
  return area > 0 ? Vec3(c / area) : c;
}

SurfaceMesh normalized_to_unit_area(const SurfaceMesh& mesh) {
  const double area = total_area(mesh);
  if (!(area > 0) || !std::isfinite(area)) fail(ErrorCode::kInvalidMesh, "the mesh has no area to normalise");
  const double s = 1.0 / std::sqrt(area);
  const Vec3 c = surface_centroid(mesh);
  std::vector<Vec3> pos(mesh.positions());
  for (Vec3& x : pos) x = (x - c) * s;
  return SurfaceMesh::from_triangles(std::move(pos), mesh.triangles());
}

}  // namespace topomatch
