// Everything else an asset pipeline holds (glTF 2.0, FBX, COLLADA, 3DS, Blender, X, ...) through
// Assimp (Debian's libassimp-dev), when the library is built with it (CMake option
// TOPOMATCH_WITH_ASSIMP, on when Assimp is found). Every mesh of the scene, with its node
// transforms applied (aiProcess_PreTransformVertices), polygons triangulated, points and lines
// dropped, goes into one TriangleSoup; repair then does what it does for every other format, so
// Assimp's own vertex joining is not used.
#pragma once

#include "io/mesh_io.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace topomatch {

// True when the library was built with Assimp.
bool assimp_available();

// Extensions Assimp reads that the project's own loaders do not (".gltf", ".glb", ".fbx", ...),
// case-insensitive; false for everything when built without Assimp.
bool assimp_extension(const std::string& path);

// From memory: `hint` is the file extension without the dot ("glb", "fbx"), or empty to let
// Assimp guess. A glTF whose buffers live in other files needs read_assimp_file. Throws
// Error(kUnknownFormat) without Assimp, kMalformed with Assimp's message when it cannot read the
// data, kEmptyMesh when the scene has no triangles, kLimitExceeded / kNonFinite as the other loaders.
TriangleSoup read_assimp(const uint8_t* data, size_t size, const std::string& hint, const LoadLimits& limits);
// The extension hint the content suggests ("glb", "fbx", "dae"; empty if none): read_assimp uses it
// when given no hint, since Assimp cannot tell every format from memory by itself.
std::string assimp_hint(const uint8_t* data, size_t size);
TriangleSoup read_assimp_file(const std::string& path, const LoadLimits& limits);

}  // namespace topomatch
