// Geodesic distance by the heat method (Crane, Weischedel, Wardetzky 2013): diffuse heat from the
// sources for a short time t, normalise its negated gradient to a unit field X, and recover the
// distance phi from the Poisson equation  L phi = -div X. Both systems are factorised once per
// mesh (SimplicialLDLT), so each further field costs a few triangular solves.
#pragma once

#include "geodesic/dijkstra.h"
#include "mesh/surface_mesh.h"

#include <Eigen/SparseCholesky>

#include <cstdint>
#include <memory>
#include <vector>

namespace topomatch {

enum class HeatBoundary {
  kNeumann,    // zero flux: distances bend along the border
  kDirichlet,  // zero heat on the border: distances bulge away from it
  kAverage,    // mean of the two heat solutions, Crane 2013 Sec. 3.2.1 (the best of the three)
};

struct HeatMethodOptions {
  // t = time_factor * h^2, h the mean edge length (Crane Sec. 3.2.4 suggests 1). The heat decays
  // like exp(-d / sqrt(t)); with t = h^2 it falls below the solve's roundoff a few dozen edges
  // from the source on irregular (non-Delaunay) meshes and the distance collapses there (seen on
  // TOSCA meshes). 8 h^2 mostly avoids that and costs ~0.1-0.5% accuracy on regular meshes.
  // Known failure: on a few TOSCA vertices (cat0 v4990) the field collapses for every t; an
  // intrinsic Delaunay Laplacian (Sharp & Crane 2020) is the principled fix, not done yet.
  double time_factor = 8.0;
  HeatBoundary boundary = HeatBoundary::kAverage;
};

// Precomputed factorisations and scratch space for one mesh. Independent of the mesh object
// after construction. compute() is not thread-safe (scratch buffers); use one solver per thread.
class HeatMethodSolver {
 public:
  // Throws Error(kInvalidMesh) if a factorisation fails (degenerate geometry).
  explicit HeatMethodSolver(const SurfaceMesh& mesh, const HeatMethodOptions& options = {});

  // Distance from the nearest source; +inf on components without a source. The sources read
  // 0 and no value is negative. Throws Error(kInvalidArgument) for an out-of-range or no source.
  void compute(const std::vector<Vertex>& sources, std::vector<double>& distance);
  std::vector<double> compute(const std::vector<Vertex>& sources);

  uint32_t n_vertices() const { return n_; }
  double time() const { return t_; }

 private:
  using Factor = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>;
  uint32_t n_ = 0;
  double t_ = 0.0;
  double source_level(uint32_t s) const;

  std::vector<std::array<uint32_t, 3>> triangles_;
  std::vector<Vec3> positions_;
  std::vector<uint32_t> adjacency_offsets_, adjacency_targets_;
  std::vector<Vec3> face_weights_;  // 3 per face: N x e_i / 2 (area times the gradient of hat i)
  std::vector<double> mass_;
  VertexComponents components_;
  std::vector<double> component_mass_;
  std::vector<uint32_t> pinned_;  // one vertex per component fixes the Poisson constant
  std::vector<uint8_t> on_boundary_;
  bool has_boundary_ = false;
  HeatBoundary boundary_ = HeatBoundary::kAverage;
  std::unique_ptr<Factor> heat_neumann_, heat_dirichlet_, poisson_;
  // Scratch.
  Eigen::VectorXd rhs_, u_, u_dirichlet_, div_, phi_;
  std::vector<double> source_sum_;
  std::vector<uint32_t> source_count_;
};

std::vector<double> heat_method_distances(const SurfaceMesh& mesh, const std::vector<Vertex>& sources,
                                          const HeatMethodOptions& options = {});

}  // namespace topomatch
