#include "genusmap/geometry/cotan_laplacian.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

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
                                       const SurfaceGraph& graph, const CotanOptions& options) {
  std::vector<double> w(static_cast<size_t>(graph.edge_count()), 0.0);
  double total_area = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p0 = V.row(F(f, 0)), p1 = V.row(F(f, 1)), p2 = V.row(F(f, 2));
    total_area += 0.5 * (p1 - p0).cross(p2 - p0).norm();
  }
  const double min_area = 1e-12 * std::max(total_area / std::max<Eigen::Index>(F.rows(), 1), 1e-300);
  double sum_abs = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p[3] = {V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))};
    const double area = std::max(0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm(), min_area);
    for (int k = 0; k < 3; ++k) {
      // the corner k is opposite side k+1 (corner k+1 -> corner k+2)
      const Eigen::Vector3d a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
      const double half = 0.5 * a.dot(b) / (2.0 * area);
      w[graph.face_edges[f][(k + 1) % 3]] += half;
      sum_abs += std::abs(half);
    }
  }
  const double floor = options.min_weight * sum_abs / std::max<Eigen::Index>(3 * F.rows(), 1);
  for (double& x : w) x = std::max(x, floor);
  return w;
}

}  // namespace genusmap
