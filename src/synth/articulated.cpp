#include "synth/articulated.h"

#include "core/error.h"
#include "core/random.h"
#include "synth/iso_surface.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <random>
#include <string>

namespace topomatch {

namespace {

// Small fixed-order vector algebra instead of Eigen, so the arithmetic (and therefore the bytes
// of the mesh) does not depend on which SIMD path a build vectorises.
struct V3 {
  double x = 0.0, y = 0.0, z = 0.0;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double norm(V3 a) { return std::sqrt(dot(a, a)); }
V3 normalized(V3 a) { return (1.0 / norm(a)) * a; }

struct M3 {
  V3 c[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // columns
};
V3 operator*(const M3& m, V3 v) { return v.x * m.c[0] + v.y * m.c[1] + v.z * m.c[2]; }
M3 operator*(const M3& a, const M3& b) {
  M3 r;
  for (int i = 0; i < 3; ++i) r.c[i] = a * b.c[i];
  return r;
}

constexpr double kPi = 3.14159265358979323846;

// sin and cos by a fixed Taylor sum after reduction to [-pi, pi]: libm's results may differ in
// the last bit between platforms, these do not (IEEE +, *, / are correctly rounded).
double det_sin(double x) {
  x -= 2.0 * kPi * std::floor((x + kPi) / (2.0 * kPi));
  double term = x, sum = x;
  const double x2 = x * x;
  for (int n = 1; n <= 18; ++n) {
    term *= -x2 / ((2.0 * n) * (2.0 * n + 1.0));
    sum += term;
  }
  return sum;
}
double det_cos(double x) { return det_sin(x + 0.5 * kPi); }

M3 rot_x(double t) {
  const double c = det_cos(t), s = det_sin(t);
  M3 m;
  m.c[1] = {0, c, s};
  m.c[2] = {0, -s, c};
  return m;
}
M3 rot_y(double t) {
  const double c = det_cos(t), s = det_sin(t);
  M3 m;
  m.c[0] = {c, 0, -s};
  m.c[2] = {s, 0, c};
  return m;
}
M3 rot_z(double t) {
  const double c = det_cos(t), s = det_sin(t);
  M3 m;
  m.c[0] = {c, s, 0};
  m.c[1] = {-s, c, 0};
  return m;
}

// Right-handed frame whose x axis is x_dir and whose y axis is y_hint made orthogonal to it.
M3 frame_xy(V3 x_dir, V3 y_hint) {
  M3 m;
  m.c[0] = normalized(x_dir);
  m.c[1] = normalized(y_hint - dot(y_hint, m.c[0]) * m.c[0]);
  m.c[2] = cross(m.c[0], m.c[1]);
  return m;
}

// Bits of std::mt19937_64 (whose sequence the standard fixes) turned into doubles by hand.
class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double symmetric() { return 2.0 * uniform() - 1.0; }                            // [-1, 1)

