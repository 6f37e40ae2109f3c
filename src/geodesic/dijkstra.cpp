#include "geodesic/dijkstra.h"

#include "core/error.h"

#include <algorithm>
#include <functional>
#include <string>

namespace topomatch {

DijkstraSolver::DijkstraSolver(const SurfaceMesh& mesh) {
  const uint32_t n = mesh.n_vertices();
  const auto& off = mesh.adjacency_offsets();
  const auto& tgt = mesh.adjacency_targets();
  if (n > 0 && off.size() != static_cast<size_t>(n) + 1)
    fail(ErrorCode::kInvalidMesh, "dijkstra: mesh has no vertex adjacency");
  offsets_ = off;
  arcs_.resize(tgt.size());
  for (uint32_t v = 0; v < n; ++v)
    for (uint32_t k = off[v]; k < off[v + 1]; ++k)
      arcs_[k] = {tgt[k], (mesh.position(Vertex(tgt[k])) - mesh.position(Vertex(v))).norm()};
  distance_.assign(n, kInfiniteDistance);
  predecessor_.assign(n, kInvalidIndex);
  settled_.reserve(n);
  touched_.reserve(n);
}

void DijkstraSolver::run(Vertex source, const DijkstraOptions& options) {
  run(std::vector<Vertex>{source}, options);
}

void DijkstraSolver::run(const std::vector<Vertex>& sources, const DijkstraOptions& options) {
  const uint32_t n = n_vertices();
  for (Vertex s : sources)
    if (s.idx >= n) fail(ErrorCode::kInvalidArgument, "dijkstra: source " + std::to_string(s.idx) + " out of range");
  for (uint32_t v : touched_) {
    distance_[v] = kInfiniteDistance;
    predecessor_[v] = kInvalidIndex;
  }
  touched_.clear();
  settled_.clear();
  heap_.clear();
  const uint8_t* region = options.region;
  const double limit = options.max_distance;
  // A 4-ary min-heap with lazy deletion: half the depth of a binary heap, and the four children
  // of a node share a cache line (entries are 16 bytes).
  auto push = [this](double key, uint32_t v) {
    heap_.emplace_back(key, v);
    size_t i = heap_.size() - 1;
    const std::pair<double, uint32_t> x = heap_[i];
    while (i > 0) {
      const size_t parent = (i - 1) / 4;
      if (!(x < heap_[parent])) break;
      heap_[i] = heap_[parent];
      i = parent;
    }
    heap_[i] = x;
  };
  auto pop = [this]() {
    const std::pair<double, uint32_t> top = heap_.front();
    const std::pair<double, uint32_t> x = heap_.back();
    heap_.pop_back();
    const size_t n = heap_.size();
    if (n == 0) return top;
    size_t i = 0;
    for (;;) {
      const size_t first = 4 * i + 1;
      if (first >= n) break;
      size_t best = first;
      const size_t last = std::min(first + 4, n);
      for (size_t c = first + 1; c < last; ++c)
        if (heap_[c] < heap_[best]) best = c;
      if (!(heap_[best] < x)) break;
      heap_[i] = heap_[best];
      i = best;
    }
    heap_[i] = x;
    return top;
  };

  for (Vertex s : sources) {
    if (distance_[s.idx] == 0.0) continue;  // repeated source
    distance_[s.idx] = 0.0;
    touched_.push_back(s.idx);
    push(0.0, s.idx);
  }
  while (!heap_.empty()) {
    const auto [d, v] = pop();
    if (d > distance_[v]) continue;  // stale entry (lazy decrease-key)
    settled_.push_back(v);
    for (uint32_t k = offsets_[v], end = offsets_[v + 1]; k < end; ++k) {
      const Arc& a = arcs_[k];
      const double nd = d + a.length;
      if (nd >= distance_[a.to] || nd > limit) continue;
      if (region && !region[a.to]) continue;
      if (distance_[a.to] == kInfiniteDistance) touched_.push_back(a.to);
      distance_[a.to] = nd;
      predecessor_[a.to] = v;
      push(nd, a.to);
    }
  }
}

std::vector<Vertex> DijkstraSolver::path_to(Vertex v) const {
  std::vector<Vertex> path;
  if (v.idx >= n_vertices() || distance_[v.idx] == kInfiniteDistance) return path;
  // A predecessor chain strictly decreases in distance, so it ends at a source within n steps.
  for (uint32_t u = v.idx; u != kInvalidIndex && path.size() <= n_vertices(); u = predecessor_[u])
    path.push_back(Vertex(u));
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<double> dijkstra_distances(const SurfaceMesh& mesh, const std::vector<Vertex>& sources,
                                       const DijkstraOptions& options) {
  DijkstraSolver solver(mesh);
  solver.run(sources, options);
  return solver.distances();
}

}  // namespace topomatch
