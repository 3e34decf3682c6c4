#include "genusmap/uv/fixed_boundary_map.h"

#include <Eigen/Geometry>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "genusmap/geometry/cotan_laplacian.h"
#include "genusmap/solve/sparse_solver.h"

namespace genusmap {

namespace {

// A vertex whose negative cotangent weights exceed this share of its positive ones gets mean-value weights.
constexpr double kClampedShare = 0.25;

}  // namespace

std::vector<std::array<double, 2>> interior_weights(const Eigen::Ref<const RowMatrixX3d>& V,
                                                    const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                                                    InteriorWeights weights) {
  std::vector<std::array<double, 2>> w(static_cast<size_t>(graph.edge_count()), {0.0, 0.0});
  if (weights == InteriorWeights::uniform) {
    for (auto& x : w) x = {1.0, 1.0};
    return w;
  }
  if (weights == InteriorWeights::cotan) {
    const std::vector<double> c = cotan_edge_weights(V, F, graph);
    for (int e = 0; e < graph.edge_count(); ++e) w[e] = {c[e], c[e]};
    return w;
  }
  // Floater's mean-value weights: w_ij = (tan(a/2) + tan(b/2)) / |x_i - x_j| with a, b the angles at i of the two
  // triangles on edge ij. tan(t/2) = |u x v| / (|u||v| + u.v) stays finite for angles near 0; its denominator is
  // floored for angles near pi (a zero-area sliver), which keeps every weight positive.
  double mean_length = 0.0;
  for (double l : graph.edge_length) mean_length += l;
  mean_length /= std::max<size_t>(graph.edge_length.size(), 1);
  const double tiny = 1e-12 * mean_length * mean_length;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = F(f, k), j = F(f, (k + 1) % 3), l = F(f, (k + 2) % 3);
      const Eigen::Vector3d u = V.row(j) - V.row(i), v = V.row(l) - V.row(i);
      const double nu = std::max(u.norm(), 1e-300), nv = std::max(v.norm(), 1e-300);
      const double half_tan = u.cross(v).norm() / std::max(nu * nv + u.dot(v), tiny);
      // side k runs i -> j, side k+2 runs l -> i
      const int e_ij = graph.face_edges[f][k], e_li = graph.face_edges[f][(k + 2) % 3];
      w[e_ij][graph.edge_vertices[e_ij][0] == i ? 0 : 1] += half_tan / nu;
      w[e_li][graph.edge_vertices[e_li][0] == i ? 0 : 1] += half_tan / nv;
    }
  }
  double sum = 0.0;
  for (const auto& x : w) sum += x[0] + x[1];
  const double floor = 1e-12 * sum / std::max<size_t>(2 * w.size(), 1);
  for (auto& x : w) x = {std::max(x[0], floor), std::max(x[1], floor)};
  return w;
}

std::vector<std::array<double, 2>> positive_harmonic_weights(const Eigen::Ref<const RowMatrixX3d>& V,
                                                             const Eigen::Ref<const RowMatrixX3i>& F,
                                                             const SurfaceGraph& graph, bool& symmetric) {
  CotanOptions exact;
  exact.exact = true;
  const std::vector<double> cotan = cotan_edge_weights(V, F, graph, exact);
  const std::vector<double> clamped = cotan_edge_weights(V, F, graph);
  std::vector<double> positive(static_cast<size_t>(graph.vertex_count), 0.0), negative(positive.size(), 0.0);
  for (int e = 0; e < graph.edge_count(); ++e)
    for (int v : graph.edge_vertices[e]) (cotan[e] > 0.0 ? positive[v] : negative[v]) += std::abs(cotan[e]);
  std::vector<std::array<double, 2>> w(cotan.size());
  for (int e = 0; e < graph.edge_count(); ++e) w[e] = {clamped[e], clamped[e]};
  std::vector<char> mean_value(positive.size(), 0);
  for (size_t v = 0; v < positive.size(); ++v) mean_value[v] = negative[v] > kClampedShare * positive[v] ? 1 : 0;
  symmetric = std::find(mean_value.begin(), mean_value.end(), 1) == mean_value.end();
  if (symmetric) return w;
  const std::vector<std::array<double, 2>> mvc = interior_weights(V, F, graph, InteriorWeights::mean_value);
  for (int e = 0; e < graph.edge_count(); ++e)
    for (int side = 0; side < 2; ++side)
      if (mean_value[graph.edge_vertices[e][side]]) w[e][side] = mvc[e][side];
  return w;
}

RowMatrixX2d fixed_boundary_map(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                const SurfaceGraph& graph, const std::vector<int>& loop,
                                const Eigen::Ref<const RowMatrixX2d>& loop_uv, InteriorWeights weights) {
  return fixed_boundary_map(graph, loop, loop_uv, interior_weights(V, F, graph, weights),
                            weights != InteriorWeights::mean_value);
}

RowMatrixX2d fixed_boundary_map(const SurfaceGraph& graph, const std::vector<int>& loop,
                                const Eigen::Ref<const RowMatrixX2d>& loop_uv,
                                const std::vector<std::array<double, 2>>& w, bool symmetric) {
  const int n = graph.vertex_count;
  RowMatrixX2d uv = RowMatrixX2d::Zero(n, 2);
  std::vector<int> index(static_cast<size_t>(n), -1);  // interior unknown of each vertex; -1 on the boundary
  for (size_t i = 0; i < loop.size(); ++i) {
    index[loop[i]] = -2;
    uv.row(loop[i]) = loop_uv.row(static_cast<Eigen::Index>(i));
  }
  int unknowns = 0;
  for (int v = 0; v < n; ++v)
    if (index[v] == -1) index[v] = unknowns++;
  for (int v = 0; v < n; ++v)
    if (index[v] == -2) index[v] = -1;
  if (unknowns == 0) return uv;

  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(4 * w.size());
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(unknowns, 2);
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(unknowns);
  for (int e = 0; e < graph.edge_count(); ++e) {
    for (int side = 0; side < 2; ++side) {
      const int i = graph.edge_vertices[e][side], j = graph.edge_vertices[e][1 - side];
      const int row = index[i];
      if (row < 0) continue;
      const double wij = w[e][side];
      diagonal[row] += wij;
      if (index[j] >= 0)
        entries.emplace_back(row, index[j], -wij);
      else
        rhs.row(row) += wij * uv.row(j);
    }
  }
  for (int r = 0; r < unknowns; ++r) entries.emplace_back(r, r, diagonal[r]);
  Eigen::SparseMatrix<double> A(unknowns, unknowns);
  A.setFromTriplets(entries.begin(), entries.end());

  Eigen::MatrixXd x;
  if (!symmetric) {
    Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
    lu.compute(A);
    if (lu.info() != Eigen::Success)
      throw std::runtime_error("the fixed-boundary system is singular: some vertex is not connected to the boundary");
    x = lu.solve(rhs);
  } else {
    SparseSolver solver;  // symmetric weights: the interior block is symmetric positive definite
    solver.factor(A);
    x = solver.solve(rhs);
  }
  for (int v = 0; v < n; ++v)
    if (index[v] >= 0) uv.row(v) = x.row(index[v]);
  if (!uv.allFinite()) throw std::runtime_error("the fixed-boundary map produced non-finite coordinates");
  return uv;
}

}  // namespace genusmap
