#include "io/assimp_format.h"

#include "core/error.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string_view>

#ifdef TOPOMATCH_HAVE_ASSIMP
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#endif

namespace topomatch {
namespace {

std::string lower_extension(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

#ifdef TOPOMATCH_HAVE_ASSIMP
constexpr unsigned kSteps =
    aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_PreTransformVertices | aiProcess_ValidateDataStructure;

void configure(Assimp::Importer& importer) {
  // Points and lines are no surface: drop them instead of handing them over.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
}

TriangleSoup to_soup(const aiScene* scene, const LoadLimits& limits, const std::string& where) {
  uint64_t vertices = 0, faces = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    vertices += scene->mMeshes[m]->mNumVertices;
    faces += scene->mMeshes[m]->mNumFaces;
  }
  io_detail::check_limits(vertices, faces, limits, where);
  TriangleSoup soup;
  soup.positions.reserve(vertices);
  soup.triangles.reserve(faces);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const uint64_t base = soup.positions.size();
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        fail(ErrorCode::kNonFinite,
             where + ": mesh " + std::to_string(m) + " vertex " + std::to_string(v) + " is not finite");
      soup.positions.push_back({p.x, p.y, p.z});
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // triangulated: only stray points or lines remain
      std::array<uint32_t, 3> t{};
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices)
          fail(ErrorCode::kMalformed,
               where + ": mesh " + std::to_string(m) + " face " + std::to_string(f) + " has an index out of range");
        t[k] = static_cast<uint32_t>(base + face.mIndices[k]);
      }
      soup.triangles.push_back(t);
    }
  }
  if (soup.triangles.empty()) fail(ErrorCode::kEmptyMesh, where + ": the scene has no triangles");
  return soup;
}
#endif

}  // namespace

bool assimp_available() {
#ifdef TOPOMATCH_HAVE_ASSIMP
  return true;
#else
  return false;
#endif
}

bool assimp_extension(const std::string& path) {
#ifdef TOPOMATCH_HAVE_ASSIMP
  const std::string ext = lower_extension(path);
  if (ext.empty() || ext == "obj" || ext == "off" || ext == "ply" || ext == "stl") return false;
  return Assimp::Importer().IsExtensionSupported("." + ext);
#else
  (void)path;
  return false;
#endif
}

std::string assimp_hint(const uint8_t* data, size_t size) {
  const std::string_view head(reinterpret_cast<const char*>(data), std::min<size_t>(size, 1024));
  if (head.substr(0, 4) == "glTF") return "glb";
  if (head.substr(0, 18) == "Kaydara FBX Binary" || head.substr(0, 5) == "; FBX") return "fbx";
  if (head.find("<COLLADA") != std::string_view::npos) return "dae";
  return "";
}

TriangleSoup read_assimp(const uint8_t* data, size_t size, const std::string& hint, const LoadLimits& limits) {
#ifdef TOPOMATCH_HAVE_ASSIMP
  if (size == 0) fail(ErrorCode::kEmptyMesh, "empty input");
  if (limits.max_memory_bytes != 0 && size > limits.max_memory_bytes)
    fail(ErrorCode::kLimitExceeded, "the input has " + std::to_string(size) +
                                        " bytes, over max_memory_bytes = " + std::to_string(limits.max_memory_bytes));
  Assimp::Importer importer;
  configure(importer);
  const std::string h = hint.empty() ? assimp_hint(data, size) : hint;
  const aiScene* scene = importer.ReadFileFromMemory(data, size, kSteps, h.c_str());
  if (!scene) fail(ErrorCode::kMalformed, std::string("assimp: ") + importer.GetErrorString());
  return to_soup(scene, limits, "assimp");
#else
  (void)data, (void)size, (void)hint, (void)limits;
  fail(ErrorCode::kUnknownFormat, "this topomatch was built without Assimp (CMake option TOPOMATCH_WITH_ASSIMP)");
#endif
}

TriangleSoup read_assimp_file(const std::string& path, const LoadLimits& limits) {
#ifdef TOPOMATCH_HAVE_ASSIMP
  // read_mesh_file has checked that the path is a readable file within the memory budget.
  Assimp::Importer importer;
  configure(importer);
  const aiScene* scene = importer.ReadFile(path, kSteps);
  if (!scene) fail(ErrorCode::kMalformed, path + ": assimp: " + importer.GetErrorString());
  return to_soup(scene, limits, path);
#else
  (void)limits;
  fail(ErrorCode::kUnknownFormat,
       path + ": this topomatch was built without Assimp (CMake option TOPOMATCH_WITH_ASSIMP)");
#endif
}

}  // namespace topomatch
