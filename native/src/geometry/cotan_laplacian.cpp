#include "genusmap/geometry/cotan_laplacian.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

Eigen::SparseMatrix<double> cotan_laplacian(const Eigen::Ref<const RowMatrixX3d>& V,
                                            const Eigen::Ref<const RowMatrixX3i>& F, const CotanOptions& options) {
  const Eigen::Index n = V.rows();
  // per face-corner cotangent of the angle at that corner, from squared edge lengths
  std::vector<Eigen::Triplet<double>> weights;
  weights.reserve(static_cast<size_t>(F.rows()) * 3);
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
      // the corner k is opposite the edge (k+1, k+2)
      const Eigen::Vector3d a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
      const double cot = a.dot(b) / (2.0 * area);  // = cot(angle) / ... : a.b / |a x b|, |a x b| = 2 area
      const double w = 0.5 * cot;
      weights.emplace_back(F(f, (k + 1) % 3), F(f, (k + 2) % 3), w);
      sum_abs += std::abs(w);
    }
  }
  // one assembly: both orientations of every half-weight plus an explicit (zero) diagonal, summed by setFromTriplets;
  // then each edge weight is clamped and the diagonal set to the row sum, in place
  const size_t half_weights = weights.size();
  weights.reserve(2 * half_weights + static_cast<size_t>(n));
  for (size_t k = 0; k < half_weights; ++k) weights.emplace_back(weights[k].col(), weights[k].row(), weights[k].value());
  for (Eigen::Index i = 0; i < n; ++i) weights.emplace_back(i, i, 0.0);
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(weights.begin(), weights.end());
  const double floor = options.min_weight * sum_abs / std::max<size_t>(half_weights, 1);
  for (int j = 0; j < L.outerSize(); ++j) {
    double sum = 0.0;
    double* diagonal = nullptr;
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it) {
      if (it.row() == it.col()) {
        diagonal = &it.valueRef();
        continue;
      }
      const double w = std::max(it.value(), floor);
      it.valueRef() = -w;
      sum += w;
    }
    *diagonal = sum;  // symmetric: the column sum is the row sum
  }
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
