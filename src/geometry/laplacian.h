// Cotangent Laplace-Beltrami operator and lumped mass of a triangle mesh (Pinkall-Polthier /
// Meyer et al.). Boundary edges simply carry the one cotangent of their single face, which is
// the natural (Neumann) boundary condition.
#pragma once

#include "mesh/surface_mesh.h"

#include <Eigen/SparseCore>

#include <vector>

namespace topomatch {

// Positive semi-definite cotangent matrix: L_ij = -(cot a_ij + cot b_ij) / 2 for an edge ij,
// L_ii = -sum_j L_ij, so rows sum to zero and x^T L x = integral of |grad x|^2 for the
// piecewise-linear x. Isolated vertices get an empty row.
// skip_degenerate leaves out the triangles degenerate_triangle() names: their bounded +-1e6
// cotangents would otherwise dominate the operator (the spectrum needs that; repair_mesh has
// already removed zero-area faces from meshes that went through it).
Eigen::SparseMatrix<double> cotangent_laplacian(const SurfaceMesh& mesh, bool skip_degenerate = false);

// Lumped (barycentric) mass: one third of the area of every incident triangle (with
// skip_degenerate, of every incident triangle the Laplacian keeps).
std::vector<double> lumped_mass(const SurfaceMesh& mesh, bool skip_degenerate = false);

// A triangle whose doubled area is at most 1e-12 of its longest edge squared: where cotangent()
// bounds a corner's cotangent instead of computing it.
bool degenerate_triangle(const Vec3& a, const Vec3& b, const Vec3& c);

// Mean length of the mesh's edges; 0 for a mesh without edges.
double mean_edge_length(const SurfaceMesh& mesh);

// cot of the angle between u and v, finite even for degenerate triangles.
double cotangent(const Vec3& u, const Vec3& v);

}  // namespace topomatch
