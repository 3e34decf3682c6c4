#include "chart.h"

#include <cmath>

#include "genusmap/geometry/triangle_kernels.h"

namespace genusmap::uv_internal {

int count_flips(const Eigen::Ref<const RowMatrixX3i>& F, const RowMatrixX2d& uv) {
  int flips = 0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    if (!(doubled_signed_area(uv.row(F(t, 0)), uv.row(F(t, 1)), uv.row(F(t, 2))) > 0.0)) ++flips;
  }
  return flips;
}

void normalise(const Chart& c, RowMatrixX2d& uv) {
  double a3 = 0.0, a2 = 0.0;
  for (Eigen::Index t = 0; t < c.F.rows(); ++t) {
    a3 += triangle_area(c.V.row(c.F(t, 0)), c.V.row(c.F(t, 1)), c.V.row(c.F(t, 2)));
    a2 += 0.5 * std::abs(doubled_signed_area(uv.row(c.F(t, 0)), uv.row(c.F(t, 1)), uv.row(c.F(t, 2))));
  }
  const Eigen::RowVector2d centre = uv.colwise().mean();
  const double s = a2 > 0.0 && a3 > 0.0 ? std::sqrt(a3 / a2) : 1.0;
  uv = ((uv.rowwise() - centre) * s).eval();
}

RowMatrixX2d scaled_to_area(const Chart& c, const RowMatrixX2d& uv) {
  RowMatrixX2d out = uv;
  normalise(c, out);
  return out;
}

}  // namespace genusmap::uv_internal
