// The low end of the Laplace-Beltrami spectrum of a triangle mesh: the smallest eigenpairs of the
// generalised problem L phi = lambda M phi, with the cotangent Laplacian L and the lumped mass M of
// laplacian.h. This is what the heat kernel (Sun, Ovsjanikov & Guibas 2009; the autodiffusion
// function of TreeSha, seed 004) and ShapeDNA (Reuter 2006) are built from.
//
// Solver: block Krylov iteration on the shift-inverted operator M^1/2 (L + s M)^-1 M^1/2 (one
// sparse LDLT factorisation, then a block of solves per step), with full reorthogonalisation and
// Rayleigh-Ritz on the whole basis and thick restarts when it is full, as ARPACK's shift-invert
// mode does with a single vector. A
// block of 8 vectors keeps eigenvalues of multiplicity up to 8 (a sphere's 3, 5, 7) from being
// missed, which a single-vector Lanczos run can do on a symmetric mesh. Small meshes are solved
// densely. Deterministic: the start block comes from a fixed seed.
#pragma once

#include "mesh/surface_mesh.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace topomatch {

struct LaplaceSpectrumOptions {
  uint32_t count = 60;       // eigenpairs wanted, smallest first (the constant mode included)
  double tolerance = 1e-6;   // residual of each Ritz pair of the shift-inverted operator, relative
  uint32_t max_basis = 0;    // Krylov basis size before a restart; 0: max(5 count, count + 200); >= count + 16
};

// Eigenvalues and M-orthonormal eigenvectors for the mesh scaled to unit area: the values are
// lambda * area (scale-invariant), and sum_v m_v phi_i(v) phi_j(v) = delta_ij with the masses
// m_v summing to 1. Several components give several zero eigenvalues; vertices in no triangle get
// phi = 0. Fewer than `count` pairs come back when the mesh has fewer vertices in triangles.
struct LaplaceSpectrum {
  std::vector<double> values;  // ascending, >= 0
  Eigen::MatrixXd vectors;     // n_vertices x values.size()
  std::vector<double> mass;    // m_v, sums to 1
  double area = 0;             // of the mesh as given
  uint32_t basis = 0;          // Krylov basis size used (0 for the dense path)
};

// Throws Error(kInvalidArgument) for count 0, tolerance not in (0, 1e-2] or max_basis not 0
// and below count + 16; Error(kEmptyMesh) for a mesh without faces or with zero area; Error(kInvalidMesh) for a
// non-finite position or when the shifted Laplacian cannot be factorised; Error(kInternal) when
// the pairs have not converged after 200 restarts (not seen: a basis of count + 16 converges
// in a few dozen). Degenerate triangles (laplacian.h's
// degenerate_triangle) are left out of L and M, so a vertex only in such triangles is one in no
// triangle.
LaplaceSpectrum laplace_spectrum(const SurfaceMesh& mesh, const LaplaceSpectrumOptions& options = {});

// Estimated peak bytes laplace_spectrum allocates for a mesh of n vertices (the basis dominates).
uint64_t laplace_spectrum_memory_estimate(uint64_t n, const LaplaceSpectrumOptions& options = {});

}  // namespace topomatch
