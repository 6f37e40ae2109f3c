// Seed corpora for the fuzz targets, generated rather than committed: make_corpus OUT_DIR writes
// OUT_DIR/{obj,off,ply,stl,pipeline,signature,index}/ with small valid inputs in every format and
// encoding the readers accept (the writers' output plus hand-written variants the writers never
// produce: comments, polygons, colours, big-endian PLY, extra properties, several STL solids) and
// the saved signatures of described primitives and indexes of them. Deterministic.
#include "io/mesh_io.h"
#include "mesh/repair.h"
#include "kinds/describe.h"
#include "kinds/fused_kind.h"
#include "kinds/signature_io.h"
#include "synth/articulated.h"
#include "synth/primitives.h"
#include "topomatch.h"

#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <sys/stat.h>

namespace tp = topomatch;

namespace {

std::string g_out;

void put(const std::string& dir, const std::string& name, const std::string& bytes) {
  const std::string d = g_out + "/" + dir;
  mkdir(d.c_str(), 0755);
  const std::string path = d + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() || std::fclose(f) != 0) {
    std::fprintf(stderr, "make_corpus: cannot write %s\n", path.c_str());
    std::exit(1);
  }
}

// A mesh seed goes to its format's corpus and to the pipeline's.
void mesh_seed(const std::string& format_dir, const std::string& name, const std::string& bytes) {
  put(format_dir, name, bytes);
  put("pipeline", format_dir + "_" + name, bytes);
}

std::string be32(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  std::string s(4, '\0');
  for (int i = 0; i < 4; ++i) s[i] = static_cast<char>(u >> (24 - 8 * i));
  return s;
}

std::string be32i(int32_t v) {
  std::string s(4, '\0');
  for (int i = 0; i < 4; ++i) s[i] = static_cast<char>(static_cast<uint32_t>(v) >> (24 - 8 * i));
  return s;
}

