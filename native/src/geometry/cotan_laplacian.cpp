#include "genusmap/geometry/cotan_laplacian.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/compressed_columns.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

Eigen::SparseMatrix<double> cotan_laplacian(const Eigen::Ref<const RowMatrixX3d>& V,
                                            const Eigen::Ref<const RowMatrixX3i>& F, const CotanOptions& options) {
  const SurfaceGraph graph = build_surface_graph(V, F);
  const std::vector<double> w = cotan_edge_weights(V, F, graph, options);
  const Eigen::Index n = V.rows();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(2 * w.size() + static_cast<size_t>(n));
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(n);
  for (int e = 0; e < graph.edge_count(); ++e) {
    const auto [a, b] = graph.edge_vertices[e];
    entries.emplace_back(a, b, -w[e]);
    entries.emplace_back(b, a, -w[e]);
    diagonal[a] += w[e];
    diagonal[b] += w[e];
  }
  for (Eigen::Index i = 0; i < n; ++i) entries.emplace_back(i, i, diagonal[i]);
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(entries.begin(), entries.end());
  return L;
}

std::vector<double> cotan_edge_weights(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                       const SurfaceGraph& graph, const CotanOptions& options,
                                       Eigen::VectorXd* angle_sum) {
  std::vector<double> w(static_cast<size_t>(graph.edge_count()), 0.0);
  if (angle_sum) *angle_sum = Eigen::VectorXd::Zero(graph.vertex_count);
  // Twice the area is |a x b| at every corner; floored (clamped weights) so that zero-area faces give finite weights.
  double min_twice_area = 1e-300;
  if (!options.exact) {
    double total_area = 0.0;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Eigen::Vector3d p0 = V.row(F(f, 0)), p1 = V.row(F(f, 1)), p2 = V.row(F(f, 2));
      total_area += 0.5 * (p1 - p0).cross(p2 - p0).norm();
    }
    min_twice_area = 2e-12 * std::max(total_area / std::max<Eigen::Index>(F.rows(), 1), 1e-300);
  }
  double sum_abs = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p[3] = {V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))};
    const double twice_area = std::max((p[1] - p[0]).cross(p[2] - p[0]).norm(), min_twice_area);
    for (int k = 0; k < 3; ++k) {
      // the corner k is opposite side k+1 (corner k+1 -> corner k+2)
      const Eigen::Vector3d a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
      const double dot = a.dot(b);
      const double half = 0.5 * dot / twice_area;
      w[graph.face_edges[f][(k + 1) % 3]] += half;
      sum_abs += std::abs(half);
      if (angle_sum) (*angle_sum)[F(f, k)] += std::atan2(twice_area, dot);
    }
  }
  if (options.exact) return w;
  const double floor = options.min_weight * sum_abs / std::max<Eigen::Index>(3 * F.rows(), 1);
  for (double& x : w) x = std::max(x, floor);
  return w;
}

DirichletLaplacian dirichlet_laplacian(const SurfaceGraph& graph, const std::vector<double>& weight,
                                       const std::vector<int>& fixed) {
  const int n = graph.vertex_count;
  if (weight.size() != static_cast<size_t>(graph.edge_count()))
    throw std::invalid_argument("dirichlet_laplacian needs one weight per edge");
  DirichletLaplacian d;
  d.index.assign(static_cast<size_t>(n), 0);
  d.fixed_position.assign(static_cast<size_t>(n), -1);
  for (size_t i = 0; i < fixed.size(); ++i) {
    if (fixed[i] < 0 || fixed[i] >= n)
      throw std::invalid_argument("fixed vertex " + std::to_string(fixed[i]) + " is not a vertex of the graph (" +
                                  std::to_string(n) + " vertices)");
    d.index[fixed[i]] = -1;
    d.fixed_position[fixed[i]] = static_cast<int>(i);
  }
  for (int v = 0; v < n; ++v)
    if (d.index[v] >= 0) {
      d.index[v] = static_cast<int>(d.free_vertex.size());
      d.free_vertex.push_back(v);
    }
  // Column i of A_ff is free vertex i: its diagonal, then its free neighbours of higher index, increasing. A_fx's few
  // entries go through triplets.
  const int nf = d.free_count();
  d.Aff.resize(nf, nf);
  d.Afx.resize(nf, static_cast<Eigen::Index>(fixed.size()));
  std::vector<Eigen::Triplet<double>> afx;
  Eigen::Index bound = 0;  // the diagonal and every edge once
  for (int v : d.free_vertex) bound += 1 + (graph.vertex_edge_start[v + 1] - graph.vertex_edge_start[v]);
  d.Aff.resizeNonZeros(std::min<Eigen::Index>(bound, nf + graph.edge_count()));
  int* outer = d.Aff.outerIndexPtr();
  int* inner = d.Aff.innerIndexPtr();
  double* value = d.Aff.valuePtr();
  std::vector<std::pair<int, double>> column;
  int written = 0;
  for (int i = 0; i < nf; ++i) {
    const int v = d.free_vertex[i];
    column.clear();
    double diagonal = 0.0;
    for (int j = graph.vertex_edge_start[v]; j < graph.vertex_edge_start[v + 1]; ++j) {
      const int e = graph.vertex_edges[j];
      const int other = graph.other_vertex(e, v);
      diagonal += weight[e];
      if (d.index[other] > i)
        column.emplace_back(d.index[other], -weight[e]);
      else if (d.index[other] < 0)
        afx.emplace_back(i, d.fixed_position[other], -weight[e]);
    }
    column.emplace_back(i, diagonal);  // the lowest row: first
    outer[i] = written;
    append_column(column, inner, value, written);
  }
  outer[nf] = written;
  d.Aff.data().resize(written);
  d.Afx.setFromTriplets(afx.begin(), afx.end());
  return d;
}

}  // namespace genusmap
