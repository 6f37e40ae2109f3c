// The creature generator: articulated test meshes, deterministic per seed.
#include "c_api/api.h"

#include "synth/articulated.h"

using namespace topomatch::capi;

namespace {

tm_creature_options creature_defaults() {
  tm_creature_options o;
  std::memset(&o, 0, sizeof o);
  const tp::CreatureOptions d;
  o.struct_size = sizeof o;
  o.creature = static_cast<tm_creature_class>(d.creature);
  o.limb_length_scale = d.limb_length_scale;
  o.pose_amplitude = d.pose_amplitude;
  o.seed = d.seed;
  o.resolution = d.resolution;
  o.noise = d.noise;
  return o;
}

}  // namespace

extern "C" {

tm_status tm_creature_options_init(tm_creature_options* options, size_t struct_size) noexcept {
  TM_API_BEGIN(nullptr)
  return write_defaults(options, struct_size, creature_defaults(), "tm_creature_options");
  TM_API_END(nullptr)
}

const char* tm_creature_class_name(tm_creature_class creature) noexcept {
  if (creature < 0 || creature >= tp::kCreatureClassCount) return nullptr;
  return tp::creature_class_name(static_cast<tp::CreatureClass>(creature));
}

tm_status tm_mesh_create_creature(tm_context* context, const tm_creature_options* creature,
                                  const tm_mesh_options* options, tm_mesh** out_mesh) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, out_mesh, "out_mesh is NULL");
  *out_mesh = nullptr;
  tm_creature_options c = creature_defaults();
  TM_REQUIRE(context, read_options(creature, c),
             "tm_creature_options.struct_size is below the first release's (use tm_creature_options_init)");
  TM_REQUIRE(context, c.creature >= 0 && c.creature < tp::kCreatureClassCount, "unknown tm_creature_class");
  MeshSettings s;
  tm_status st;
  if (!to_settings(context, options, s, st)) return st;
  tp::CreatureOptions o;
  o.creature = static_cast<tp::CreatureClass>(c.creature);
  o.limb_length_scale = c.limb_length_scale;
  o.pose_amplitude = c.pose_amplitude;
  o.seed = c.seed;
  o.resolution = c.resolution;
  o.noise = c.noise;
  *out_mesh = make_mesh(tp::make_creature(o), s);
  return TM_OK;
  TM_API_END(context)
}

}  // extern "C"
