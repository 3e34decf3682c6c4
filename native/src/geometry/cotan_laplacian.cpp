#include "genusmap/geometry/cotan_laplacian.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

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
  // sum the two half-weights of each edge, then clamp
  Eigen::SparseMatrix<double> W(n, n);
  W.setFromTriplets(weights.begin(), weights.end());
  Eigen::SparseMatrix<double> Wsym = Eigen::SparseMatrix<double>(W.transpose()) + W;  // both orientations
  const double floor = options.min_weight * sum_abs / std::max<size_t>(weights.size(), 1);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(Wsym.nonZeros()) + static_cast<size_t>(n));
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < Wsym.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(Wsym, j); it; ++it) {
      if (it.row() == it.col()) continue;
      const double w = std::max(it.value(), floor);
      entries.emplace_back(it.row(), it.col(), -w);
      diagonal[it.row()] += w;
    }
  for (Eigen::Index i = 0; i < n; ++i) entries.emplace_back(i, i, diagonal[i]);
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(entries.begin(), entries.end());
  return L;
}

}  // namespace genusmap
