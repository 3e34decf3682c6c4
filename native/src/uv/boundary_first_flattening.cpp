#include "genusmap/uv/boundary_first_flattening.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <cmath>
#include <stdexcept>

#include "disk_laplacian.h"
#include "genusmap/solve/sparse_solver.h"

namespace genusmap {

RowMatrixX2d boundary_first_flattening(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                       const SurfaceGraph& graph, const std::vector<int>& loop, double clamp) {
  const int n = graph.vertex_count;
  const int k = static_cast<int>(loop.size());
  if (k < 3) throw std::invalid_argument("boundary first flattening needs a boundary loop of at least 3 vertices");
  // Exact cotangent weights (the conformal structure; clamping would change it) and corner angles.
  const uv_internal::DiskLaplacian d = uv_internal::disk_laplacian(V, F, graph, loop, clamp);
  const int interior = d.interior();
  const Eigen::VectorXd& angle_sum = d.angle_sum;
  const Eigen::SparseMatrix<double>& Aii = d.Aii;
  const Eigen::SparseMatrix<double>& Aib = d.Aib;
  SparseSolver solver;
  if (interior > 0) solver.factor(Aii);

  // Scale factor inside: A_II u_I = -K_I (u_B = 0).
  Eigen::VectorXd u_interior = Eigen::VectorXd::Zero(interior);
  if (interior > 0) {
    u_interior = solver.solve(-d.interior_curvature()).col(0);
  }
  // New turning angles k~ = k - h with h = -(A u)_B; (A u)_B = A_BI u_I = A_IB^T u_I.
  const Eigen::VectorXd Au_boundary = interior > 0 ? Eigen::VectorXd(Aib.transpose() * u_interior)
                                                   : Eigen::VectorXd::Zero(k);
  Eigen::VectorXd turning(k);
  for (int i = 0; i < k; ++i) turning[i] = (M_PI - angle_sum[loop[i]]) + Au_boundary[i];
  // Boundary curve: edge i runs loop[i] -> loop[i+1] with direction angle phi_i = sum_{j <= i} turning_j... measured
  // from edge 0; lengths as in 3D (u = 0 on the boundary), then the least change (in the 1/l-weighted norm) that
  // closes the polygon.
  Eigen::VectorXd length(k);
  Eigen::Matrix2Xd T(2, k);
  double phi = 0.0;
  for (int i = 0; i < k; ++i) {
    if (i > 0) phi += turning[i];
    length[i] = (V.row(loop[(i + 1) % k]) - V.row(loop[i])).norm();
    T(0, i) = std::cos(phi);
    T(1, i) = std::sin(phi);
  }
  const Eigen::Matrix2d G = T * length.asDiagonal() * T.transpose();
  const Eigen::Vector2d gap = T * length;
  const Eigen::Vector2d lambda = G.ldlt().solve(gap);
  Eigen::VectorXd closed = length - length.asDiagonal() * (T.transpose() * lambda);
  for (int i = 0; i < k; ++i) closed[i] = std::max(closed[i], 1e-3 * length[i]);
  Eigen::MatrixX2d boundary(k, 2);
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  for (int i = 0; i < k; ++i) {
    boundary.row(i) = point.transpose();
    point += closed[i] * T.col(i);
  }
  // Harmonic extension inside: A_II x_I = -A_IB x_B.
  RowMatrixX2d uv(n, 2);
  for (int i = 0; i < k; ++i) uv.row(loop[i]) = boundary.row(i);
  if (interior > 0) {
    const Eigen::MatrixXd rhs = -(Aib * boundary);
    const Eigen::MatrixXd x = solver.solve(rhs);
    for (int i = 0; i < interior; ++i) uv.row(d.interior_vertex[i]) = x.row(i);
  }
  if (!uv.allFinite()) throw std::runtime_error("boundary first flattening produced non-finite coordinates");
  return uv;
}

}  // namespace genusmap
