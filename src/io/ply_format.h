// PLY (Stanford polygon file): ascii, binary_little_endian and binary_big_endian bodies.
// Positions come from the scalar x/y/z properties of element "vertex" (any scalar type),
// polygons from the integer list "vertex_indices" (or "vertex_index") of element "face".
// Every other element and property, list or scalar, is read past and ignored.
#pragma once

#include "io/mesh_io.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace topomatch {

TriangleSoup read_ply(const uint8_t* data, size_t size, const LoadLimits& limits);
// binary=true writes binary_little_endian; positions as double so they read back exactly.
std::string write_ply(const TriangleSoup& soup, bool binary);

}  // namespace topomatch
