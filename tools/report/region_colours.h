// Colours for matched regions: a palette indexed by region id, and the pairing of two models'
// regions from a correspondence (a kind's flow), so matched regions share an id and a colour.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace topomatch {

// Vertices whose region has no partner; drawn in a light grey.
constexpr uint32_t kUnmatchedRegion = UINT32_MAX;

// RGB of region id: twelve well-separated colours, then further hues by the golden angle;
// kUnmatchedRegion is light grey. The same id gives the same colour on every thumbnail.
void region_colour(uint32_t id, uint8_t rgb[3]);

// Per-vertex RGB (3 bytes a vertex) of per-vertex region ids, for RasterMesh::colours.
std::vector<uint8_t> colour_by_region(const uint32_t* vertex_regions, size_t vertex_count);

// One entry of a correspondence between regions: mass moved from region `a` of the first model to
// region `b` of the second (a flow entry between features, each feature named by its region).
struct RegionLink {
  uint32_t a = 0;
  uint32_t b = 0;
  double mass = 0;
};

// The shared ids: each region of the first model and of the second model keyed by its own id.
struct RegionPairing {
  std::vector<uint32_t> a_region, b_region;  // the k-th matched pair, sharing id k
  // Shared ids of the per-vertex regions of a model (kUnmatchedRegion for a region in no pair).
  std::vector<uint32_t> shared_ids_a(const uint32_t* vertex_regions, size_t vertex_count) const;
  std::vector<uint32_t> shared_ids_b(const uint32_t* vertex_regions, size_t vertex_count) const;
};

// Pairs regions one to one: the masses of links between the same two regions are summed, then
// pairs are taken by decreasing mass (ties: smaller a, then smaller b) while both regions are
// free, so id 0 is the pair that carries the most mass. Links with a mass not above 0 are ignored.
RegionPairing pair_regions(const std::vector<RegionLink>& links);

}  // namespace topomatch
