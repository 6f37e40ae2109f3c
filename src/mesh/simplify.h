// Mesh simplification by quadric error metrics (Garland & Heckbert 1997, "Surface simplification
// using quadric error metrics"): a proxy of a dense mesh with a bounded number of vertices, for the
// descriptors that need only its shape. Each vertex carries the area-weighted quadric of its faces'
// planes (plus perpendicular planes along boundary edges, so that borders stay where they are);
// edges are collapsed cheapest first from a priority queue with lazy invalidation (with a small
// edge-length term, so that the proxy's triangles stay well shaped for the Laplacian), each to the
// quadric's optimum when its system is well conditioned and the optimum lies near the edge, else to
// the best point on the edge; an edge touching a border goes onto a border endpoint, so that the
// proxy's borders are made of the input's border vertices.
// A collapse is refused when it would change the topology (the link condition of Dey et al. 1999,
// no pinched border, no closed component below a tetrahedron) or fold or flatten a face, so the
// proxy has the input's components, boundary loops and genus. Deterministic: the same mesh and
// options give the same proxy, to the byte. O(n log n) in the input's size.
#pragma once

#include "mesh/surface_mesh.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace topomatch {

struct SimplifyOptions {
  // The budget: at most this many vertices, >= 4. A mesh already within it is returned unchanged.
  uint32_t target_vertices = 8000;
  // Optional stop before the budget: a collapse whose error (the root mean square distance of the
  // new vertex to the planes it stands for) exceeds max_error times the bounding-box diagonal is
  // not made. 0: no limit.
  double max_error = 0;
  // false places every collapse at one of the edge's endpoints, so that each proxy vertex stands
  // exactly at an original vertex (a subset of the input's positions), at some cost in accuracy.
  bool optimal_placement = true;
  // Called before the work starts and every 4096 candidate collapses taken from the queue; it may
  // throw to stop (what it throws comes out of simplify_mesh).
  std::function<void()> check;
};

struct SimplifyResult {
  SurfaceMesh mesh;  // the proxy: a valid manifold SurfaceMesh, faces in the input's orientation
  // Per proxy vertex: the original vertex it stands at or, when it has moved, the original vertex
  // nearest to it among those merged into it; for taking per-vertex data from the original.
  std::vector<uint32_t> original_vertex;
  // Per original vertex: the proxy vertex it was merged into.
  std::vector<uint32_t> proxy_vertex;
  uint32_t collapses = 0;  // edges collapsed (input vertices - proxy vertices)
  double max_error = 0;    // the largest accepted collapse error, in units of the bounding-box diagonal
};

// Simplifies until target_vertices remain, max_error is reached, or no collapse is left that keeps
// the topology and the faces' orientation (a mesh of many tiny components may end above the budget:
// a closed component keeps at least 4 vertices, an open one at least 3). Isolated vertices are kept
// and count toward the budget.
// Throws Error(kInvalidArgument) for target_vertices < 4 or a max_error that is negative or not
// finite, Error(kEmptyMesh) for a mesh without faces, Error(kNonFinite) for a NaN or infinite
// position, and whatever check throws.
SimplifyResult simplify_mesh(const SurfaceMesh& mesh, const SimplifyOptions& options = {});

}  // namespace topomatch
