// Options for a small synthetic creature made through the C ABI (tm_mesh_create_creature), the
// mesh the per-kind C ABI tests describe.
#pragma once

#include "topomatch.h"

#include <cstdint>

namespace topomatch::testing {

inline tm_creature_options c_creature_options(tm_creature_class creature, uint64_t seed = 1, double resolution = 40) {
  tm_creature_options co;
  tm_creature_options_init(&co, sizeof co);
  co.creature = creature;
  co.seed = seed;
  co.resolution = resolution;
  return co;
}

}  // namespace topomatch::testing