 private:
  std::mt19937_64 engine_;
};

// ---------------------------------------------------------------------------------------------
// Skeletons

struct Range {
  double lo = 0.0, hi = 0.0;
};
constexpr Range kFixed{0.0, 0.0};

struct Joint {
  int parent = -1;
  V3 offset;              // from the parent joint, in the parent's posed frame
  M3 rest;                // this joint's frame relative to the parent's, at rest
  double start_radius = 0.0;  // radius of the bone at the parent's end
  double radius = 0.0;        // radius of the bone at this joint
  bool bone = false;          // a capsule from the parent to this joint
  // The bone continues the parent's bone as one tube: they are united with a grid-scale blend
  // only, since the full smooth union would swell every joint of a straight chain by blend / 4.
  bool continues_parent = false;
  Range limit[3];             // pose rotation about local x, y, z (applied to the children)
};

// Rounded rectangle (distance to a planar rectangle minus a radius) fixed in a joint's frame.
struct Slab {
  int joint = 0;
  V3 center, axis_u, axis_v;  // unit axes
  double half_u = 0.0, half_v = 0.0, radius = 0.0;
};

struct Skeleton {
  std::vector<Joint> joints;
  std::vector<Slab> slabs;
  bool serpentine = false;  // pose drawn as a travelling wave instead of independent angles
};

int add_joint(Skeleton& sk, int parent, V3 offset, const M3& rest, double start_radius, double radius,
              bool bone, Range lx = kFixed, Range ly = kFixed, Range lz = kFixed) {
  Joint j;
  j.parent = parent;
  j.offset = offset;
  j.rest = rest;
  j.start_radius = start_radius;
  j.radius = radius;
  j.bone = bone;
  j.limit[0] = lx;
  j.limit[1] = ly;
  j.limit[2] = lz;
  sk.joints.push_back(j);
  return static_cast<int>(sk.joints.size()) - 1;
}

// One bone of a limb along the local x axis of the previous joint. The joint at its far end
// turns the next bone: by rest_bend about local y at rest, then within bend (y) and side (z).
struct Segment {
  double length;
  double start_radius, end_radius;
  double rest_bend;
  Range bend, side;
};

Range flipped(Range r) { return {-r.hi, -r.lo}; }

// A limb hangs from an anchor joint (no bone) placed at `anchor` in the parent's frame with the
// given rest frame; the anchor turns the first bone within swing (about y) and side (about z).
// mirror reflects the limb in the y = 0 plane: offsets flip y, frames are conjugated by the
// reflection and rotations about x and z change sign, so the same draw poses a mirror image.
int add_limb(Skeleton& sk, int parent, V3 anchor, M3 frame, Range swing, Range side,
             const std::vector<Segment>& segments, bool mirror) {
  if (mirror) {
    anchor.y = -anchor.y;
    for (V3& c : frame.c) c.y = -c.y;
    frame.c[1] = -1.0 * frame.c[1];
    side = flipped(side);
  }
  int j = add_joint(sk, parent, anchor, frame, 0.0, segments.front().start_radius, false, kFixed, swing, side);
  for (const Segment& s : segments) {
    const bool first = &s == &segments.front();
    j = add_joint(sk, j, {s.length, 0.0, 0.0}, rot_y(s.rest_bend), s.start_radius, s.end_radius, true,
                  kFixed, s.bend, mirror ? flipped(s.side) : s.side);
    sk.joints.back().continues_parent = !first;
  }
  return j;
}

// Classes. Units: a biped is about 2 tall. Every limit below keeps each limb moving away from
// the body and from its neighbours (knees bend away from the other legs, arms stay lateral,
// fingers curl within diverging planes, tentacles stay radially monotone), so no pose within the
// limits fuses two parts and the genus stays 0. Each class's comment says what was checked.

Skeleton biped(double s) {
  Skeleton sk;
  const M3 id;
  const double pelvis_z = 0.95 * s + 0.12;
  const int pelvis = add_joint(sk, -1, {0, 0, pelvis_z}, id, 0.0, 0.17, false);
  const int chest = add_joint(sk, pelvis, {0, 0, 0.5}, id, 0.17, 0.2, true, {-0.15, 0.15}, {-0.15, 0.3},
                              {-0.35, 0.35});
  const int neck = add_joint(sk, chest, {0, 0, 0.24}, id, 0.075, 0.075, true, {-0.2, 0.2}, {-0.25, 0.35},
                             {-0.5, 0.5});
  add_joint(sk, neck, {0.02, 0, 0.2}, id, 0.1, 0.125, true);  // head
  // Arms in an A pose: raising/lowering (about the forward axis) stops 60 degrees below the
  // horizontal, swinging and the elbow stay in the plane through the lateral arm direction.
  const M3 arm_frame = frame_xy({0, 1, -1}, {0, 0, 1});
  const std::vector<Segment> arm = {{0.32 * s, 0.065, 0.055, 0.0, {-1.3, 0.0}, {-0.1, 0.1}},
                                    {0.30 * s, 0.055, 0.045, 0.0, {-0.3, 0.3}, {-0.3, 0.3}},
                                    {0.10 * s, 0.05, 0.055, 0.0, kFixed, kFixed}};
  // Legs: hips swing forward/back, abduct only outwards, knees bend backwards, feet point forward.
  const M3 leg_frame = frame_xy({0, 0.12, -1}, {0, 1, 0});
  const std::vector<Segment> leg = {{0.45 * s, 0.085, 0.07, 0.0, {0.0, 1.2}, kFixed},
                                    {0.45 * s, 0.07, 0.055, -1.45, {-0.3, 0.3}, kFixed},
                                    {0.16, 0.055, 0.05, 0.0, kFixed, kFixed}};
  for (bool mirror : {false, true}) {
    add_limb(sk, chest, {0, 0.22, -0.02}, arm_frame, {-0.8, 0.8}, {-0.25, 0.6}, arm, mirror);
    add_limb(sk, pelvis, {0, 0.13, -0.02}, leg_frame, {-0.7, 0.45}, {-0.05, 0.3}, leg, mirror);
  }
  return sk;
}

Skeleton quadruped(double s) {
  Skeleton sk;
  const M3 id;
  const double height = 0.62 * s + 0.13;
  const int rear = add_joint(sk, -1, {-0.45, 0, height}, id, 0.0, 0.19, false);
  const int mid = add_joint(sk, rear, {0.45, 0, 0}, id, 0.19, 0.21, true, {-0.1, 0.1}, {-0.12, 0.12},
                            {-0.2, 0.2});
  const int front = add_joint(sk, mid, {0.45, 0, 0}, id, 0.21, 0.19, true);
  sk.joints.back().continues_parent = true;
  // Neck up and forward, head bent forward at its end; it stays above and ahead of the front legs.
  add_limb(sk, front, {0.06, 0, 0.06}, frame_xy({0.6, 0, 0.8}, {0, 1, 0}), {-0.4, 0.5}, {-0.5, 0.5},
           {{0.32, 0.1, 0.085, 0.9, {-0.3, 0.3}, {-0.3, 0.3}}, {0.26, 0.12, 0.07, 0.0, kFixed, kFixed}},
           false);
  // Tail backwards and slightly up; it may droop at most ~35 degrees below the horizontal.
  add_limb(sk, rear, {-0.12, 0, 0.06}, frame_xy({-1, 0, 0.35}, {0, 1, 0}), {-0.2, 0.5}, {-0.5, 0.5},
           {{0.2, 0.065, 0.055, 0.0, {-0.35, 0.35}, {-0.4, 0.4}},
            {0.2, 0.055, 0.045, 0.0, {-0.35, 0.35}, {-0.4, 0.4}},
            {0.2, 0.045, 0.04, 0.0, kFixed, kFixed}},
           false);
  // Legs: the swing shrinks with leg length so a front and a hind foot never come closer than
  // ~0.15; front knees bend forwards and hind knees backwards, away from each other.
  const double swing = std::min(0.45, 0.28 / (0.62 * s));
  const M3 leg_frame = frame_xy({0, 0.1, -1}, {0, 1, 0});
  for (bool hind : {true, false}) {
    const Range knee = hind ? Range{0.0, 0.8} : Range{-0.8, 0.0};
    const std::vector<Segment> leg = {{0.32 * s, 0.085, 0.065, 0.0, knee, kFixed},
                                      {0.30 * s, 0.065, 0.05, -1.3, {-0.2, 0.2}, kFixed},
                                      {0.08, 0.05, 0.045, 0.0, kFixed, kFixed}};
    for (bool mirror : {false, true})
      add_limb(sk, hind ? rear : front, {hind ? 0.02 : -0.02, 0.13, -0.08}, leg_frame, {-swing, swing},
               {-0.05, 0.25}, leg, mirror);
  }
  return sk;
}

Skeleton hand(double s) {
  Skeleton sk;
  const M3 id;
  const int wrist = add_joint(sk, -1, {0, 0, 0}, id, 0.0, 0.15, false);
  add_joint(sk, wrist, {0, 0, -0.3}, id, 0.15, 0.14, true);  // forearm stub
  Slab palm;
  palm.joint = wrist;
  palm.center = {0, 0, 0.4};
  palm.axis_u = {1, 0, 0};
  palm.axis_v = {0, 0, 1};
  palm.half_u = 0.31;
  palm.half_v = 0.28;
  palm.radius = 0.09;
  sk.slabs.push_back(palm);
  // Fingers fan out (their planes diverge), curl only towards the palm side (-y) and deviate
  // sideways less than the fan opens, so neighbours only meet in the web next to the palm.
  const double knuckle_x[4] = {0.3, 0.1, -0.1, -0.3};  // index .. little
  const double fan[4] = {0.3, 0.1, -0.1, -0.3};
  const double lengths[4][3] = {{0.27, 0.17, 0.14}, {0.30, 0.19, 0.15}, {0.28, 0.18, 0.14}, {0.21, 0.14, 0.12}};
  for (int f = 0; f < 4; ++f) {
    const V3 dir{det_sin(fan[f]), 0, det_cos(fan[f])};
    const std::vector<Segment> finger = {
        {lengths[f][0] * s, 0.068, 0.062, 0.0, {0.0, 0.75}, kFixed},
        {lengths[f][1] * s, 0.062, 0.057, 0.0, {0.0, 0.6}, kFixed},
        {lengths[f][2] * s, 0.057, 0.052, 0.0, kFixed, kFixed}};
    add_limb(sk, wrist, {knuckle_x[f], 0, 0.66}, frame_xy(dir, {1, 0, 0}), {-0.15, 0.7}, {-0.06, 0.06},
             finger, false);
  }
  // Thumb from the index side of the palm, up and out; it curls towards the front of the palm but
  // not far enough to reach its face.
  const V3 thumb_dir{0.8, -0.35, 0.55};
  const V3 curl_towards{-0.3, -1.0, 0.2};
  const std::vector<Segment> thumb = {{0.24 * s, 0.085, 0.075, 0.0, {0.0, 0.35}, kFixed},
                                      {0.18 * s, 0.075, 0.065, 0.0, {0.0, 0.35}, kFixed},
                                      {0.13 * s, 0.065, 0.058, 0.0, kFixed, kFixed}};
  add_limb(sk, wrist, {0.34, -0.03, 0.25}, frame_xy(thumb_dir, cross(thumb_dir, curl_towards)),
           {-0.1, 0.3}, {-0.15, 0.15}, thumb, false);
  return sk;
}

Skeleton octopus(double s) {
  Skeleton sk;
  const M3 id;
  const int base = add_joint(sk, -1, {0, 0, 0.55}, id, 0.0, 0.38, false);
  add_joint(sk, base, {0, 0, 0.45}, id, 0.38, 0.35, true);  // mantle, widest at the bottom
  // Tentacles leave the bottom of the mantle downwards and outwards, ~0.15 apart where they
  // emerge, and curl up or down in their own vertical half-plane by at most ~60 degrees from the
  // horizontal, so they move away from the axis (and the mantle) along their whole length; the
  // sideways drift (0.3 rad at the tip) stays below half of the 45 degree spacing.
  const double beta = 0.5;  // initial angle below the horizontal
  const double radii[7] = {0.078, 0.07, 0.062, 0.055, 0.049, 0.044, 0.04};
  for (int i = 0; i < 8; ++i) {
    const double phi = 2.0 * kPi * i / 8.0 + kPi / 8.0;
    const double cp = det_cos(phi), sp = det_sin(phi), cb = det_cos(beta), sb = det_sin(beta);
    std::vector<Segment> tentacle;
    for (int k = 0; k < 6; ++k) {
      const bool last = k == 5;
      tentacle.push_back({0.21 * s, radii[k], radii[k + 1], last ? 0.0 : -0.08,
                          last ? kFixed : Range{-0.17, 0.17}, last ? kFixed : Range{-0.05, 0.05}});
    }
    add_limb(sk, base, {0.28 * cp, 0.28 * sp, -0.1}, frame_xy({cp * cb, sp * cb, -sb}, {-sp, cp, 0}),
             {-0.17, 0.17}, {-0.05, 0.05}, tentacle, false);
  }
  return sk;
}

Skeleton snake(double s) {
  Skeleton sk;
  sk.serpentine = true;
  constexpr int kSegments = 13;
  // Radius per joint from the tail tip to the snout: taper, body, neck, head, snout.
  double radius[kSegments + 1];
  for (int k = 0; k <= kSegments; ++k) radius[k] = 0.045 + 0.065 * std::min(1.0, k / 5.0);
  radius[kSegments - 2] = 0.095;
  radius[kSegments - 1] = 0.12;
  radius[kSegments] = 0.075;
  std::vector<Segment> body;
  for (int k = 0; k < kSegments; ++k) {
    const bool last = k == kSegments - 1;
    body.push_back({(last ? 0.14 : 0.24) * s, radius[k], radius[k + 1], 0.0, kFixed, kFixed});
  }
  add_limb(sk, -1, {0, 0, 0.12}, M3{}, kFixed, kFixed, body, false);
  return sk;
}

Skeleton table(double s) {
  Skeleton sk;
  const M3 id;
  const double height = 0.75 * s + 0.05;
  const int top = add_joint(sk, -1, {0, 0, height}, id, 0.0, 0.05, false);
  Slab slab;
  slab.joint = top;
  slab.axis_u = {1, 0, 0};
  slab.axis_v = {0, 1, 0};
  slab.half_u = 0.6;
  slab.half_v = 0.38;
  slab.radius = 0.055;
  sk.slabs.push_back(slab);
  // Legs splay and bend a little; the limit shrinks with their length so two legs never meet.
  const double lim = 0.12 / std::max(1.0, s);
  const std::vector<Segment> leg = {{0.375 * s, 0.05, 0.045, 0.0, {-lim, lim}, {-lim, lim}},
                                    {0.375 * s, 0.045, 0.045, 0.0, kFixed, kFixed}};
  const M3 leg_frame = frame_xy({0, 0, -1}, {0, 1, 0});
  for (double x : {0.5, -0.5})
    for (double y : {0.28, -0.28}) add_limb(sk, top, {x, y, -0.03}, leg_frame, {-lim, lim}, {-lim, lim}, leg, false);
  return sk;
}

Skeleton skeleton_for(CreatureClass creature, double s) {
  switch (creature) {
    case CreatureClass::kBiped: return biped(s);
    case CreatureClass::kQuadruped: return quadruped(s);
    case CreatureClass::kHand: return hand(s);
    case CreatureClass::kOctopus: return octopus(s);
    case CreatureClass::kSnake: return snake(s);
    case CreatureClass::kTable: return table(s);
  }
  fail(ErrorCode::kInvalidArgument, "creature: unknown class");
}

// Joint angles (about local x, y, z). Three numbers are drawn per joint whatever its limits, so
// a joint's angles do not depend on the limits of the joints before it.
std::vector<std::array<double, 3>> draw_pose(const Skeleton& sk, double amplitude, Rng& rng) {
  std::vector<std::array<double, 3>> angles(sk.joints.size());
  if (sk.serpentine) {
    // Heading of bone j is A sin(w j + phase): |heading| <= 1.1 rad < pi/2 keeps the body
    // monotone along x, and a period of >= 9 bones keeps the bends wider than the tube.
    const double a = amplitude * (0.5 + 0.6 * rng.uniform());
    const double w = 2.0 * kPi / (9.0 + 7.0 * rng.uniform());
    const double phase = 2.0 * kPi * rng.uniform();
    double previous = 0.0, pitch = 0.0;
    for (size_t j = 0; j < sk.joints.size(); ++j) {
      const double heading = a * det_sin(w * static_cast<double>(j) + phase);
      double dp = amplitude * 0.08 * rng.symmetric();
      if (std::fabs(pitch + dp) > 0.2) dp = -dp;  // keep the body within 0.2 rad of horizontal
      pitch += dp;
      angles[j] = {0.0, dp, heading - previous};
      previous = heading;
    }
    return angles;
  }
  for (size_t j = 0; j < sk.joints.size(); ++j)
    for (int a = 0; a < 3; ++a) {
      const Range r = sk.joints[j].limit[a];
      angles[j][a] = amplitude * (r.lo + (r.hi - r.lo) * rng.uniform());
    }
  return angles;
}

// ---------------------------------------------------------------------------------------------
// Field

struct Primitive {
  int group = 0;  // primitives of one tube; groups are smooth-united with the full blend
  bool slab = false;
  V3 a, b;            // segment ends; a = centre of a slab
  V3 axis_u, axis_v;  // slab axes
  double half_u = 0.0, half_v = 0.0;
  double ra = 0.0, rb = 0.0;  // radius at a and at b (slabs use ra)
  V3 lo, hi;                  // bounding box of the solid
};

// Signed-ish distance: exact for slabs and constant-radius capsules; for tapered capsules the
// radius is interpolated at the projection parameter (a smooth cone-like solid, 1-Lipschitz
// up to the taper slope, which is all the smooth union needs).
double primitive_distance(const Primitive& p, V3 q) {
  if (p.slab) {
    const V3 d = q - p.a;
    const double u = std::clamp(dot(d, p.axis_u), -p.half_u, p.half_u);
    const double v = std::clamp(dot(d, p.axis_v), -p.half_v, p.half_v);
    return norm(d - u * p.axis_u - v * p.axis_v) - p.ra;
  }
  const V3 ab = p.b - p.a;
  const double len2 = dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(dot(q - p.a, ab) / len2, 0.0, 1.0) : 0.0;
  return norm(q - p.a - t * ab) - (p.ra + t * (p.rb - p.ra));
}

void finish_bounds(Primitive& p) {
  if (p.slab) {
    for (int k = 0; k < 3; ++k) {
      const double c = (&p.a.x)[k];
      const double e = p.half_u * std::fabs((&p.axis_u.x)[k]) + p.half_v * std::fabs((&p.axis_v.x)[k]) + p.ra;
      (&p.lo.x)[k] = c - e;
      (&p.hi.x)[k] = c + e;
    }
    return;
  }
  const double r = std::max(p.ra, p.rb);
  for (int k = 0; k < 3; ++k) {
    (&p.lo.x)[k] = std::min((&p.a.x)[k], (&p.b.x)[k]) - r;
    (&p.hi.x)[k] = std::max((&p.a.x)[k], (&p.b.x)[k]) + r;
  }
}

std::vector<Primitive> posed_primitives(const Skeleton& sk, const std::vector<std::array<double, 3>>& angles) {
  std::vector<M3> frame(sk.joints.size());
  std::vector<V3> position(sk.joints.size());
  std::vector<Primitive> prims;
  std::vector<int> bone_group(sk.joints.size(), -1);
  int groups = 0;
  for (size_t j = 0; j < sk.joints.size(); ++j) {
    const Joint& joint = sk.joints[j];
    const M3 pose = rot_z(angles[j][2]) * rot_y(angles[j][1]) * rot_x(angles[j][0]);
    if (joint.parent < 0) {
      position[j] = joint.offset;
      frame[j] = joint.rest * pose;
      continue;
    }
    const auto p = static_cast<size_t>(joint.parent);
    position[j] = position[p] + frame[p] * joint.offset;
    frame[j] = frame[p] * joint.rest * pose;
    if (joint.bone) {
      Primitive prim;
      prim.a = position[p];
      prim.b = position[j];
      prim.ra = joint.start_radius;
      prim.rb = joint.radius;
      const bool same = joint.continues_parent && bone_group[p] >= 0;
      prim.group = bone_group[j] = same ? bone_group[p] : groups++;
      prims.push_back(prim);
    }
  }
  for (const Slab& slab : sk.slabs) {
    const auto j = static_cast<size_t>(slab.joint);
    Primitive prim;
    prim.slab = true;
    prim.a = position[j] + frame[j] * slab.center;
    prim.axis_u = frame[j] * slab.axis_u;
    prim.axis_v = frame[j] * slab.axis_v;
    prim.half_u = slab.half_u;
    prim.half_v = slab.half_v;
    prim.ra = slab.radius;
    prim.group = groups++;
    prims.push_back(prim);
  }
  for (Primitive& prim : prims) finish_bounds(prim);
  return prims;
}

// Polynomial smooth minimum (quadratic; Quilez): equals min(a, b) when |a - b| >= k and lies at
// most k / 4 below it.
double smooth_min(double a, double b, double k) {
  if (k <= 0.0) return std::min(a, b);
  const double h = std::max(k - std::fabs(a - b), 0.0) / k;
  return std::min(a, b) - 0.25 * k * h * h;
}

constexpr uint64_t kMaxSamples = uint64_t{1} << 25;

// Samples F(q) = smooth minimum, in primitive order, of the distances d_i(q) < cap (within a
// group with a grid-scale radius, between groups with the blend radius), and F = cap where there
// is none. Primitives farther than cap cannot matter within cap - blend of the
// surface, so culling them per block of samples (by bounding box) leaves F unchanged.
ScalarGrid sample_field(std::vector<Primitive> prims, double resolution, double requested_blend) {
  V3 lo = prims.front().lo, hi = prims.front().hi;
  for (const Primitive& p : prims) {
    lo = {std::min(lo.x, p.lo.x), std::min(lo.y, p.lo.y), std::min(lo.z, p.lo.z)};
    hi = {std::max(hi.x, p.hi.x), std::max(hi.y, p.hi.y), std::max(hi.z, p.hi.z)};
  }
  const double longest = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  const double h = longest / resolution;
  // Creases sharper than about a cell would be sampled into pinholes and bubbles: round them.
  const double crease_blend = 1.2 * h;
  const double blend = std::max(requested_blend, crease_blend);
  // Tubes thinner than ~0.87 h (half a cell diagonal) could fall between samples and break
  // apart; thicken them (only happens near the minimum resolution, at tentacle and tail tips).
  const double min_radius = 0.9 * h;
  for (Primitive& p : prims) {
    p.ra = std::max(p.ra, min_radius);
    p.rb = std::max(p.rb, min_radius);
    finish_bounds(p);
  }
  // Room for the thickening, for the smooth union swelling past the solids, and two cells.
  const double pad = min_radius + blend + 2.0 * h;
  ScalarGrid grid;
  grid.spacing = h;
  grid.origin = {lo.x - pad, lo.y - pad, lo.z - pad};
  uint64_t samples = 1;
  for (int k = 0; k < 3; ++k) {
    const double extent = (&hi.x)[k] - (&lo.x)[k] + 2.0 * pad;
    const double cells = std::ceil(extent / h);
    if (!(cells < 4096.0)) fail(ErrorCode::kLimitExceeded, "creature: grid too large");
    grid.size[k] = static_cast<uint32_t>(cells) + 1;
    samples *= grid.size[k];
  }
  if (samples > kMaxSamples)
    fail(ErrorCode::kLimitExceeded, "creature: grid of " + std::to_string(samples) + " samples exceeds the limit of " +
                                        std::to_string(kMaxSamples) + "; lower the resolution");
  grid.values.assign(samples, 0.0);

  const double cap = blend + 3.0 * h;
  constexpr uint32_t kBlock = 8;
  const uint32_t nx = grid.size[0], ny = grid.size[1], nz = grid.size[2];
  std::vector<const Primitive*> candidates;
  for (uint32_t bz = 0; bz < nz; bz += kBlock)
    for (uint32_t by = 0; by < ny; by += kBlock)
      for (uint32_t bx = 0; bx < nx; bx += kBlock) {
        const uint32_t ex = std::min(bx + kBlock, nx), ey = std::min(by + kBlock, ny), ez = std::min(bz + kBlock, nz);
        const V3 blo{grid.origin[0] + h * bx, grid.origin[1] + h * by, grid.origin[2] + h * bz};
        const V3 bhi{grid.origin[0] + h * (ex - 1), grid.origin[1] + h * (ey - 1), grid.origin[2] + h * (ez - 1)};
        candidates.clear();
        for (const Primitive& p : prims)
          if (p.lo.x - cap <= bhi.x && p.hi.x + cap >= blo.x && p.lo.y - cap <= bhi.y && p.hi.y + cap >= blo.y &&
              p.lo.z - cap <= bhi.z && p.hi.z + cap >= blo.z)
            candidates.push_back(&p);
        for (uint32_t z = bz; z < ez; ++z)
          for (uint32_t y = by; y < ey; ++y)
            for (uint32_t x = bx; x < ex; ++x) {
              const V3 q{grid.origin[0] + h * x, grid.origin[1] + h * y, grid.origin[2] + h * z};
              // Candidates come in primitive order, so a group's primitives are consecutive.
              double f = cap, tube = cap;
              int group = -1;
              for (const Primitive* p : candidates) {
                const double d = primitive_distance(*p, q);
                if (!(d < cap)) continue;
                if (p->group != group) {
                  f = smooth_min(f, tube, blend);
                  tube = cap;
                  group = p->group;
                }
                tube = smooth_min(tube, d, crease_blend);
              }
              grid.values[x + uint64_t{nx} * (y + uint64_t{ny} * z)] = smooth_min(f, tube, blend);
            }
      }
  // The border is outside by construction; make sure of it so the surface is always closed.
  for (uint32_t z = 0; z < nz; ++z)
    for (uint32_t y = 0; y < ny; ++y)
      for (uint32_t x = 0; x < nx; ++x)
        if (x == 0 || y == 0 || z == 0 || x + 1 == nx || y + 1 == ny || z + 1 == nz) {
          double& v = grid.values[x + uint64_t{nx} * (y + uint64_t{ny} * z)];
          v = std::max(v, h);
        }
  return grid;
}

// Moves every vertex along its area-weighted normal by noise * mean edge length * U[-1, 1).
void displace_along_normals(TriangleSoup& soup, double noise, uint64_t seed) {
  std::vector<V3> normal(soup.positions.size());
  double edge_sum = 0.0;
  for (const auto& t : soup.triangles) {
    V3 p[3];
    for (int i = 0; i < 3; ++i) p[i] = {soup.positions[t[i]][0], soup.positions[t[i]][1], soup.positions[t[i]][2]};
    const V3 n = cross(p[1] - p[0], p[2] - p[0]);  // twice the area times the unit normal
    for (int i = 0; i < 3; ++i) {
      normal[t[i]] = normal[t[i]] + n;
      edge_sum += norm(p[(i + 1) % 3] - p[i]);
    }
  }
  const double mean_edge = edge_sum / (3.0 * static_cast<double>(soup.triangles.size()));
  Rng rng(splitmix64_hash(seed ^ 0x6E6F697365ull));  // a stream apart from the pose's
  for (size_t v = 0; v < soup.positions.size(); ++v) {
    const double offset = noise * mean_edge * rng.symmetric();
    const double len = norm(normal[v]);
    if (!(len > 0.0)) continue;
    const V3 n = (offset / len) * normal[v];
    soup.positions[v][0] += n.x;
    soup.positions[v][1] += n.y;
    soup.positions[v][2] += n.z;
  }
}

void check_range(double value, double lo, double hi, const char* name) {
  if (!(std::isfinite(value) && value >= lo && value <= hi))
    fail(ErrorCode::kInvalidArgument, std::string("creature: ") + name + " must be in [" + std::to_string(lo) + ", " +
                                          std::to_string(hi) + "]");
}

}  // namespace

const char* creature_class_name(CreatureClass creature) {
  switch (creature) {
    case CreatureClass::kBiped: return "biped";
    case CreatureClass::kQuadruped: return "quadruped";
    case CreatureClass::kHand: return "hand";
    case CreatureClass::kOctopus: return "octopus";
    case CreatureClass::kSnake: return "snake";
    case CreatureClass::kTable: return "table";
  }
  return "unknown";
}

TriangleSoup make_creature(const CreatureOptions& options) {
  const auto cls = static_cast<int32_t>(options.creature);
  if (cls < 0 || cls >= kCreatureClassCount) fail(ErrorCode::kInvalidArgument, "creature: unknown class");
  check_range(options.limb_length_scale, 0.5, 1.6, "limb_length_scale");
  check_range(options.pose_amplitude, 0.0, 1.0, "pose_amplitude");
  check_range(options.resolution, kMinCreatureResolution, kMaxCreatureResolution, "resolution");
  check_range(options.noise, 0.0, 0.5, "noise");
  check_range(options.blend, 0.0, 0.08, "blend");

  const Skeleton sk = skeleton_for(options.creature, options.limb_length_scale);
  Rng rng(options.seed);
  const auto angles = draw_pose(sk, options.pose_amplitude, rng);
  const ScalarGrid grid = sample_field(posed_primitives(sk, angles), options.resolution, options.blend);
  TriangleSoup soup = extract_iso_surface(grid);
  if (soup.triangles.empty()) fail(ErrorCode::kInternal, "creature: empty iso surface");
  if (options.noise > 0.0) displace_along_normals(soup, options.noise, options.seed);
  return soup;
}

std::vector<SyntheticItem> make_creature_dataset(int per_class, uint64_t seed, double resolution) {
  if (per_class < 0 || per_class > 10000) fail(ErrorCode::kInvalidArgument, "creature dataset: per_class must be in [0, 10000]");
  struct DatasetClass {
    const char* label;
    CreatureClass creature;
    double limb_length_scale;
  };
  // The first six differ in topology (the skeleton's branching); the two quadruped classes differ
  // only in proportions.
  static constexpr DatasetClass kClasses[] = {
      {"biped", CreatureClass::kBiped, 1.0},
      {"quadruped_short_legs", CreatureClass::kQuadruped, 0.6},
      {"quadruped_long_legs", CreatureClass::kQuadruped, 1.5},
      {"hand", CreatureClass::kHand, 1.0},
      {"octopus", CreatureClass::kOctopus, 1.0},
      {"snake", CreatureClass::kSnake, 1.0},
      {"table", CreatureClass::kTable, 1.0},
  };
  std::vector<SyntheticItem> items;
  items.reserve(std::size(kClasses) * static_cast<size_t>(per_class));
  uint64_t class_index = 0;
  for (const DatasetClass& c : kClasses) {
    for (int i = 0; i < per_class; ++i) {
      CreatureOptions options;
      options.creature = c.creature;
      options.limb_length_scale = c.limb_length_scale;
      options.resolution = resolution;
      options.seed = splitmix64_hash(seed ^ splitmix64_hash(class_index * 100003u + static_cast<uint64_t>(i)));
      std::string index = std::to_string(i);
      if (index.size() < 3) index.insert(0, 3 - index.size(), '0');
      items.push_back({std::string(c.label) + "_" + index, c.label, make_creature(options)});
    }
    ++class_index;
  }
  return items;
}

}  // namespace topomatch
