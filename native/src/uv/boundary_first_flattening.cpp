#include "genusmap/uv/boundary_first_flattening.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <cmath>
#include <stdexcept>

#include "genusmap/solve/sparse_solver.h"

namespace genusmap {

RowMatrixX2d boundary_first_flattening(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                       const SurfaceGraph& graph, const std::vector<int>& loop) {
  const int n = graph.vertex_count;
  const int k = static_cast<int>(loop.size());
  if (k < 3) throw std::invalid_argument("boundary first flattening needs a boundary loop of at least 3 vertices");
  // Exact cotangent weights (the conformal structure; clamping would change it) and corner angles.
  std::vector<double> w(static_cast<size_t>(graph.edge_count()), 0.0);
  Eigen::VectorXd angle_sum = Eigen::VectorXd::Zero(n);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p[3] = {V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))};
    const double twice_area = std::max((p[1] - p[0]).cross(p[2] - p[0]).norm(), 1e-300);
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d a = p[(c + 1) % 3] - p[c], b = p[(c + 2) % 3] - p[c];
      w[graph.face_edges[f][(c + 1) % 3]] += 0.5 * a.dot(b) / twice_area;
      angle_sum[F(f, c)] += std::atan2(a.cross(b).norm(), a.dot(b));
    }
  }
  std::vector<int> index(static_cast<size_t>(n), 0);  // interior unknown, or -1 on the boundary
  for (int v : loop) index[v] = -1;
  int interior = 0;
  for (int v = 0; v < n; ++v)
    if (index[v] >= 0) index[v] = interior++;
  std::vector<int> position_on_loop(static_cast<size_t>(n), -1);
  for (int i = 0; i < k; ++i) position_on_loop[loop[i]] = i;

  // A_II (interior block of the cotangent Laplacian) and A_IB as triplets.
  std::vector<Eigen::Triplet<double>> aii, aib;
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(n);
  for (int e = 0; e < graph.edge_count(); ++e) {
    const auto [a, b] = graph.edge_vertices[e];
    diagonal[a] += w[e];
    diagonal[b] += w[e];
    for (int side = 0; side < 2; ++side) {
      const int i = side ? b : a, j = side ? a : b;
      if (index[i] < 0) continue;
      if (index[j] >= 0)
        aii.emplace_back(index[i], index[j], -w[e]);
      else
        aib.emplace_back(index[i], position_on_loop[j], -w[e]);
    }
  }
  for (int v = 0; v < n; ++v)
    if (index[v] >= 0) aii.emplace_back(index[v], index[v], diagonal[v]);
  Eigen::SparseMatrix<double> Aii(interior, interior), Aib(interior, k);
  Aii.setFromTriplets(aii.begin(), aii.end());
  Aib.setFromTriplets(aib.begin(), aib.end());
  SparseSolver solver;
  if (interior > 0) solver.factor(Aii);

  // Scale factor inside: A_II u_I = -K_I (u_B = 0).
  Eigen::VectorXd u_interior = Eigen::VectorXd::Zero(interior);
  if (interior > 0) {
    Eigen::VectorXd K(interior);
    for (int v = 0; v < n; ++v)
      if (index[v] >= 0) K[index[v]] = 2.0 * M_PI - angle_sum[v];
    u_interior = solver.solve(-K).col(0);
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
    for (int v = 0; v < n; ++v)
      if (index[v] >= 0) uv.row(v) = x.row(index[v]);
  }
  if (!uv.allFinite()) throw std::runtime_error("boundary first flattening produced non-finite coordinates");
  return uv;
}

}  // namespace genusmap
