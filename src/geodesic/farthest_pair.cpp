#include "geodesic/farthest_pair.h"

#include "core/error.h"

namespace topomatch {

FarthestPair farthest_pair(DijkstraSolver& solver, Vertex start, const DijkstraOptions& restrict,
                           const FarthestPairOptions& options) {
  if (start.idx >= solver.n_vertices()) fail(ErrorCode::kInvalidArgument, "farthest_pair: start out of range");
  FarthestPair best;
  best.a = best.b = start;
  best.path = {start};
  Vertex from = start;
  const uint32_t sweeps = options.max_sweeps < 1 ? 1 : options.max_sweeps;
  for (uint32_t s = 0; s < sweeps; ++s) {
    solver.run(from, restrict);
    const Vertex far(solver.settled().back());  // settled in non-decreasing distance
    const double d = solver.distance(far);
    if (s > 0 && !(d > best.distance)) break;
    best.a = from;
    best.b = far;
    best.distance = d;
    best.path = solver.path_to(far);
    from = far;
  }
  return best;
}

FarthestPair farthest_pair(const SurfaceMesh& mesh, Vertex start, const FarthestPairOptions& options) {
  DijkstraSolver solver(mesh);
  return farthest_pair(solver, start, {}, options);
}

std::vector<FarthestPair> farthest_pairs(const SurfaceMesh& mesh, const FarthestPairOptions& options) {
  const VertexComponents comp = vertex_components(mesh);
  std::vector<FarthestPair> pairs;
  pairs.reserve(comp.count);
  DijkstraSolver solver(mesh);
  uint32_t next = 0;
  for (uint32_t v = 0; v < mesh.n_vertices(); ++v)
    if (comp.label[v] == next) {  // lowest vertex of component `next` (labels follow seed order)
      pairs.push_back(farthest_pair(solver, Vertex(v), {}, options));
      ++next;
    }
  return pairs;
}

}  // namespace topomatch
