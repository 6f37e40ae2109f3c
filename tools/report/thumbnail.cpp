#include "report/thumbnail.h"

#include "core/error.h"
#include "report/region_colours.h"

namespace topomatch {

std::vector<uint8_t> render_thumbnail(const RasterMesh& mesh, const ThumbnailOptions& options) {
  const RasterImage image = rasterize(mesh, options.raster);
  return encode_png(image.pixels.data(), image.width, image.height, image.channels, options.png);
}

std::vector<uint8_t> render_region_thumbnail(const RasterMesh& mesh, const uint32_t* vertex_regions,
                                             const ThumbnailOptions& options) {
  if (mesh.vertex_count > 0 && !vertex_regions)
    fail(ErrorCode::kInvalidArgument, "render_region_thumbnail: vertex_regions is null");
  const std::vector<uint8_t> colours = colour_by_region(vertex_regions, mesh.vertex_count);
  RasterMesh coloured = mesh;
  coloured.colours = colours.data();
  ThumbnailOptions o = options;
  o.raster.interpolate_colours = false;
  return render_thumbnail(coloured, o);
}

}  // namespace topomatch
