#include "support/meshes.h"
#include "geometry/laplacian.h"
#include "mesh/surface_mesh.h"
#include "synth/primitives.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace topomatch {
namespace {

using testing::make_mesh;

void expect_symmetric_with_zero_row_sums(const Eigen::SparseMatrix<double>& L) {
  const Eigen::SparseMatrix<double> Lt = L.transpose();
  EXPECT_NEAR((L - Lt).norm(), 0.0, 1e-12 * L.norm());
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(L.rows());
  EXPECT_LT((L * ones).cwiseAbs().maxCoeff(), 1e-12 * L.norm());
}

TEST(Laplacian, rows_sum_to_zero_and_matrix_is_symmetric_on_closed_and_open_meshes) {
  for (const TriangleSoup& s : {icosphere(3), open_cylinder(1.0, 2.0, 16, 6), torus(2.0, 0.7, 20, 10)}) {
    const SurfaceMesh m = make_mesh(s);
    const Eigen::SparseMatrix<double> L = cotangent_laplacian(m);
    EXPECT_EQ(L.rows(), m.n_vertices());
    expect_symmetric_with_zero_row_sums(L);
  }
}

TEST(Laplacian, is_positive_semidefinite_on_a_delaunay_sphere) {
  const SurfaceMesh m = make_mesh(icosphere(3));
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(m);
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd x(m.n_vertices());
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = n01(rng);
    EXPECT_GT(x.dot(L * x), 0.0);
  }
  for (uint32_t v = 0; v < m.n_vertices(); ++v) EXPECT_GT(L.coeff(v, v), 0.0);
}

TEST(Laplacian, dirichlet_energy_of_a_linear_function_equals_its_integral_on_a_flat_grid) {
  const SurfaceMesh m = make_mesh(grid_plane(3.0, 2.0, 9, 7));
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(m);
  const double a = 0.7, b = -1.3;
  Eigen::VectorXd x(m.n_vertices());
  for (uint32_t v = 0; v < m.n_vertices(); ++v) x[v] = a * m.position(Vertex(v)).x() + b * m.position(Vertex(v)).y() + 5.0;
  // x^T L x = integral |grad x|^2 = (a^2 + b^2) * area, exactly for piecewise-linear x.
  EXPECT_NEAR(x.dot(L * x), (a * a + b * b) * 6.0, 1e-10);
  // On interior vertices a linear function is harmonic (linear precision of the cotangent weights).
  const Eigen::VectorXd Lx = L * x;
  for (uint32_t v = 0; v < m.n_vertices(); ++v) {
    if (!m.is_boundary(Vertex(v))) {
      EXPECT_NEAR(Lx[v], 0.0, 1e-12);
    }
  }
}

TEST(Laplacian, lumped_mass_sums_to_the_surface_area) {
  const SurfaceMesh grid = make_mesh(grid_plane(3.0, 2.0, 6, 4));
  double total = 0.0;
  for (double w : lumped_mass(grid)) total += w;
  EXPECT_NEAR(total, 6.0, 1e-12);
  const SurfaceMesh sphere = make_mesh(icosphere(4, 2.0));
  const std::vector<double> mass = lumped_mass(sphere);
  total = 0.0;
  for (double w : mass) {
    EXPECT_GT(w, 0.0);
    total += w;
  }
  EXPECT_NEAR(total, 16.0 * 3.14159265358979, 0.01 * 16.0 * 3.14159265358979);
}

TEST(Laplacian, mean_edge_length_of_a_grid_matches_its_edge_census) {
  const uint32_t nx = 4, ny = 3;
  const double w = 2.0, h = 1.5;
  const SurfaceMesh m = make_mesh(grid_plane(w, h, nx, ny));
  const double dx = w / nx, dy = h / ny;
  const double sum = nx * (ny + 1) * dx + (nx + 1) * ny * dy + nx * ny * std::hypot(dx, dy);
  const double count = nx * (ny + 1) + (nx + 1) * ny + nx * ny;
  EXPECT_NEAR(mean_edge_length(m), sum / count, 1e-12);
  EXPECT_EQ(mean_edge_length(SurfaceMesh()), 0.0);
}

TEST(Laplacian, cotangent_stays_finite_for_degenerate_corners) {
  EXPECT_NEAR(cotangent(Vec3(1, 0, 0), Vec3(0, 1, 0)), 0.0, 1e-15);
  EXPECT_NEAR(cotangent(Vec3(1, 0, 0), Vec3(1, 1, 0)), 1.0, 1e-15);
  EXPECT_TRUE(std::isfinite(cotangent(Vec3(1, 0, 0), Vec3(2, 0, 0))));
  EXPECT_TRUE(std::isfinite(cotangent(Vec3(0, 0, 0), Vec3(1, 0, 0))));
  EXPECT_LT(cotangent(Vec3(1, 0, 0), Vec3(-1, 1e-20, 0)), 0.0);
}

}  // namespace
}  // namespace topomatch
