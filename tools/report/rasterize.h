// A small software rasterizer for thumbnails: an orthographic view fitted to the model, a z-buffer,
// Lambert shading under a headlight, supersampled anti-aliasing. It takes plain arrays (what the C
// ABI's tm_mesh_get_positions / tm_mesh_get_indices give), not the library's mesh.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace topomatch {

// A borrowed triangle mesh: 3 doubles per vertex, 3 indices per triangle, and optionally 3 bytes
// (RGB) per vertex.
struct RasterMesh {
  const double* positions = nullptr;
  size_t vertex_count = 0;
  const uint32_t* indices = nullptr;
  size_t index_count = 0;            // a multiple of 3
  const uint8_t* colours = nullptr;  // vertex_count RGB triples, or nullptr for base_colour
};

enum class Shading : int32_t {
  kFlat = 0,     // one normal per triangle
  kGouraud = 1,  // area-weighted vertex normals, intensity interpolated over the triangle
};

struct RasterizeOptions {
  uint32_t width = 160;
  uint32_t height = 160;
  uint32_t supersample = 2;  // samples per pixel along each axis, 1 to 8 (2: 2 x 2 per pixel)
  // From the model towards the viewer (need not be unit length): a 3/4 view from the front (+z),
  // the right and above, for models whose up is +y.
  double view_direction[3] = {0.52, 0.42, 0.74};
  double up[3] = {0.0, 1.0, 0.0};  // projected onto the image plane; any other axis if parallel
  double margin = 0.06;            // fraction of the image left free on each side, 0 to 0.45
  Shading shading = Shading::kGouraud;
  double ambient = 0.28;  // intensity = ambient + diffuse * |cos(normal, headlight)|
  double diffuse = 0.72;
  bool back_faces = true;           // draw triangles facing away (open or inconsistently oriented meshes)
  bool interpolate_colours = true;  // false: each triangle takes its vertices' majority colour (regions)
  uint8_t base_colour[3] = {176, 190, 214};
  uint8_t background[4] = {255, 255, 255, 255};  // RGBA; its alpha matters only with alpha = true
  bool alpha = false;                            // RGBA output (alpha = covered fraction) instead of RGB
};

// The orthographic view a picture was drawn with: a model point p lands at output pixel
// coordinates (x, y) = (offset_x + scale * dot(p - origin, right), offset_y - scale * dot(p - origin, up)),
// x to the right and y down from the top-left corner of the image; depth = dot(p - origin, toward)
// grows towards the viewer.
struct RasterView {
  double origin[3] = {0, 0, 0};
  double right[3] = {1, 0, 0};
  double up[3] = {0, 1, 0};
  double toward[3] = {0, 0, 1};
  double scale = 0;  // output pixels per model unit; 0 when nothing was fitted
  double offset_x = 0;
  double offset_y = 0;

  void to_image(const double p[3], double* x, double* y) const;
};

struct RasterImage {
  uint32_t width = 0;
  uint32_t height = 0;
  uint32_t channels = 3;        // 3 (RGB) or 4 (RGBA)
  std::vector<uint8_t> pixels;  // width * height * channels bytes, rows from the top
  RasterView view;
  size_t triangles_drawn = 0;  // triangles with finite corners and a non-zero area on screen
};

// Draws the mesh. Throws Error(kInvalidArgument) for an index_count not a multiple of 3, an index
// not below vertex_count, null arrays with non-zero counts or an option out of range, and
// Error(kLimitExceeded) beyond 2^24 samples (width x height x supersample^2). Triangles with a NaN
// or infinite corner are skipped (and their corners left out of the fit); with nothing left to
// draw (no triangles, a zero-size box, a view edge-on to a flat mesh) the image is the background.
RasterImage rasterize(const RasterMesh& mesh, const RasterizeOptions& options = {});

}  // namespace topomatch
