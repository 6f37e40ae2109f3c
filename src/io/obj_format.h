// Wavefront OBJ through tinyobjloader. A validating pass over the text runs first, because
// tinyobjloader reads unparsable numbers as 0 and skips unknown lines and short faces; that pass
// gives line-numbered errors. Only "v" and "f" are used; no .mtl file is ever opened.
#pragma once

#include "io/mesh_io.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace topomatch {

// True for the statements of the OBJ specification that the reader accepts (v, vt, vn, f, g, ...).
bool is_obj_keyword(std::string_view token);

TriangleSoup read_obj(const uint8_t* data, size_t size, const LoadLimits& limits);
std::string write_obj(const TriangleSoup& soup);

}  // namespace topomatch
