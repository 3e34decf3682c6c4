#include "genusmap/uv/conformal_map.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "genusmap/solve/sparse_solver.h"

namespace genusmap {

RowMatrixX2d conformal_map(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                           const SurfaceGraph& graph, const std::vector<int>& loop) {
  const int n = graph.vertex_count;
  if (loop.size() < 3) throw std::invalid_argument("the conformal map needs a boundary loop of at least 3 vertices");
  // B: the boundary's lumped length per loop vertex, for both coordinates (the constraint x^T B x = 1).
  Eigen::VectorXd b = Eigen::VectorXd::Zero(2 * n);
  double perimeter = 0.0;
  for (size_t s = 0; s < loop.size(); ++s) {
    const int i = loop[s], j = loop[(s + 1) % loop.size()];
    const double l = (V.row(i) - V.row(j)).norm();
    perimeter += l;
    for (int c = 0; c < 2; ++c) {
      b[2 * i + c] += 0.5 * l;
      b[2 * j + c] += 0.5 * l;
    }
  }
  if (!(perimeter > 0.0)) throw std::invalid_argument("the boundary loop has zero length");

  // Unknown x = (u_0, v_0, u_1, v_1, ...); E = x^T Q x with Q = 1/2 (L (x) I2) - M, M the symmetric form of the
  // boundary area 1/2 sum_{i->j} (u_i v_j - u_j v_i).
  // Exact cotangent weights: E_C is a sum of per-triangle conformal energies, each >= 0, so Q stays positive
  // semi-definite with obtuse (negative) weights. Clamping them, as the harmonic fields do, would change the energy.
  std::vector<double> w(static_cast<size_t>(graph.edge_count()), 0.0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p[3] = {V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))};
    const double twice_area = std::max((p[1] - p[0]).cross(p[2] - p[0]).norm(), 1e-300);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
      w[graph.face_edges[f][(k + 1) % 3]] += 0.5 * a.dot(b) / twice_area;
    }
  }
  std::vector<Eigen::Triplet<double>> q;
  q.reserve(8 * w.size() + 2 * static_cast<size_t>(n) + 4 * loop.size());
  std::vector<double> diagonal(static_cast<size_t>(n), 0.0);
  for (int e = 0; e < graph.edge_count(); ++e) {
    const auto [a, b] = graph.edge_vertices[e];
    const double h = 0.5 * w[e];
    for (int c = 0; c < 2; ++c) {
      q.emplace_back(2 * a + c, 2 * b + c, -h);
      q.emplace_back(2 * b + c, 2 * a + c, -h);
    }
    diagonal[a] += h;
    diagonal[b] += h;
  }
  for (int v = 0; v < n; ++v)
    for (int c = 0; c < 2; ++c) q.emplace_back(2 * v + c, 2 * v + c, diagonal[v]);
  const size_t k = loop.size();
  for (size_t s = 0; s < k; ++s) {
    const int i = loop[s], j = loop[(s + 1) % k];
    // -1/2 (u_i v_j - u_j v_i) as a symmetric form: entries of 1/4
    q.emplace_back(2 * i, 2 * j + 1, -0.25);
    q.emplace_back(2 * j + 1, 2 * i, -0.25);
    q.emplace_back(2 * j, 2 * i + 1, 0.25);
    q.emplace_back(2 * i + 1, 2 * j, 0.25);
  }
  Eigen::SparseMatrix<double> Q(2 * n, 2 * n);
  Q.setFromTriplets(q.begin(), q.end());

  // Q is positive semi-definite with the translations as its null space; a shift of 1e-10 of its mean diagonal
  // makes it definite without moving the eigenvector.
  double trace = 0.0;
  for (int i = 0; i < 2 * n; ++i) trace += Q.coeff(i, i);
  Eigen::SparseMatrix<double> shifted = Q;
  for (int i = 0; i < 2 * n; ++i) shifted.coeffRef(i, i) += 1e-10 * trace / (2.0 * n);
  SparseSolver solver;
  solver.factor(shifted);

  // Inverse iteration from the projection onto the surface's best-fitting plane: each step solves once, removes the
  // translations (B-orthogonally) and normalises; it stops when the Rayleigh quotient settles.
  auto normalise = [&](Eigen::VectorXd& x) {
    for (int c = 0; c < 2; ++c) {
      double moment = 0.0, mass = 0.0;
      for (int v = 0; v < n; ++v) moment += b[2 * v + c] * x[2 * v + c], mass += b[2 * v + c];
      for (int v = 0; v < n; ++v) x[2 * v + c] -= moment / mass;
    }
    const double norm = std::sqrt(x.dot(b.cwiseProduct(x)));
    if (!(norm > 0.0) || !std::isfinite(norm)) throw std::runtime_error("the conformal map's iteration collapsed");
    x /= norm;
  };
  Eigen::VectorXd x(2 * n);
  {
    const Eigen::RowVector3d mean = V.colwise().mean();
    const Eigen::MatrixXd centred = V.rowwise() - mean;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(centred.transpose() * centred);
    const Eigen::Vector3d e0 = axes.eigenvectors().col(2), e1 = axes.eigenvectors().col(1);
    for (int v = 0; v < n; ++v) {
      x[2 * v] = centred.row(v).dot(e0);
      x[2 * v + 1] = centred.row(v).dot(e1);
    }
  }
  normalise(x);
  constexpr int kMaxIterations = 100;
  constexpr double kTolerance = 1e-6;  // relative change of the eigenvalue; the map no longer changes visibly
  double lambda = x.dot(Q * x);
  for (int it = 0; it < kMaxIterations; ++it) {
    Eigen::VectorXd y = solver.solve(Eigen::MatrixXd(b.cwiseProduct(x))).col(0);
    normalise(y);
    const double next = y.dot(Q * y);
    x = std::move(y);
    const bool settled = std::abs(next - lambda) <= kTolerance * std::abs(next);
    lambda = next;
    if (settled) break;
  }
  RowMatrixX2d uv(n, 2);
  for (int v = 0; v < n; ++v) uv.row(v) << x[2 * v], x[2 * v + 1];
  // Scale: the boundary as long as in 3D.
  double length = 0.0;
  for (size_t s = 0; s < loop.size(); ++s) length += (uv.row(loop[(s + 1) % loop.size()]) - uv.row(loop[s])).norm();
  if (length > 0.0) uv *= perimeter / length;
  if (!uv.allFinite()) throw std::runtime_error("the conformal map produced non-finite coordinates");
  return uv;
}

}  // namespace genusmap
