// A model's thumbnail for the report: the mesh drawn by the rasterizer and encoded as PNG.
#pragma once

#include <cstdint>
#include <vector>

#include "report/png_writer.h"
#include "report/rasterize.h"

namespace topomatch {

struct ThumbnailOptions {
  RasterizeOptions raster;  // size, view, shading (160 x 160, 2 x 2 samples a pixel by default)
  PngOptions png;
};

// PNG bytes of the mesh; throws what rasterize and encode_png throw.
std::vector<uint8_t> render_thumbnail(const RasterMesh& mesh, const ThumbnailOptions& options = {});

// The same mesh with every vertex in the colour of its region id (region_colour), regions drawn
// with crisp borders (each triangle in its corners' majority region). vertex_regions has
// mesh.vertex_count entries; mesh.colours is ignored.
std::vector<uint8_t> render_region_thumbnail(const RasterMesh& mesh, const uint32_t* vertex_regions,
                                             const ThumbnailOptions& options = {});

}  // namespace topomatch
