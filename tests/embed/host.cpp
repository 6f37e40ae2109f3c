// A C++ program of the host project that embeds topomatch (tests/embed/CMakeLists.txt). With
// TOPOMATCH_EMBED_OWN_TINYOBJLOADER it also compiles its own copy of tinyobjloader, as a host with
// its own OBJ reader does: linking topomatch::topomatch_static beside it must not give duplicate
// symbols, and both readers must agree.
#include <topomatch.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#ifdef TOPOMATCH_EMBED_OWN_TINYOBJLOADER
#define TINYOBJLOADER_USE_DOUBLE
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>

#include <sstream>
#include <string>
#include <vector>
#endif

#ifndef TOPOMATCH_EMBED_PROGRAM
#define TOPOMATCH_EMBED_PROGRAM "host_cpp"
#endif
#ifndef TOPOMATCH_EMBED_HOST_FLAG
#error "the host's CMAKE_CXX_FLAGS did not reach the host's own target"
#endif
#if __cplusplus != 201402L
#error "the host's CMAKE_CXX_STANDARD (14) did not reach the host's own target"
#endif

namespace {

constexpr char kProgram[] = TOPOMATCH_EMBED_PROGRAM;
constexpr char kObj[] = "v 0 0 0\nv 0.1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

struct ContextDeleter {
  void operator()(tm_context* c) const { tm_context_destroy(c); }
};
struct MeshDeleter {
  void operator()(tm_mesh* m) const { tm_mesh_destroy(m); }
};

int fail(tm_context* ctx, const char* what, tm_status status) {
  std::fprintf(stderr, "%s: %s: %s: %s\n", kProgram, what, tm_status_string(status), tm_context_last_error(ctx));
  return 1;
}

}  // namespace

int main() {
  tm_context* raw_ctx = nullptr;
  tm_status status = tm_context_create(nullptr, &raw_ctx);
  if (status != TM_OK) return fail(nullptr, "context", status);
  std::unique_ptr<tm_context, ContextDeleter> ctx(raw_ctx);
  tm_mesh* raw_mesh = nullptr;
  status = tm_mesh_load_memory(ctx.get(), kObj, std::strlen(kObj), TM_FORMAT_OBJ, nullptr, &raw_mesh);
  if (status != TM_OK) return fail(ctx.get(), "OBJ", status);
  std::unique_ptr<tm_mesh, MeshDeleter> mesh(raw_mesh);
  tm_mesh_info info{};
  info.struct_size = sizeof info;
  status = tm_mesh_get_info(ctx.get(), mesh.get(), &info);
  if (status != TM_OK) return fail(ctx.get(), "info", status);
  if (info.vertex_count != 4 || std::fabs(info.bbox_max[0] - 0.1) > 1e-15) {
    std::fprintf(stderr, "%s: OBJ read as %llu vertices, max x %.17g (want 4, 0.1)\n", kProgram,
                 static_cast<unsigned long long>(info.vertex_count), info.bbox_max[0]);
    return 1;
  }
#ifdef TOPOMATCH_EMBED_OWN_TINYOBJLOADER
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warning, error;
  std::istringstream in(kObj);
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warning, &error, &in, nullptr, false, false) ||
      attrib.vertices.size() != 12 || attrib.vertices[3] != info.bbox_max[0]) {
    std::fprintf(stderr, "%s: the host's own tinyobjloader disagrees with topomatch's (%s)\n", kProgram, error.c_str());
    return 1;
  }
  std::printf("%s: the host's own tinyobjloader agrees with topomatch's\n", kProgram);
#endif
  std::printf("%s: topomatch %s; OBJ max x %.17g\n", kProgram, tm_version_string(), info.bbox_max[0]);
  return 0;
}
