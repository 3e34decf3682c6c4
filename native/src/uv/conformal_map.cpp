#include "genusmap/uv/conformal_map.h"

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <algorithm>
#include <stdexcept>

#include "genusmap/solve/sparse_solver.h"

namespace genusmap {

RowMatrixX2d conformal_map(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                           const SurfaceGraph& graph, const std::vector<int>& loop) {
  const int n = graph.vertex_count;
  if (loop.size() < 3) throw std::invalid_argument("the conformal map needs a boundary loop of at least 3 vertices");
  // Pins: the loop vertex farthest from loop[0], then the loop vertex farthest from that one.
  auto farthest = [&](int from) {
    int best = loop[0];
    double best_d = -1.0;
    for (int v : loop) {
      const double d = (V.row(v) - V.row(from)).squaredNorm();
      if (d > best_d) best_d = d, best = v;
    }
    return best;
  };
  const int pin_a = farthest(loop[0]);
  const int pin_b = farthest(pin_a);
  const double distance = (V.row(pin_a) - V.row(pin_b)).norm();
  if (pin_a == pin_b || !(distance > 0.0)) throw std::invalid_argument("the boundary loop has no two distinct points");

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

  // Pinned unknowns: pin_a at (0, 0), pin_b at (distance, 0).
  Eigen::VectorXd pinned_value = Eigen::VectorXd::Zero(2 * n);
  std::vector<int> index(static_cast<size_t>(2 * n), 0);
  const int pins[4] = {2 * pin_a, 2 * pin_a + 1, 2 * pin_b, 2 * pin_b + 1};
  for (int p : pins) index[p] = -1;
  pinned_value[2 * pin_b] = distance;
  int unknowns = 0;
  for (int i = 0; i < 2 * n; ++i)
    if (index[i] >= 0) index[i] = unknowns++;
  std::vector<Eigen::Triplet<double>> a;
  a.reserve(q.size());
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(unknowns);
  for (int col = 0; col < Q.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(Q, col); it; ++it) {
      const int r = index[it.row()], c = index[it.col()];
      if (r < 0) continue;
      if (c >= 0)
        a.emplace_back(r, c, it.value());
      else
        rhs[r] -= it.value() * pinned_value[it.col()];
    }
  Eigen::SparseMatrix<double> A(unknowns, unknowns);
  A.setFromTriplets(a.begin(), a.end());
  SparseSolver solver;
  solver.factor(A);
  const Eigen::VectorXd x = solver.solve(rhs);
  RowMatrixX2d uv(n, 2);
  for (int v = 0; v < n; ++v)
    for (int c = 0; c < 2; ++c) {
      const int i = 2 * v + c;
      uv(v, c) = index[i] >= 0 ? x[index[i]] : pinned_value[i];
    }
  if (!uv.allFinite()) throw std::runtime_error("the conformal map produced non-finite coordinates");
  return uv;
}

}  // namespace genusmap
