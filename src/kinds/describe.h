// Describing a mesh: the one function that turns a SurfaceMesh into its signature, with one
// options struct covering every stage (topology, then features), and the exact quantisation the
// saved form uses applied last, so the result is byte-identical however it is stored.
#pragma once

#include <cstdint>
#include <functional>

#include "mesh/simplify.h"
#include "mesh/surface_mesh.h"
#include "signature/bdla_features.h"
#include "signature/d2_distribution.h"
#include "signature/heat_kernel.h"
#include "signature/mlsd_features.h"
#include "signature/mrg_features.h"
#include "signature/signature.h"
#include "signature/topological_strings.h"
#include "signature/tree_sha.h"
#include "topology/bidirectional_analysis.h"

namespace topomatch {

// describe's BDLA topology settings: four Modified LSD seeds (the farthest pair plus two by
// farthest-point sampling, the thesis's own remedy for the slicing direction, Sec. 7.2) and a final
// region (the body) of at least 30% of the area (BdlaOptions' own default is 0.1). How they were
// chosen, and on which sets: docs/KINDS.md, "BDLA: its settings".
inline BdlaOptions default_describe_topology() {
  BdlaOptions o;
  o.seed_count = 4;
  o.min_final_fraction = 0.3;
  return o;
}

// The proxy budget describe uses unless told otherwise (DescribeOptions::proxy_vertices).
constexpr uint32_t kDefaultProxyVertices = 5000;

struct DescribeOptions {
  BdlaOptions topology = default_describe_topology();  // Sec. 5.2: seeds, noise filter
  BdlaFeatureOptions features;                         // Sec. 5.3: distances, histograms
  SignatureKind kind = SignatureKind::kBdla;           // which method; the other kinds' options below
  D2Options d2;                                        // kD2: Osada 2001
  MlsdFeatureOptions mlsd;                             // kMlsd: thesis chapter 4
  TopologicalStringOptions strings;                    // kStrings: Hong & Kim (seed 001); strings.check is describe's
  MrgFeatureOptions mrg;                               // kReeb: Hilaga 2001
  HeatKernelOptions heat;                              // kHeat: Sun et al. 2009 heat kernel signature
  TreeShaOptions treesha;                              // kTreeSha: TreeSha (seed 004), the tree of ADF maxima
  // Resource limits, checked before anything is computed (kLimitExceeded); 0 means none.
  // max_memory_bytes bounds the estimated peak, describe_memory_estimate().
  uint64_t max_vertices = 0;
  uint64_t max_faces = 0;
  uint64_t max_memory_bytes = 0;
  // Multiresolution describe: a mesh of more than proxy_vertices vertices is described through a
  // proxy of at most that many (mesh/simplify.h: quadric edge collapse, topology kept), so the
  // cost stops growing with the mesh; 0 describes the mesh itself (docs/BENCHMARKS.md has the
  // figures at full resolution and through proxies of 2500 and 5000). The limits above apply to the
  // mesh as given. With a proxy, the features' vertex ids (BDLA, MLSD, strings) and regions_out's
  // seeds and region_of_vertex are the mesh's (each proxy vertex stands for the original vertex
  // nearest to it; each original vertex takes its proxy vertex's region), positions are the
  // proxy's, and regions_out's diagrams, clusters and regions are the proxy's.
  uint32_t proxy_vertices = kDefaultProxyVertices;
  // Called with the fraction done and the stage about to run ("topology", "features", ...) at
  // every stage of describe_mesh; returning false stops it with Error(kCancelled). Unset: never.
  std::function<bool(double fraction, const char* stage)> progress;
};

// Peak bytes describe_mesh adds per mesh vertex for BDLA (and its seeds), for strings (and the
// sampled integral geodesic's bases); tests/test_limits.cpp checks that the estimate covers the
// peak measured on a 43k-vertex creature (docs/BENCHMARKS.md, "Describe memory").
constexpr uint64_t kDescribeBytesPerVertex = 640;
constexpr uint64_t kDescribeBytesPerVertexPerSeed = 16;
constexpr uint64_t kDescribeBytesPerVertexStrings = 1024;
constexpr uint64_t kDescribeBytesPerVertexPerBase = 4;
// The peak bytes describe_mesh(mesh, options) is expected to add, for options.kind (each kind's
// entry, kinds/kind_table.h); max_memory_bytes is checked against it. Error(kInvalidArgument) for
// an unknown kind.
uint64_t describe_memory_estimate(const SurfaceMesh& mesh, const DescribeOptions& options);

// kBdla (thesis chapter 5): Bi-Directional LSD Analysis, then per-point and per-ring features.
// When regions_out is given it receives the partition the features came from (for
// visualisation); for the other kinds it is reset to an empty BdlaResult. kD2: d2_signature;
// kMlsd: mlsd_signature; kStrings: strings_signature; kReeb: mrg_signature; kHeat: heat_kernel_signature; kFused: the
// kBdla signature (regions_out as for kBdla) with the kStrings signature's strings and the kHeat signature's
// descriptor, each part equal to what its own kind gives. Throws Error(kInvalidArgument) for an unknown kind.
Signature describe_mesh(const SurfaceMesh& mesh, const DescribeOptions& options = {},
                        BdlaResult* regions_out = nullptr);

}  // namespace topomatch
