// TreeSha (Biasotti, Giachetti et al., seed 004): the tree of the autodiffusion function's maxima
// across heat scales. For the unit-area mesh, at T log-spaced times (Sec. 3.2),
//   ADF(x, t) = K(x, x, t) = sum_i exp(-lambda_i t) phi_i(x)^2     (Eq. 2 at y = x)
// from the smallest eigenpairs of the cotangent Laplacian (geometry/laplace_spectrum.h, as the heat
// kind). At each time: the maxima over the vertex 1-ring that persist (0-dimensional persistence of
// the superlevel sets, Edelsbrunner et al. 2002) and their basins of attraction, by the
// persistence-based clustering the paper cites ([SOCG10], Skraba et al. 2010): every vertex joins
// the cluster of its highest neighbour (the discrete steepest ascent) and two clusters that meet
// merge, the lower into the higher, when the lower one's maximum is at most the threshold above the
// meeting vertex. The surviving clusters are exactly the maxima whose persistence exceeds the
// threshold, and since the persistence diagram moves by at most |f - g|_inf under a perturbation
// (stability theorem of Cohen-Steiner et al.), maxima well above the threshold and their basins
// stay put under near-isometric deformation and re-tessellation, which a plain steepest ascent
// (every noise maximum its own basin) does not give. The basins partition the surface.
//
// The tree (Sec. 3.2): a node per surviving maximum and time; a maximum at t_j is the child of the
// maximum at t_{j+1} whose basin holds its vertex; "one-child configurations" (a node with one
// child that is its parent's only child: one maximum seen at consecutive times) are removed, the
// edge then spanning several times; the maxima of the last time hang from an artificial root.
// Node attributes: degree (the number of children) and the basin's share of the surface area; edge
// weight: the number of times the edge spans, w = |i - j|, the paper's persistence of a maximum
// through scale space. Colour (the basin's CIELab histogram and mean colour, Eq. 9-10) is a later
// node attribute: TreeShaNode grows fields, the saved form a format version.
#pragma once

#include "mesh/surface_mesh.h"
#include "signature/signature.h"

#include <array>
#include <cstdint>
#include <vector>

