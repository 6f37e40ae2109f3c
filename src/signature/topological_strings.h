// Topological strings with the Shape Diameter Function (Hong & Kim, "Retrieval of non-rigid 3D
// models based on approximated topological structure and local volume", seed 001, Sec. 3.1-3.2).
//
//   Eq. 1   IGD(p) = sum_q g(p, q): the integral geodesic at every vertex, by default Hilaga's
//           approximation from farthest-point base vertices weighted by their Voronoi cell areas
//           (geodesic/sampled_integral_geodesic.h), exactly (one field per vertex) as an option.
//           Both on the edge graph, so the option removes the sampling error only.
//   Centre  the vertex of least IGD (the paper's "surface center").
//   Tips    vertices whose IGD is the largest within the geodesic radius R_g = 3 sqrt(0.005
//           area(S)) (the paper's experiments, Table 1; the prose's sqrt(0.005 area 3) is the same
//           factor misplaced): candidates are the strict 1-ring maxima, each confirmed by a fast
//           marching ball of radius R_g. Ties of IGD are broken by vertex index, so a plateau
//           gives one tip. The global maximum is always a tip, so there is at least one string.
//   Paths   from each tip to the centre. The paper traces fast-marching shortest paths; here the
//           path descends the fast-marching distance from the centre along mesh edges (each
//           step to the neighbour nearest the centre; where none is nearer, the edge-graph
//           Dijkstra path from there), and the nodes are placed by that same distance.
//   Nodes   every T_n = 0.75 sqrt(0.005 area(S)) of geodesic distance from the tip towards the
//           centre (the tip itself first): node k is where the distance to the centre has fallen
//           by k T_n, on the path edge it falls on. Measured by the fast-marching field rather than
//           by the length of the zig-zag edge path, the node count does not grow when the mesh is
//           re-tessellated.
//   SDF     a node's value is the mean SDF of the one-ring faces of both ends of its edge (Fig.
//           5b), each face's SDF with a cone of 120 degrees and 30 rays (geometry/shape_diameter.h).
//   Eq. 2   nsdf = sdf / sqrt(area(S)).
// S is the connected component of largest area (ties: the lower label); the others are ignored,
// as the paths cannot reach them. One string per tip, ordered by decreasing IGD of the tip (ties:
// lower vertex); a string holds the nsdf of its nodes from the tip to the centre.
#pragma once

#include "geodesic/integral_geodesic.h"
#include "geodesic/sampled_integral_geodesic.h"
#include "geometry/shape_diameter.h"
#include "mesh/surface_mesh.h"
#include "signature/signature.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace topomatch {

constexpr uint32_t kMaxStringsBaseVertices = 65536;

struct TopologicalStringOptions {
  bool exact_integral_geodesic = false;  // integral_geodesic_all (slow: one field per vertex)
  uint32_t base_vertices = 128;          // sampled_integral_geodesic.h bases, [1, kMaxStringsBaseVertices]
  double tip_radius_factor = 3.0;        // R_g = factor * sqrt(0.005 area(S)) (Table 1: 3), > 0
  double node_spacing_factor = 0.75;     // T_n = factor * sqrt(0.005 area(S)) (Table 2: 0.75), > 0
  ShapeDiameterOptions sdf;              // cone angle, rays, outlier rule
  // At most this many strings (the tips of largest IGD are kept) and nodes per string (the ones
  // nearest the tip). Caps against degenerate meshes; the paper's models have under 10 strings
  // and 64 nodes in all on average.
  uint32_t max_strings = 256;
  uint32_t max_nodes_per_string = 4096;
  // Called before each long step (each base's field, each tip's ball, ...); may throw to cancel.
  std::function<void()> check;
};

// Throws Error(kInvalidArgument) for an option out of range.
void check_topological_string_options(const TopologicalStringOptions& options);

// The structure behind the signature, for tests and visualisation.
struct TopologicalStructure {
  uint32_t centre = kInvalidIndex;
  std::vector<double> integral_geodesic;     // Eq. 1 per vertex (over its own component)
  double area = 0;                           // area(S) of the component described
  double tip_radius = 0;                     // R_g
  double node_spacing = 0;                   // T_n
  std::vector<uint32_t> tips;                // in string order
  std::vector<std::vector<uint32_t>> paths;  // per tip: vertices from the tip to the centre
  // Per string, per node: the path edge (its two vertices; both the tip at the tip) and the raw SDF.
  std::vector<std::vector<std::array<uint32_t, 2>>> node_edges;
  std::vector<std::vector<double>> node_sdf;
};

// Throws Error(kEmptyMesh) for a mesh without faces or area, Error(kInvalidArgument) for bad
// options, Error(kNonFinite) for a non-finite position.
TopologicalStructure topological_structure(const SurfaceMesh& mesh, const TopologicalStringOptions& options = {});

// The strings kind's payload: one string per protrusion tip, by decreasing integral geodesic of
// the tip.
struct StringsSignature {
  static constexpr SignatureKind kKind = SignatureKind::kStrings;
  std::vector<TopologicalString> strings;
};

// The strings signature: Eq. 2 applied to the structure's SDF values.
StringsSignature strings_signature(const SurfaceMesh& mesh, const TopologicalStringOptions& options = {});

}  // namespace topomatch
