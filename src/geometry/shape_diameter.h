// The Shape Diameter Function (Shapira, Shamir & Cohen-Or 2008, "Consistent mesh partitioning and
// skeletonisation using the shape diameter function", Sec. 3), as Hong & Kim (seed 001, Sec. 3.2)
// use it: from the centroid of a face, rays in a cone around the inward normal (opening angle
// 120 degrees, 30 rays); a ray counts only if the face it hits first has its outward normal
// along the ray (it reached the opposite wall from inside; otherwise it left through a gap or hit
// the outside of another part); lengths farther than one standard deviation from their median are
// outliers; the SDF is the mean of the rest weighted by the inverse of each ray's angle to the
// cone's axis (Shapira's weights). No log normalisation here (Hong & Kim's Eq. 2 divides by the
// root of the area instead: topological_strings.h).
//
// The rays are deterministic: evenly spaced in their angle to the axis, at the golden angle in
// azimuth, the azimuth measured from the face's first edge.
// That frame moves with the mesh, so the SDF is invariant to rotation and translation up to
// rounding, and scales with the mesh.
#pragma once

#include "geometry/bvh.h"
#include "mesh/surface_mesh.h"

#include <cstdint>
#include <vector>

namespace topomatch {

constexpr uint32_t kMaxSdfRays = 1024;

struct ShapeDiameterOptions {
  double cone_angle_deg = 120;  // full opening angle of the cone, in (0, 180)
  uint32_t rays = 30;           // per face, [1, kMaxSdfRays]
  // Rays whose length is farther than this many standard deviations from the median of the
  // valid lengths are dropped (Shapira: 1); +inf keeps them all. Must be > 0.
  double outlier_std_devs = 1;
};

// Throws Error(kInvalidArgument) when an option is out of range or not a number.
void check_shape_diameter_options(const ShapeDiameterOptions& options);

// One ray of the cone in its own frame (the axis is +z): unit direction, angle to the axis and
// Shapira's weight 1 / angle.
struct ConeRay {
  Vec3 direction = Vec3::UnitZ();
  double angle = 0;
  double weight = 1;
};
std::vector<ConeRay> cone_rays(const ShapeDiameterOptions& options);

struct ShapeDiameterSample {
  double value = 0;        // the SDF, in mesh units; 0 when no ray counted
  uint32_t rays_hit = 0;   // rays that reached an opposite wall (facing the right way)
  uint32_t rays_used = 0;  // of those, the ones left after the outlier rule
  bool valid() const { return rays_used > 0; }
};

// Precomputed per mesh: the BVH, the face normals and the cone. Immutable after construction;
// const queries may run on many threads at once.
class ShapeDiameter {
 public:
  // Throws Error(kInvalidArgument) for bad options, Error(kNonFinite) for a non-finite position.
  explicit ShapeDiameter(const SurfaceMesh& mesh, const ShapeDiameterOptions& options = {});

  // The SDF of face f (rays from its centroid, its own face ignored). A zero-area face has no
  // normal and gives an invalid sample. Throws Error(kInvalidArgument) for f out of range.
  ShapeDiameterSample at_face(Face f) const;

  const Bvh& bvh() const { return bvh_; }
  uint32_t n_faces() const { return static_cast<uint32_t>(normals_.size()); }

 private:
  ShapeDiameterOptions options_;
  Bvh bvh_;
  std::vector<Vec3> normals_, centroids_, tangents_;
  std::vector<ConeRay> rays_;
};

}  // namespace topomatch