namespace topomatch {

constexpr uint32_t kMaxTreeShaTimes = 64;
constexpr uint32_t kMaxTreeShaEigenpairs = 1000;
constexpr uint32_t kMaxTreeShaNodes = 1u << 20;
constexpr uint32_t kTreeShaNone = UINT32_MAX;  // the root's parent and vertex

struct TreeShaOptions {
  // Smallest Laplacian eigenpairs in the sum: the heat kind's 60, so both share one eigen-solve.
  // The paper takes 300 (its t_min is from lambda_300); with fewer the smallest scale is coarser.
  uint32_t eigenpairs = 60;
  uint32_t times = 10;           // log-spaced in [t_min, t_max] (Sec. 3.2: ten)
  double min_time_factor = 0.4;  // t_min = min_time_factor ln 10 / lambda_max (Sec. 3.2: 0.4)
  double max_time_factor = 4.0;  // t_max = max_time_factor ln 10 / lambda_1 (Sec. 3.2: 4)
  // Maxima kept: persistence > this x the scale's mean ADF (see tree_sha_scales). Chosen on
  // generated creatures (tests/test_tree_sha.cpp), not on the evaluation sets: their limb tips
  // persist by 0.7 to 3, the ripples of the truncated sum at the smallest times by up to 0.5.
  double persistence = 0.3;
};

// Throws Error(kInvalidArgument) for eigenpairs outside [2, 1000], times outside [2, 64], a time
// factor not finite or <= 0, min_time_factor >= max_time_factor, or persistence not in [0, 1].
void check_tree_sha_options(const TreeShaOptions& options);

// One node of the tree. Nodes are stored root first, then by level from the largest time down
// (ties by vertex), so a parent always comes before its children.
struct TreeShaNode {
  uint32_t parent = kTreeShaNone;    // index in nodes; kTreeShaNone for the root
  uint32_t level = 0;                // the time index of its maximum (0 = t_min); the root's is times.size()
  uint32_t vertex = kTreeShaNone;    // the maximum's vertex; kTreeShaNone for the root
  std::array<double, 3> position{};  // the vertex's position (mesh coordinates; the root's is 0)
  double area = 0;                   // the basin's share of the surface area; 1 for the root
  double persistence = 0;            // the maximum's persistence over the scale's mean ADF; 0 for the root
};

// The TreeSha kind's payload.
struct TreeShaSignature {
  static constexpr SignatureKind kKind = SignatureKind::kTreeSha;
  std::vector<double> times;       // the diffusion times, ascending (unit-area mesh)
  std::vector<TreeShaNode> nodes;  // root first; see TreeShaNode
};

// The number of children of each node (its degree in Eq. 7); Error(kInvalidArgument) when the
// nodes do not form a tree as TreeShaNode describes (check_tree_sha_tree).
std::vector<uint32_t> tree_sha_degrees(const TreeShaSignature& tree);
// Throws Error(kInvalidArgument) naming the first node that breaks the layout: no nodes, a root
// that is not first or not at level times.size(), a parent at or after its child or not at a larger
// level, an area outside [0, 1] or a persistence or position not finite, times not finite, positive
// and ascending, or more than kMaxTreeShaNodes nodes.
void check_tree_sha_tree(const TreeShaSignature& tree);

// The maxima of one function over the mesh, filtered by persistence, and their basins.
struct AdfMaxima {
  std::vector<uint32_t> vertex;     // the surviving maxima, highest first
  std::vector<double> persistence;  // of each, in the function's units; the highest of a component
                                    // gets its value minus the component's minimum
  std::vector<double> area;         // the mass of each basin (of the masses given)
  std::vector<uint32_t> basin;      // per vertex, the index of its maximum; kTreeShaNone for a vertex without mass
};

// Persistence-based clustering of f over the 1-ring graph (see above): the maxima whose
// persistence exceeds `threshold` (every component keeps its highest), and their basins. Vertices
// with mass 0 (in no triangle) take no part. Ties are broken by the vertex index, lower first.
AdfMaxima adf_maxima(const SurfaceMesh& mesh, const std::vector<double>& f, const std::vector<double>& mass,
                     double threshold);

// The scales the tree is built from: the times, and at each the ADF and its maxima.
struct TreeShaScales {
  std::vector<double> times;
  std::vector<std::vector<double>> adf;  // per time, per vertex: the normalised ADF (below)
  std::vector<AdfMaxima> maxima;         // per time, with the threshold options.persistence
};

// The normalised ADF at each time and its maxima. Normalisation: the times follow Sec. 3.2,
// t_min = 0.4 ln 10 / lambda_max and t_max = 4 ln 10 / lambda_1 (the paper's lambda_300 and
// lambda_2, counting from lambda_1 = 0), here with lambda_1 the smallest non-zero eigenvalue and
// lambda_max the largest one kept, so the scales follow the shape; the unit-area mesh makes them
// scale-invariant. The last cluster of eigenvalues (consecutive ones within 1%) is not kept: the
// truncation may cut that eigenspace, and a partial eigenspace's sum of phi^2 depends on the basis
// the solver picked in it (on a sphere it is not constant), so the maxima would not be invariant. The function is (ADF
// - ADF_inf) / mean(ADF - ADF_inf), ADF_inf the zero-eigenvalue (constant per component) part: the same maxima and
// basins as the ADF (an increasing affine map at each time), and a mean of 1 at every time, so that the persistence
// threshold means the same at every scale. On a round sphere the function is 1 everywhere (the addition theorem), so
// the icosphere's small unevenness stays below any reasonable threshold. Throws check_tree_sha_options' errors,
// laplace_spectrum's, and Error(kInvalidMesh) for a mesh with no non-zero eigenvalue.
TreeShaScales tree_sha_scales(const SurfaceMesh& mesh, const TreeShaOptions& options = {});

// The tree of the scales (positions from the mesh), pruned and rooted as above.
TreeShaSignature tree_sha_from_scales(const SurfaceMesh& mesh, const TreeShaScales& scales);

// tree_sha_from_scales(mesh, tree_sha_scales(mesh, options)).
TreeShaSignature tree_sha_signature(const SurfaceMesh& mesh, const TreeShaOptions& options = {});

// Peak bytes tree_sha_signature allocates for a mesh of n vertices.
uint64_t tree_sha_memory_estimate(uint64_t n, const TreeShaOptions& options = {});

}  // namespace topomatch
