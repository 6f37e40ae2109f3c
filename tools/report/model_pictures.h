// Pictures of the models a C ABI host holds, for the report: a tm_mesh's arrays for the
// rasterizer, and the regions two signatures' flow matches (kinds with a correspondence and vertex
// regions: BDLA, and fused through its BDLA part), coloured alike on both models.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "report/rasterize.h"
#include "report/region_colours.h"
#include "report/thumbnail.h"
#include "topomatch.h"

namespace topomatch {

// A mesh as plain arrays (the repaired mesh of tm_mesh_get_positions / tm_mesh_get_indices).
struct MeshArrays {
  std::vector<double> positions;
  std::vector<uint32_t> indices;
  RasterMesh raster() const;
};

// Throws Error with the failing call's status and message.
MeshArrays mesh_arrays(tm_context* context, const tm_mesh* mesh);

// The region of every vertex of the described mesh (tm_signature_get_vertex_regions); empty for a
// signature without regions (a loaded one, or a kind that has none). Throws Error on a failed call.
std::vector<uint32_t> signature_vertex_regions(tm_context* context, const tm_signature* signature);

// The regions of a and b paired by the flow of tm_signature_match (each flow entry links the
// regions of its two features; pair_regions). False, with out empty, when the kind has no
// correspondence or either signature has no vertex regions. Throws Error on a failed call.
bool pair_signature_regions(tm_context* context, const tm_signature* a, const tm_signature* b,
                            const tm_distance_options* options, RegionPairing& out);

// The two thumbnails of one pair: matched regions in the same colour on both, the rest grey.
struct RegionPictures {
  std::vector<uint8_t> a_png, b_png;  // both empty when the pair has no matched regions or a mesh is missing
};

// The region pictures' size on the page: half a thumbnail, 80 x 80 (3 x 3 samples a pixel).
ThumbnailOptions region_thumbnail_options();

// For pairs (a, b) of model indices: each model's mesh obtained once from load (false: no mesh, its
// pictures stay empty) and its vertex regions from signatures[model] (nullptr: none). The pairs'
// flows are computed first, then one model at a time is loaded and drawn, so at most one mesh is
// held. Throws what the C ABI calls and the rasterizer throw.
std::vector<RegionPictures> region_pictures(tm_context* context, const std::vector<std::pair<size_t, size_t>>& pairs,
                                            const std::vector<const tm_signature*>& signatures,
                                            const std::function<bool(size_t model, MeshArrays& out)>& load,
                                            const tm_distance_options* options = nullptr,
                                            const ThumbnailOptions& thumbnail = region_thumbnail_options());

}  // namespace topomatch
