// topomatch export-features MESH -o OUT.ply: the mesh coloured by the signature's regions.
#include "commands.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace cli {
namespace {

const char* kExportUsage =
    "usage: topomatch export-features MESH -o OUT.ply [--json]\n"
    "  Writes the mesh as an ascii PLY with a colour per bounded region, ring vertices dark,\n"
    "  protrusion tips (topological points) white, for any mesh viewer.\n"
    "  --json  {\"input\", \"output\", \"vertices\", \"faces\", \"regions\", \"points\", \"rings\",\n"
    "          \"features\": [{\"kind\", \"vertex\", \"region\", \"position\", \"weight\"}]}\n";

}  // namespace

int cmd_export_features(tm_context* ctx, int argc, char** argv) {
  if (has_help(argc, argv)) {
    std::printf("%s", kExportUsage);
    return 0;
  }
  std::string in, out;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-o" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--json") {
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option " + a, kExportUsage);
    } else if (!in.empty()) {
      return usage_error("one MESH only (got " + in + " and " + a + ")", kExportUsage);
    } else {
      in = a;
    }
  }
  if (in.empty() || out.empty()) return usage_error(in.empty() ? "" : "-o OUT.ply is missing", kExportUsage);
  if (ends_with(in, ".tms")) return usage_error("export-features needs a mesh, not a signature: " + in, kExportUsage);
  tm_signature* sig = nullptr;
  tm_mesh* mesh = nullptr;
  tm_status st = obtain_signature(ctx, in, TM_SIGNATURE_BDLA, &sig, &mesh);  // the kind with regions
  if (st != TM_OK || !mesh) {
    tm_signature_destroy(sig);
    return fail(ctx, st, in);
  }
  tm_mesh_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  tm_mesh_get_info(ctx, mesh, &info);
  std::vector<double> pos(3 * info.vertex_count);
  std::vector<uint32_t> idx(3 * info.face_count), region(info.vertex_count);
  tm_mesh_get_positions(ctx, mesh, pos.data(), pos.size());
  tm_mesh_get_indices(ctx, mesh, idx.data(), idx.size());
  st = tm_signature_get_vertex_regions(ctx, sig, region.data(), region.size());
  if (st != TM_OK) {  // report before another call replaces the context's message
    const int rc = fail(ctx, st, in);
    tm_signature_destroy(sig);
    tm_mesh_destroy(mesh);
    return rc;
  }
  size_t nf = 0;
  tm_signature_feature_count(ctx, sig, &nf);
  std::vector<tm_feature> features(nf);
  tm_signature_get_features(ctx, sig, features.data(), nf);
  tm_signature_destroy(sig);
  tm_mesh_destroy(mesh);
  // A ring vertex is one whose neighbour lies in another region; colour regions by a fixed palette.
  std::vector<char> ring(info.vertex_count, 0), tip(info.vertex_count, 0);
  for (size_t f = 0; f < info.face_count; ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t u = idx[3 * f + k], v = idx[3 * f + (k + 1) % 3];
      if (region[u] != region[v]) ring[u] = ring[v] = 1;
    }
  for (const tm_feature& f : features)
    if (f.kind == TM_FEATURE_POINT && f.vertex < info.vertex_count) tip[f.vertex] = 1;
  static const unsigned char palette[12][3] = {{230, 159, 0},   {86, 180, 233},  {0, 158, 115},   {240, 228, 66},
                                               {0, 114, 178},   {213, 94, 0},    {204, 121, 167}, {153, 153, 153},
                                               {166, 206, 227}, {178, 223, 138}, {251, 154, 153}, {202, 178, 214}};
  std::ostringstream ply;
  ply << "ply\nformat ascii 1.0\ncomment topomatch export-features: colour = bounded region, dark = ring, white = "
         "topological point\nelement vertex "
      << info.vertex_count << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int region\n"
      << "element face " << info.face_count << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t v = 0; v < info.vertex_count; ++v) {
    const unsigned char* c = palette[region[v] % 12];
    int r = c[0], g = c[1], b = c[2];
    if (ring[v]) r /= 4, g /= 4, b /= 4;
    if (tip[v]) r = g = b = 255;
    ply << static_cast<float>(pos[3 * v]) << ' ' << static_cast<float>(pos[3 * v + 1]) << ' '
        << static_cast<float>(pos[3 * v + 2]) << ' ' << r << ' ' << g << ' ' << b << ' ' << region[v] << '\n';
  }
  for (size_t f = 0; f < info.face_count; ++f)
    ply << "3 " << idx[3 * f] << ' ' << idx[3 * f + 1] << ' ' << idx[3 * f + 2] << '\n';
  std::ofstream file(out, std::ios::binary);
  file << ply.str();
  file.close();
  if (!file) return fail("cannot write " + out + ": " + std::strerror(errno));
  if (cli::json_mode()) {
    uint32_t regions = 0;
    size_t points = 0;
    for (uint32_t r : region) regions = std::max(regions, r + 1);
    for (const tm_feature& f : features) points += f.kind == TM_FEATURE_POINT;
    std::printf(
        "{\"input\":%s,\"output\":%s,\"vertices\":%llu,\"faces\":%llu,\"regions\":%u,\"points\":%zu,"
        "\"rings\":%zu,\"features\":[",
        json_string(in).c_str(), json_string(out).c_str(), (unsigned long long)info.vertex_count,
        (unsigned long long)info.face_count, regions, points, nf - points);
    for (size_t i = 0; i < nf; ++i) {
      const tm_feature& f = features[i];
      std::printf("%s{\"kind\":\"%s\",\"vertex\":%u,\"region\":%u,\"position\":[%.9g,%.9g,%.9g],\"weight\":%.9g}",
                  i ? "," : "", f.kind == TM_FEATURE_RING ? "ring" : "point", f.vertex, f.region, f.position[0],
                  f.position[1], f.position[2], f.weight);
    }
    std::printf("]}\n");
  } else {
    std::printf("wrote %s: %zu features, regions coloured\n", out.c_str(), nf);
  }
  return 0;
}

}  // namespace cli
