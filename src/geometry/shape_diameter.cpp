#include "geometry/shape_diameter.h"

#include "core/error.h"
#include "geometry/measures.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace topomatch {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

void check_shape_diameter_options(const ShapeDiameterOptions& o) {
  if (!(o.cone_angle_deg > 0 && o.cone_angle_deg < 180))
    fail(ErrorCode::kInvalidArgument, "SDF: cone_angle_deg must be in (0, 180)");
  if (o.rays < 1 || o.rays > kMaxSdfRays)
    fail(ErrorCode::kInvalidArgument, "SDF: rays must be in [1, " + std::to_string(kMaxSdfRays) + "]");
  if (!(o.outlier_std_devs > 0)) fail(ErrorCode::kInvalidArgument, "SDF: outlier_std_devs must be > 0");
}

std::vector<ConeRay> cone_rays(const ShapeDiameterOptions& o) {
  check_shape_diameter_options(o);
  const double half = 0.5 * o.cone_angle_deg * kPi / 180.0;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  std::vector<ConeRay> rays(o.rays);
  for (uint32_t i = 0; i < o.rays; ++i) {
    // Evenly spaced in angle over (0, half], mid-step, so no ray lies on the axis (whose weight
    // 1 / angle would be infinite). Denser near the axis than equal-area rings: the long central
    // rays, which the weights favour, are not all taken for outliers (on a sphere equal-area
    // rings gave 0.77 of the diameter, these 0.97).
    const double theta = half * (i + 0.5) / o.rays, phi = golden * i;
    const double c = std::cos(theta);
    const double s = std::sin(theta);
    rays[i].direction = Vec3(s * std::cos(phi), s * std::sin(phi), c);
    rays[i].angle = theta;
    rays[i].weight = 1.0 / theta;  // Shapira 2008: weights are the inverse of the angle to the axis
  }
  return rays;
}

ShapeDiameter::ShapeDiameter(const SurfaceMesh& mesh, const ShapeDiameterOptions& options)
    : options_(options), bvh_(mesh), normals_(face_normals(mesh)), rays_(cone_rays(options)) {
  const uint32_t n = mesh.n_faces();
  centroids_.resize(n);
  tangents_.resize(n);
  for (uint32_t f = 0; f < n; ++f) {
    const auto& t = mesh.triangles()[f];
    const Vec3 &a = mesh.position(Vertex(t[0])), &b = mesh.position(Vertex(t[1])), &c = mesh.position(Vertex(t[2]));
    centroids_[f] = (a + b + c) / 3.0;
    // The azimuth frame: the first edge, in the face's plane already (so orthogonal to the normal).
    const Vec3 e = b - a;
    const double len = e.norm();
    tangents_[f] = len > 0 ? Vec3(e / len) : Vec3::Zero();
  }
}

ShapeDiameterSample ShapeDiameter::at_face(Face f) const {
  if (!f.is_valid() || f.idx >= n_faces()) fail(ErrorCode::kInvalidArgument, "SDF: face out of range");
  ShapeDiameterSample out;
  const Vec3& normal = normals_[f.idx];
  if (normal.squaredNorm() == 0 || tangents_[f.idx].squaredNorm() == 0) return out;
  const Vec3 axis = -normal;  // inward: repair orients closed meshes outward
  const Vec3& tangent = tangents_[f.idx];
  const Vec3 bitangent = axis.cross(tangent);
  struct Length {
    double length, weight;
  };
  Length lengths[1024];
  uint32_t hits = 0;
  Ray ray;
  ray.origin = centroids_[f.idx];
  ray.ignore = f;
  for (const ConeRay& r : rays_) {
    ray.direction = r.direction.x() * tangent + r.direction.y() * bitangent + r.direction.z() * axis;
    const RayHit hit = bvh_.closest_hit(ray);
    if (!hit.hit()) continue;  // escaped through a hole or an open boundary
    // The wall reached must face away from the origin (its outward normal along the ray): a
    // front-facing hit means the ray left the volume and met another part from outside.
    if (!(normals_[hit.face.idx].dot(ray.direction) > 0)) continue;
    lengths[hits++] = {hit.t * ray.direction.norm(), r.weight};
  }
  out.rays_hit = hits;
  if (hits == 0) return out;
  // Outliers: more than outlier_std_devs standard deviations from the median (Shapira Sec. 3).
  double sorted[1024];
  double mean = 0;
  for (uint32_t i = 0; i < hits; ++i) {
    sorted[i] = lengths[i].length;
    mean += sorted[i];
  }
  mean /= hits;
  std::sort(sorted, sorted + hits);
  const double median = hits % 2 ? sorted[hits / 2] : 0.5 * (sorted[hits / 2 - 1] + sorted[hits / 2]);
  double var = 0;
  for (uint32_t i = 0; i < hits; ++i) var += (lengths[i].length - mean) * (lengths[i].length - mean);
  const double limit = options_.outlier_std_devs * std::sqrt(var / hits);
  double sum = 0, weights = 0;
  for (uint32_t i = 0; i < hits; ++i) {
    if (std::abs(lengths[i].length - median) > limit) continue;
    sum += lengths[i].weight * lengths[i].length;
    weights += lengths[i].weight;
    ++out.rays_used;
  }
  if (out.rays_used > 0) out.value = sum / weights;
  return out;
}

}  // namespace topomatch
