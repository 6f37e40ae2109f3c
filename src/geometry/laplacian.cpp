#include "geometry/laplacian.h"

#include <algorithm>
#include <cmath>

namespace topomatch {

double cotangent(const Vec3& u, const Vec3& v) {
  const double sin_scaled = u.cross(v).norm();
  const double cos_scaled = u.dot(v);
  // A zero-area corner would give an infinite weight; bounding |cot| at 1e6 keeps every entry finite.
  const double floor = 1e-12 * std::max(u.squaredNorm(), v.squaredNorm());
  if (sin_scaled <= floor) return cos_scaled >= 0.0 ? 1e6 : -1e6;
  return std::clamp(cos_scaled / sin_scaled, -1e6, 1e6);
}

bool degenerate_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return !((b - a).cross(c - a).norm() > 1e-12 * longest);
}

Eigen::SparseMatrix<double> cotangent_laplacian(const SurfaceMesh& mesh, bool skip_degenerate) {
  const uint32_t n = mesh.n_vertices();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(mesh.n_faces()) * 12);
  const auto& p = mesh.positions();
  for (const auto& t : mesh.triangles()) {
    if (skip_degenerate && degenerate_triangle(p[t[0]], p[t[1]], p[t[2]])) continue;
    for (int i = 0; i < 3; ++i) {
      // The corner at t[i] is opposite the edge (t[j], t[k]).
      const uint32_t a = t[i], b = t[(i + 1) % 3], c = t[(i + 2) % 3];
      const double w = 0.5 * cotangent(p[b] - p[a], p[c] - p[a]);
      entries.emplace_back(b, c, -w);
      entries.emplace_back(c, b, -w);
      entries.emplace_back(b, b, w);
      entries.emplace_back(c, c, w);
    }
  }
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(entries.begin(), entries.end());
  L.makeCompressed();
  return L;
}

std::vector<double> lumped_mass(const SurfaceMesh& mesh, bool skip_degenerate) {
  std::vector<double> mass(mesh.n_vertices(), 0.0);
  const auto& p = mesh.positions();
  for (const auto& t : mesh.triangles()) {
    if (skip_degenerate && degenerate_triangle(p[t[0]], p[t[1]], p[t[2]])) continue;
    const double third = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).norm() / 6.0;
    for (uint32_t v : t) mass[v] += third;
  }
  return mass;
}

double mean_edge_length(const SurfaceMesh& mesh) {
  const uint32_t ne = mesh.n_edges();
  if (ne == 0) return 0.0;
  double sum = 0.0;
  for (uint32_t e = 0; e < ne; ++e) {
    const Halfedge h = mesh.halfedge(Edge(e), 0);
    sum += (mesh.position(mesh.to_vertex(h)) - mesh.position(mesh.from_vertex(h))).norm();
  }
  return sum / ne;
}

}  // namespace topomatch
