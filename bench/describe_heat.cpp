// Describes meshes with the heat kind at any of its describe parameters, including those the C ABI
// and the command line do not expose (the time range, the number of times and of quantiles): one
// <name>.tms per mesh in OUT, as `topomatch describe --method heat` writes them (the same loading,
// repair and describe; with the default parameters the files are byte for byte the CLI's).
// scripts/held_out.sh sweeps these parameters with it.
//
//   build/lead/bench/describe_heat -o OUT [--eigenpairs N] [--min-time T] [--max-time T] [--times K]
//                                  [--quantiles Q] [--spectrum S] MESH...
//
// Times are for the unit-area mesh (signature/heat_kernel.h). Exits non-zero on the first mesh that
// fails, naming it.
#include "core/error.h"
#include "core/file_io.h"
#include "io/mesh_io.h"
#include "mesh/repair.h"
#include "signature/describe.h"
#include "signature/signature_io.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

using namespace topomatch;

namespace {

int usage(const char* why) {
  std::fprintf(stderr,
               "%s\nusage: describe_heat -o OUT [--eigenpairs N] [--min-time T] [--max-time T] [--times K] "
               "[--quantiles Q] [--spectrum S] MESH...\n",
               why);
  return 2;
}

bool parse_u32(const char* s, uint32_t& out) {
  char* end = nullptr;
  const unsigned long v = std::strtoul(s, &end, 10);
  if (!*s || *end || v > 0xFFFFFFFFul) return false;
  out = static_cast<uint32_t>(v);
  return true;
}

bool parse_real(const char* s, double& out) {
  char* end = nullptr;
  out = std::strtod(s, &end);
  return *s && !*end;
}

std::string stem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = name.find_last_of('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

}  // namespace

int main(int argc, char** argv) {
  DescribeOptions options;
  options.kind = SignatureKind::kHeat;
  HeatKernelOptions& heat = options.heat;
  std::string out;
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool value = i + 1 < argc;
    bool ok = true;
    if (a == "-o" && value)
      out = argv[++i];
    else if (a == "--eigenpairs" && value)
      ok = parse_u32(argv[++i], heat.eigenpairs);
    else if (a == "--min-time" && value)
      ok = parse_real(argv[++i], heat.min_time);
    else if (a == "--max-time" && value)
      ok = parse_real(argv[++i], heat.max_time);
    else if (a == "--times" && value)
      ok = parse_u32(argv[++i], heat.times);
    else if (a == "--quantiles" && value)
      ok = parse_u32(argv[++i], heat.quantiles);
    else if (a == "--spectrum" && value)
      ok = parse_u32(argv[++i], heat.spectrum);
    else if (!a.empty() && a[0] == '-')
      return usage(("unknown option " + a).c_str());
    else
      meshes.push_back(a);
    if (!ok) return usage(("bad value for " + a).c_str());
  }
  if (out.empty() || meshes.empty()) return usage(out.empty() ? "-o OUT is missing" : "no meshes");
  try {
    check_heat_kernel_options(heat);
  } catch (const std::exception& e) {
    return usage(e.what());
  }
  std::error_code made;
  std::filesystem::create_directories(out, made);
  for (const std::string& path : meshes) {
    try {
      const SurfaceMesh mesh = repair_mesh(read_mesh_file(path, MeshFormat::kAuto)).mesh;
      const std::string bytes = serialize_signature(describe_mesh(mesh, options));
      write_file_atomically(out + "/" + stem(path) + ".tms", bytes.data(), bytes.size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "describe_heat: %s: %s\n", path.c_str(), e.what());
      return 1;
    }
  }
  return 0;
}
