// Bi-Directional LSD Analysis (thesis Sec. 5.2): Modified Level Set Diagrams grown from two (or
// more) seeds, mv_clusters of their maxima (Eq. 5.1), protrusion regions (Eq. 5.2-5.6) and segment
// regions (Eq. 5.7-5.8) ending with the final region. The output is the partition of the surface
// into bounded regions, with their topological points (protrusion tips) and rings (boundaries).
#pragma once

#include "mesh/surface_mesh.h"
#include "topology/level_set_diagram.h"

#include <array>
#include <cstdint>
#include <vector>

namespace topomatch {

enum class RegionKind : uint8_t {
  kProtrusion = 0,  // PR: grown from a protrusion tip z (fingers, ears, tail tips)
  kSegment = 1,     // SR: grown from the ring of an earlier region (limbs, neck)
  kFinal = 2,       // what is left at the end (the body); the root of the region tree
};

struct BoundedRegion {
  RegionKind kind = RegionKind::kFinal;
  std::vector<uint32_t> vertices;  // the vertices of the region, ascending
  std::vector<uint32_t> ring;      // boundary ring R (Eq. 5.5 / 5.8): the region's vertices with a
                                   // neighbour outside all regions extracted so far; ascending;
                                   // empty for the final region
  uint32_t tip = kInvalidIndex;    // topological point z of a protrusion region (Eq. 5.3's seed)
  uint32_t parent = kInvalidIndex; // the region grown next from this one's ring (toward the body);
                                   // kInvalidIndex for the final region (and for a region whose
                                   // ring nothing else grew from, which then hangs off the final one)
  std::vector<uint32_t> children;  // regions whose parent this is, ascending
  double area = 0;                 // sum of the region's vertex areas
};

struct BdlaResult {
  std::vector<uint32_t> seeds;                    // LSD sources, seeds[0..1] the farthest pair
  std::vector<LevelSetDiagram> diagrams;          // one per seed
  std::vector<std::array<uint32_t, 2>> clusters;  // mv_clusters {m, f(m)} (m == f(m) when unpaired)
  std::vector<BoundedRegion> regions;             // extraction order; the final region is last
  std::vector<uint32_t> region_of_vertex;         // region index per vertex (every vertex has one)
};

}  // namespace topomatch
