// Bi-Directional LSD Analysis (thesis Sec. 5.2): Modified Level Set Diagrams grown from two (or
// more) seeds, mv_clusters of their maxima (Eq. 5.1), protrusion regions (Eq. 5.2-5.6) and segment
// regions (Eq. 5.7-5.8) ending with the final region. The output is the partition of the surface
// into bounded regions, with their topological points (protrusion tips) and rings (boundaries).
#pragma once

#include <functional>

#include "geodesic/heat_method.h"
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
  std::vector<uint32_t> vertices;   // the vertices of the region, ascending
  std::vector<uint32_t> ring;       // boundary ring R (Eq. 5.5 / 5.8): the region's vertices with a
                                    // neighbour outside all regions extracted so far; ascending;
                                    // empty for the final region
  uint32_t tip = kInvalidIndex;     // topological point z of a protrusion region (Eq. 5.3's seed)
  uint32_t parent = kInvalidIndex;  // the region grown next from this one's ring (toward the body);
                                    // kInvalidIndex for the final region (and for a region whose
                                    // ring nothing else grew from, which then hangs off the final one)
  std::vector<uint32_t> children;   // regions whose parent this is, ascending
  double area = 0;                  // sum of the region's vertex areas
};

struct BdlaResult {
  std::vector<uint32_t> seeds;                    // LSD sources, seeds[0..1] the farthest pair
  std::vector<LevelSetDiagram> diagrams;          // one per seed
  std::vector<std::array<uint32_t, 2>> clusters;  // mv_clusters {m, f(m)} (m == f(m) when unpaired)
  std::vector<BoundedRegion> regions;             // extraction order; the final region is last
  std::vector<uint32_t> region_of_vertex;         // region index per vertex (every vertex has one)
};

constexpr uint32_t kMinBdlaSeeds = 2;  // the farthest pair: the analysis is bidirectional
constexpr uint32_t kMaxBdlaSeeds = 64;

struct BdlaOptions {
  // LSD sources: the farthest pair, then (seed_count > 2) farthest-point sampling, the thesis's
  // remedy for the slicing direction (Sec. 6.2.1, 7.2). In [kMinBdlaSeeds, kMaxBdlaSeeds].
  uint32_t seed_count = 2;
  // Eq. 5.6: a protrusion region is kept when its average normal angle exceeds this, in [0, 180].
  double normal_angle_threshold_deg = 50.0;
  // A maximum whose LSD parent is the source itself has no saddle to bound it (a tube, a sphere):
  // the source's distance to z then counts only this fraction in Eq. 5.3, in [0, 1].
  double source_parent_fraction = 1.0 / 3.0;
  // A segment region is not extracted when it would leave less than this fraction of the
  // component's area for the final region (the body), in [0, 1].
  double min_final_fraction = 0.1;
  MlsdOptions lsd;  // lsd.distance_field must stay unset (each source has its own field)
  // Sweep the LSDs over heat-method distances instead of edge Dijkstra (one factorisation per
  // mesh, tens of milliseconds at 10k vertices); the regions' geodesic balls stay edge Dijkstra.
  bool heat_method_lsd = false;
  HeatMethodOptions heat;
  // Called before each Modified LSD is swept; it may throw to stop (describe's cancellation).
  std::function<void()> check;
};

// Throws Error(kInvalidArgument) for an option out of range, with the message prefix + the field +
// " must be ...": seed_count outside [kMinBdlaSeeds, kMaxBdlaSeeds], normal_angle_threshold_deg
// outside [0, 180], min_final_fraction or source_parent_fraction outside [0, 1] (NaN is outside),
// lsd.distance_field set. The C ABI checks its BDLA fields with it, under their own names.
void check_bdla_options(const BdlaOptions& options, const char* prefix = "bidirectional analysis: ");

// The Bi-Directional LSD Analysis of the largest connected component (by area); the vertices of
// every other component (and isolated vertices) join the final region, so every vertex has a
// region. Deterministic. Throws what check_bdla_options throws, before any work, and
// Error(kEmptyMesh) for a mesh without vertices.
BdlaResult bidirectional_lsd_analysis(const SurfaceMesh& mesh, const BdlaOptions& options = {});

}  // namespace topomatch
