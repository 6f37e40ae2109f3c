// OFF (Object File Format, Geomview): "[ST][C][N]OFF" header, vertex and face counts, one vertex
// per line (extra values such as colours and normals ignored), one polygon per line as
// "n i0 ... i(n-1)" followed by optional colour values. '#' starts a comment.
#pragma once

#include "io/mesh_io.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace topomatch {

// True if `token` is an OFF header keyword; *supported is false for the homogeneous (4OFF) and
// n-dimensional (nOFF) variants, which the reader rejects.
bool is_off_keyword(std::string_view token, bool* supported);

TriangleSoup read_off(const uint8_t* data, size_t size, const LoadLimits& limits);
std::string write_off(const TriangleSoup& soup);

}  // namespace topomatch
