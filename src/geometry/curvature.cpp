#include "geometry/curvature.h"

#include "geometry/measures.h"

#include <cmath>

namespace topomatch {
namespace {

double angle_between(const Vec3& u, const Vec3& v) { return std::atan2(u.cross(v).norm(), u.dot(v)); }

}  // namespace

std::vector<double> mixed_voronoi_areas(const SurfaceMesh& mesh) {
  std::vector<double> area(mesh.n_vertices(), 0.0);
  const auto& p = mesh.positions();
  for (const auto& t : mesh.triangles()) {
    const Vec3 x[3] = {p[t[0]], p[t[1]], p[t[2]]};
    const double ta = 0.5 * (x[1] - x[0]).cross(x[2] - x[0]).norm();
    if (!(ta > 0)) continue;
    double ang[3];
    for (int i = 0; i < 3; ++i) ang[i] = angle_between(x[(i + 1) % 3] - x[i], x[(i + 2) % 3] - x[i]);
    const int obtuse = ang[0] > M_PI / 2 ? 0 : ang[1] > M_PI / 2 ? 1 : ang[2] > M_PI / 2 ? 2 : -1;
    for (int i = 0; i < 3; ++i) {
      if (obtuse >= 0) {
        area[t[i]] += (i == obtuse ? 0.5 : 0.25) * ta;
        continue;
      }
      // Voronoi region of corner i: (|e_ij|^2 cot(angle k) + |e_ik|^2 cot(angle j)) / 8.
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      area[t[i]] += ((x[j] - x[i]).squaredNorm() / std::tan(ang[k]) + (x[k] - x[i]).squaredNorm() / std::tan(ang[j])) / 8.0;
    }
  }
  return area;
}

std::vector<double> gaussian_curvature(const SurfaceMesh& mesh) {
  const std::vector<double> area = mixed_voronoi_areas(mesh);
  std::vector<double> angle_sum(mesh.n_vertices(), 0.0);
  const auto& p = mesh.positions();
  for (const auto& t : mesh.triangles())
    for (int i = 0; i < 3; ++i)
      angle_sum[t[i]] += angle_between(p[t[(i + 1) % 3]] - p[t[i]], p[t[(i + 2) % 3]] - p[t[i]]);
  std::vector<double> k(mesh.n_vertices(), 0.0);
  for (uint32_t v = 0; v < mesh.n_vertices(); ++v) {
    if (mesh.is_isolated(Vertex(v)) || !(area[v] > 0)) continue;
    const double full = mesh.is_boundary(Vertex(v)) ? M_PI : 2.0 * M_PI;
    k[v] = (full - angle_sum[v]) / area[v];
  }
  return k;
}

std::vector<double> normalized_gaussian_curvature(const SurfaceMesh& mesh) {
  std::vector<double> k = gaussian_curvature(mesh);
  const double scale = total_area(mesh);  // K has units 1/length^2: K * area is scale free
  for (double& x : k) x = 1.0 - 1.0 / (1.0 + std::abs(x * scale));
  return k;
}

}  // namespace topomatch
