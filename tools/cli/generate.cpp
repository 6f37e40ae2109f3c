// topomatch generate CLASS -o OUT: a synthetic articulated creature.
#include "commands.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace cli {
namespace {

const char* kGenerateUsage =
    "usage: topomatch generate CLASS -o OUT.off [--seed N] [--resolution R] [--noise X]\n"
    "                          [--limb-scale S] [--rest] [--json]\n"
    "  CLASS            biped, quadruped, hand, octopus, snake or table\n"
    "  --seed N         pose and noise seed (default 1)\n"
    "  --resolution R   grid cells along the longest side, 40..512 (default 64)\n"
    "  --noise X        normal displacement in mean edge lengths, 0..0.5 (default 0)\n"
    "  --limb-scale S   limb length factor, 0.5..1.6 (default 1)\n"
    "  --rest           rest pose instead of a random one\n"
    "  --json           {\"path\", \"class\", \"seed\", \"resolution\", \"vertices\", \"faces\", \"genus\"}\n";

bool parse_class(const std::string& name, tm_creature_class& out) {
  for (tm_creature_class c = 0; tm_creature_class_name(c); ++c)
    if (name == tm_creature_class_name(c)) {
      out = c;
      return true;
    }
  return false;
}

}  // namespace

int cmd_generate(tm_context* ctx, int argc, char** argv) {
  if (has_help(argc, argv)) {
    std::printf("%s", kGenerateUsage);
    return 0;
  }
  tm_creature_options c;
  tm_creature_options_init(&c, sizeof c);
  const char* out = nullptr;
  bool have_class = false;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    const bool value = i + 1 < argc;
    if (a == "-o" && value) {
      out = argv[++i];
    } else if (a == "--seed" && value) {
      if (!parse_u64(argv[++i], c.seed)) return bad_number(a, argv[i], kGenerateUsage);
    } else if (a == "--resolution" && value) {
      if (!parse_real(argv[++i], c.resolution)) return bad_number(a, argv[i], kGenerateUsage);
    } else if (a == "--noise" && value) {
      if (!parse_real(argv[++i], c.noise)) return bad_number(a, argv[i], kGenerateUsage);
    } else if (a == "--limb-scale" && value) {
      if (!parse_real(argv[++i], c.limb_length_scale)) return bad_number(a, argv[i], kGenerateUsage);
    } else if (a == "--rest") {
      c.pose_amplitude = 0;
    } else if (a == "--json") {
    } else if (!have_class && a[0] != '-' && parse_class(a, c.creature)) {
      have_class = true;
    } else {
      return usage_error("unexpected argument " + a, kGenerateUsage);
    }
  }
  if (!have_class || !out) return usage_error(have_class ? "-o OUT is missing" : "", kGenerateUsage);
  tm_mesh* mesh = nullptr;
  tm_status st = tm_mesh_create_creature(ctx, &c, nullptr, &mesh);
  if (st != TM_OK) return fail(ctx, st, "generate");
  st = tm_mesh_save(ctx, mesh, out, TM_FORMAT_AUTO, 0);
  tm_mesh_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  if (st == TM_OK) tm_mesh_get_info(ctx, mesh, &info);
  tm_mesh_destroy(mesh);
  if (st != TM_OK) return fail(ctx, st, out);
  if (cli::json_mode()) {
    std::printf(
        "{\"path\":%s,\"class\":%s,\"seed\":%llu,\"resolution\":%.9g,\"vertices\":%llu,\"faces\":%llu,"
        "\"genus\":%lld}\n",
        json_string(out).c_str(), json_string(tm_creature_class_name(c.creature)).c_str(), (unsigned long long)c.seed,
        c.resolution, (unsigned long long)info.vertex_count, (unsigned long long)info.face_count,
        (long long)info.genus);
  } else {
    std::printf("wrote %s\n", out);
  }
  return 0;
}

}  // namespace cli
