// Synthetic articulated creatures: a skeleton per class (a tree of joints with bone lengths,
// radii and joint limits), posed by joint rotations drawn from a seed, turned into a closed
// manifold mesh as the zero level set of a smooth union of tapered capsules (and rounded
// rectangles for palms and table tops). Different poses of one creature are near-isometric, as
// the deformable-retrieval setting assumes. Deterministic: the same options give the same bytes
// (std::mt19937_64 bits converted by hand, no <random> distributions, no libm trigonometry).
#pragma once

#include "io/triangle_soup.h"

#include <cstdint>
#include <string>
#include <vector>

namespace topomatch {

enum class CreatureClass : int32_t {
  kBiped = 0,      // torso, head, two arms, two legs
  kQuadruped = 1,  // horizontal torso, four legs, neck with head, tail
  kHand = 2,       // palm on a wrist stub, four fingers and a thumb
  kOctopus = 3,    // mantle with eight tentacles
  kSnake = 4,      // one long tapered tube in a serpentine curve
  kTable = 5,      // rounded top with four legs
};
constexpr int32_t kCreatureClassCount = 6;

// Lower-case name ("biped", "quadruped", ...); "unknown" for a value outside the enum.
const char* creature_class_name(CreatureClass creature);

// Smallest accepted resolution: below it the gaps between fingers, legs and tentacles are no
// longer wider than a grid cell and limbs could fuse.
constexpr double kMinCreatureResolution = 40.0;
constexpr double kMaxCreatureResolution = 512.0;

struct CreatureOptions {
  CreatureClass creature = CreatureClass::kBiped;
  double limb_length_scale = 1.0;  // limb (or snake body) lengths relative to the class's, in [0.5, 1.6]
  double pose_amplitude = 1.0;     // in [0, 1]: 0 = rest pose, 1 = joint angles anywhere within the limits
  uint64_t seed = 1;               // draws the pose and the noise
  double resolution = 64.0;        // grid cells along the longest bounding-box side, in [40, 512]
  double noise = 0.0;              // in [0, 0.5]: vertex displacement along the normal, times the mean edge length
  double blend = 0.06;             // in [0, 0.08]: smooth-minimum radius (model units; a biped is ~2 tall),
                                   // raised to 1.2 grid cells if smaller so creases stay resolved
};

// Throws Error(kInvalidArgument) on an option outside its range (or not finite) and
// Error(kLimitExceeded) if the sampling grid would exceed 2^25 samples. The mesh is closed,
// edge-manifold, genus 0, one component, outward-oriented and has no zero-area triangle.
// Topology is guaranteed by the joint limits for pose_amplitude <= 1 (checked by tests over many
// seeds, not proven); a large noise may fold triangles but never changes connectivity.
TriangleSoup make_creature(const CreatureOptions& options);

struct SyntheticItem {
  std::string name;   // "<label>_<index>", unique within a dataset
  std::string label;  // the class label retrieval should recover
  TriangleSoup mesh;
};

// per_class items of every dataset class, each in its own pose (full amplitude, no noise):
//   classes that differ in topology - the branching of the skeleton tree, i.e. the number and
//   arrangement of extremities (every surface is genus 0) -: "biped", "quadruped_short_legs",
//   "hand", "octopus", "snake", "table"; a class that differs from one of those only in
//   proportions: "quadruped_long_legs" (the skeleton of "quadruped_short_legs", legs 2.5x as long).
// Items come class by class in that order, named "<label>_000", "<label>_001", ...
// per_class in [0, 10000]; the seeds of the items are derived from seed.
std::vector<SyntheticItem> make_creature_dataset(int per_class, uint64_t seed, double resolution);

}  // namespace topomatch