// PLY variants the writer never makes: big-endian, float32, uchar counts, extra elements.
std::string big_endian_ply(const tp::TriangleSoup& s) {
  std::string out = "ply\nformat binary_big_endian 1.0\ncomment from make_corpus\nelement vertex " +
                    std::to_string(s.positions.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nelement face " +
                    std::to_string(s.triangles.size()) +
                    "\nproperty list uchar int vertex_indices\nelement edge 1\nproperty int vertex1\n"
                    "property int vertex2\nend_header\n";
  for (const auto& p : s.positions) out += be32(float(p[0])) + be32(float(p[1])) + be32(float(p[2])) + '\x7f';
  for (const auto& t : s.triangles) out += '\x03' + be32i(t[0]) + be32i(t[1]) + be32i(t[2]);
  out += be32i(0) + be32i(1);
  return out;
}

const char* kOffVariant =
    "# a cube of quads with colours and comments\n"
    "COFF\n8 6 0\n"
    "0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255 255\n0 1 0 9 9 9 255\n"
    "0 0 1 1 1 1 1\n1 0 1 1 1 1 1 # trailing comment\n1 1 1 1 1 1 1\n0 1 1 1 1 1 1\n"
    "4 0 3 2 1\n4 4 5 6 7 0.5 0.5 0.5\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n";

const char* kNoffVariant =
    "NOFF 4 4 6\n"
    "0 0 0 0 0 -1\n1 0 0 0 0 -1\n0 1 0 0 0 -1\n0 0 1 1 1 1\n"
    "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

const char* kObjVariant =
    "# tetrahedron with texture coordinates, normals and groups\n"
    "mtllib none.mtl\no tetra\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1 1.0\n"
    "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 -1\nvn 1 1 1\n"
    "g bottom\nusemtl red\ns 1\nf 1/1/1 3/3/1 2/2/1\n"
    "g sides\nf 1//2 2//2 4//2\nf -4/-3 -1/-2 -2/-1\nf 2 3 4\n";

const char* kObjQuads =
    "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nv 0 0 1.5\n"
    "f 1 4 3 2\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n";

const char* kPlyAsciiVariant =
    "ply\nformat ascii 1.0\nobj_info generated\nelement vertex 4\nproperty double z\nproperty double y\n"
    "property double x\nproperty list uchar float texcoord\nelement face 4\nproperty list uchar uint vertex_index\n"
    "property uchar flags\nend_header\n"
    "0 0 0 2 0 0\n0 0 1 0\n0 1 0 1 0.5\n1 0 0 0\n"
    "3 0 2 1 0\n3 0 1 3 1\n3 0 3 2 2\n3 1 2 3 3\n";

const char* kStlTwoSolids =
    "solid first\n facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n   vertex 1 0 0\n"
    "  endloop\n endfacet\n facet normal 0 -1 0\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
    "   vertex 0 0 1\n  endloop\n endfacet\nendsolid first\n"
    "SOLID second\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\nendloop\nendfacet\n"
    "facet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\nendsolid\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_corpus OUT_DIR\n");
    return 2;
  }
  g_out = argv[1];
  mkdir(g_out.c_str(), 0755);
  const std::vector<std::pair<std::string, tp::TriangleSoup>> shapes = {
      {"tetra", tp::tetrahedron()},
      {"cube", tp::cube(1.0, 1)},
      {"cube3", tp::cube(2.0, 3)},
      {"icosphere1", tp::icosphere(1)},
      {"capsule", tp::capsule(0.3, 1.0, 8, 4, 2)},
      {"torus", tp::torus(1.0, 0.3, 10, 6)},
      {"plane", tp::grid_plane(1.0, 2.0, 3, 2)},
  };
  for (const auto& [name, soup] : shapes) {
    mesh_seed("off", name + ".off", tp::write_mesh(soup, tp::MeshFormat::kOff));
    mesh_seed("obj", name + ".obj", tp::write_mesh(soup, tp::MeshFormat::kObj));
    mesh_seed("ply", name + "_ascii.ply", tp::write_mesh(soup, tp::MeshFormat::kPly, false));
    mesh_seed("ply", name + "_binary.ply", tp::write_mesh(soup, tp::MeshFormat::kPly, true));
    mesh_seed("ply", name + "_be.ply", big_endian_ply(soup));
    mesh_seed("stl", name + "_ascii.stl", tp::write_mesh(soup, tp::MeshFormat::kStl, false));
    mesh_seed("stl", name + "_binary.stl", tp::write_mesh(soup, tp::MeshFormat::kStl, true));
  }
  mesh_seed("off", "coff_quads.off", kOffVariant);
  mesh_seed("off", "noff.off", kNoffVariant);
  mesh_seed("obj", "attributes.obj", kObjVariant);
  mesh_seed("obj", "quads.obj", kObjQuads);
  mesh_seed("ply", "reordered_ascii.ply", kPlyAsciiVariant);
  mesh_seed("stl", "two_solids.stl", kStlTwoSolids);

  // Signatures of shapes with protrusions (several features) and without (one or two).
  tp::CreatureOptions creature;
  creature.resolution = 40;
  const std::vector<std::pair<std::string, tp::TriangleSoup>> described = {
      {"capsule", tp::capsule(0.3, 1.0, 12, 8, 4)},
      {"icosphere2", tp::icosphere(2)},
      {"torus", tp::torus(1.0, 0.3, 16, 8)},
      {"biped", tp::make_creature(creature)},
  };
  tp::DescribeOptions options;
  options.topology.seed_count = 2;
  for (const auto& [name, soup] : described) {
    const tp::RepairedMesh r = tp::repair_mesh(soup);
    put("signature", name + ".tms", tp::serialize_signature(tp::describe_mesh(r.mesh, options)));
    tp::DescribeOptions mrg;  // the multiresolution Reeb graph's payload (kind 5), at 16 intervals
    mrg.kind = tp::SignatureKind::kReeb;
    mrg.mrg.graph.resolution = 4;
    put("signature", name + "_mrg.tms", tp::serialize_signature(tp::describe_mesh(r.mesh, mrg)));
    tp::DescribeOptions fused = options;  // three complete signatures nested in one (kind 6, format version 3)
    fused.kind = tp::SignatureKind::kFused;
    tp::Signature fused_signature = tp::describe_mesh(r.mesh, fused);
    put("signature", name + "_fused.tms", tp::serialize_signature(fused_signature));
    tp::DescribeOptions heat = options;  // kind 7 (version 3); also the third part of the fused file above
    heat.kind = tp::SignatureKind::kHeat;
    tp::Signature heat_signature = tp::describe_mesh(r.mesh, heat);
    put("signature", name + "_heat.tms", tp::serialize_signature(heat_signature));
    // The older forms without the heat spectrum: heat version 1, fused version 2.
    heat_signature.as<tp::HeatSignature>().spectrum.clear();
    put("signature", name + "_heat_v1.tms", tp::serialize_signature(heat_signature));
    fused_signature.as<tp::FusedSignature>().heat.as<tp::HeatSignature>().spectrum.clear();
    put("signature", name + "_fused_v2.tms", tp::serialize_signature(fused_signature));
  }
  // Saved indexes: empty, one entry, and all of the signatures above with labels and a removal.
  tm_context* ctx = nullptr;
  tm_context_create(nullptr, &ctx);
  std::vector<tm_signature*> sigs;
  for (const auto& [name, soup] : described) {
    const tp::RepairedMesh r = tp::repair_mesh(soup);
    const std::string bytes = tp::serialize_signature(tp::describe_mesh(r.mesh, options));
    tm_signature* s = nullptr;
    if (tm_signature_deserialize(ctx, bytes.data(), bytes.size(), &s) != TM_OK) return 1;
    sigs.push_back(s);
  }
  for (size_t entries : {size_t{0}, size_t{1}, sigs.size()}) {
    tm_index* index = nullptr;
    tm_index_options io;
    tm_index_options_init(&io, sizeof io);
    io.kind = TM_SIGNATURE_BDLA;  // the signatures above
    if (tm_index_create(ctx, &io, &index) != TM_OK) return 1;
    for (size_t i = 0; i < entries; ++i) {
      if (tm_index_add(ctx, index, 100 + i, sigs[i]) != TM_OK) return 1;
      tm_index_set_label(ctx, index, 100 + i, described[i].first.c_str());
    }
    if (entries > 2) tm_index_remove(ctx, index, 101);
    size_t n = 0;
    tm_index_serialize(ctx, index, nullptr, 0, &n);
    std::string bytes(n, '\0');
    if (tm_index_serialize(ctx, index, bytes.data(), n, &n) != TM_OK) return 1;
    put("index", "index_" + std::to_string(entries) + ".tmi", bytes);
    tm_index_destroy(index);
  }
  for (tm_signature* s : sigs) tm_signature_destroy(s);
  tm_context_destroy(ctx);
  std::printf("make_corpus: seeds written to %s\n", g_out.c_str());
  return 0;
}
