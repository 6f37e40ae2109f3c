// STL (stereolithography): ascii ("solid ... facet ... endsolid") or binary (80-byte header,
// uint32 facet count, 50 bytes per facet). Each facet gets fresh vertices; welding is repair's job.
#pragma once

#include "io/mesh_io.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace topomatch {

// True if the size is exactly 84 + 50 * (facet count in the header). Binary files whose header
// starts with "solid" are told from ascii ones this way.
bool is_binary_stl_size(const uint8_t* data, size_t size);

TriangleSoup read_stl(const uint8_t* data, size_t size, const LoadLimits& limits);
// Binary STL stores float32, so binary output rounds positions; ascii keeps full precision.
std::string write_stl(const TriangleSoup& soup, bool binary);

}  // namespace topomatch
