#include "genusmap/field/harmonic_field.h"

#include <stdexcept>

#include "genusmap/geometry/cotan_laplacian.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/solve/sparse_solver.h"

namespace genusmap {

Eigen::VectorXd harmonic_field(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                               const std::vector<int>& constrained, const std::vector<double>& values) {
  return harmonic_field(V, F, build_surface_graph(V, F), constrained, values);
}

Eigen::VectorXd harmonic_field(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                               const SurfaceGraph& graph, const std::vector<int>& constrained,
                               const std::vector<double>& values) {
  const int n = graph.vertex_count;
  if (constrained.empty() || constrained.size() != values.size())
    throw std::invalid_argument("harmonic_field needs one value per constrained vertex (and at least one)");
  const std::vector<double> w = cotan_edge_weights(V, F, graph);
  std::vector<int> slot(static_cast<size_t>(n), 0);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  for (size_t k = 0; k < constrained.size(); ++k) {
    slot[constrained[k]] = -1;
    f[constrained[k]] = values[k];
  }
  int free_count = 0;
  for (int v = 0; v < n; ++v) slot[v] = slot[v] < 0 ? -1 : free_count++;
  if (free_count == 0) return f;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(graph.edge_count()) * 2 + static_cast<size_t>(free_count));
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(free_count), rhs = Eigen::VectorXd::Zero(free_count);
  for (int e = 0; e < graph.edge_count(); ++e) {
    const auto [a, b] = graph.edge_vertices[e];
    const int sa = slot[a], sb = slot[b];
    if (sa >= 0) diagonal[sa] += w[e];
    if (sb >= 0) diagonal[sb] += w[e];
    if (sa >= 0 && sb >= 0) {
      entries.emplace_back(sa, sb, -w[e]);
      entries.emplace_back(sb, sa, -w[e]);
    } else if (sa >= 0) {
      rhs[sa] += w[e] * f[b];
    } else if (sb >= 0) {
      rhs[sb] += w[e] * f[a];
    }
  }
  for (int i = 0; i < free_count; ++i) entries.emplace_back(i, i, diagonal[i]);
  Eigen::SparseMatrix<double> A(free_count, free_count);
  A.setFromTriplets(entries.begin(), entries.end());
  SparseSolver solver;
  solver.factor(A);
  const Eigen::VectorXd x = solver.solve(rhs);
  for (int v = 0; v < n; ++v)
    if (slot[v] >= 0) f[v] = x[slot[v]];
  return f;
}

}  // namespace genusmap
