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
                               const std::vector<double>& values, std::vector<int>* elimination_rank) {
  const int n = graph.vertex_count;
  if (constrained.empty() || constrained.size() != values.size())
    throw std::invalid_argument("harmonic_field needs one value per constrained vertex (and at least one)");
  // Dirichlet conditions at the constrained vertices: A_ff f_f = -A_fx values. (A free vertex's right-hand side sums
  // its constrained neighbours in the order they are listed; only with three or more such neighbours can rounding
  // differ from a sum in vertex order.)
  const DirichletLaplacian d = dirichlet_laplacian(graph, cotan_edge_weights(V, F, graph), constrained);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  for (size_t k = 0; k < constrained.size(); ++k) f[constrained[k]] = values[k];
  if (elimination_rank) elimination_rank->clear();
  if (d.free_count() == 0) return f;
  Eigen::VectorXd g(static_cast<Eigen::Index>(values.size()));
  for (size_t k = 0; k < values.size(); ++k) g[static_cast<Eigen::Index>(k)] = values[k];
  SparseSolver solver;
  solver.factor(d.Aff);
  const Eigen::VectorXd x = solver.solve(-(d.Afx * g));
  if (elimination_rank) {
    const std::vector<int> order = solver.ordering();  // order[step]: the free unknown eliminated then
    if (order.size() == static_cast<size_t>(d.free_count())) {
      elimination_rank->assign(static_cast<size_t>(n), -1);
      for (size_t step = 0; step < order.size(); ++step)
        (*elimination_rank)[d.free_vertex[order[step]]] = static_cast<int>(step);
      int last = d.free_count();  // the constrained vertices after every free one: a system that has them as
      for (int v : constrained)   // unknowns eliminates them last (a handful of rows: little fill)
        if ((*elimination_rank)[v] < 0) (*elimination_rank)[v] = last++;
    }
  }
  for (int i = 0; i < d.free_count(); ++i) f[d.free_vertex[i]] = x[i];
  return f;
}

}  // namespace genusmap
