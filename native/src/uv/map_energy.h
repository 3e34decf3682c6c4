#pragma once
// Internal to the uv module: per-triangle frames, Jacobians, the distortion energy (symmetric Dirichlet plus an
// optional conformal term) and the largest flip-free step, shared by the refinement solvers.

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/triangle_kernels.h"

namespace genusmap::uv_internal {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Per triangle: area and the coefficients of the gradient operator in the triangle's own frame, so that column c of
// the Jacobian is J[:, c] = sum_k g[c][k] uv(F(t, k)) (a zero-area triangle keeps zero coefficients).
struct Frames {
  std::vector<double> area;
  std::vector<GradientOperator> g;
  double total_area = 0.0;
};

inline Frames local_frames(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F) {
  const Eigen::Index m = F.rows();
  Frames fr;
  fr.area.assign(static_cast<size_t>(m), 0.0);
  fr.g.assign(static_cast<size_t>(m), {});
  for (Eigen::Index t = 0; t < m; ++t) {
    fr.area[t] = triangle_area(V.row(F(t, 0)), V.row(F(t, 1)), V.row(F(t, 2)));
    fr.total_area += fr.area[t];
  }
  const double tiny = kZeroAreaShare * fr.total_area / std::max<Eigen::Index>(m, 1);
  for (Eigen::Index t = 0; t < m; ++t) {
    if (!(fr.area[t] > tiny)) {
      fr.area[t] = 0.0;  // a zero-area 3D triangle has no Jacobian: it only has to keep its orientation
      continue;
    }
    fr.g[t] = gradient_operator(triangle_frame(V.row(F(t, 0)), V.row(F(t, 1)), V.row(F(t, 2)), fr.area[t]));
  }
  return fr;
}

// Jacobian (a b; c d) of triangle t.
inline std::array<double, 4> jacobian(const Frames& fr, const Eigen::Ref<const RowMatrixX3i>& F, const RowMatrixX2d& uv,
                                      Eigen::Index t) {
  return genusmap::jacobian(fr.g[t], {uv(F(t, 0), 0), uv(F(t, 1), 0), uv(F(t, 2), 0)},
                            {uv(F(t, 0), 1), uv(F(t, 1), 1), uv(F(t, 2), 1)});
}

inline double uv_det(const Eigen::Ref<const RowMatrixX3i>& F, const Eigen::Ref<const RowMatrixX2d>& uv,
                     Eigen::Index t) {
  return doubled_signed_area(uv.row(F(t, 0)), uv.row(F(t, 1)), uv.row(F(t, 2)));
}

inline double energy_sum(const Frames& fr, const Eigen::Ref<const RowMatrixX3i>& F, const RowMatrixX2d& uv,
                         double beta) {
  double e = 0.0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    if (fr.area[t] == 0.0) {
      if (!(uv_det(F, uv, t) > 0.0)) return kInf;
      continue;
    }
    const auto J = jacobian(fr, F, uv, t);
    const double det = determinant(J);
    if (!(det > 0.0)) return kInf;
    const double fro = frobenius_squared(J);
    e += fr.area[t] * (fro * (1.0 + 1.0 / (det * det)) + beta * (fro / det - 2.0));
  }
  return e;
}

// The largest t in (0, inf] such that no triangle's UV orientation reverses on uv + s d for s in [0, t).
inline double max_flip_free_step(const Eigen::Ref<const RowMatrixX3i>& F, const RowMatrixX2d& uv,
                                 const RowMatrixX2d& d) {
  double best = kInf;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const int i0 = F(t, 0), i1 = F(t, 1), i2 = F(t, 2);
    const double ex1 = uv(i1, 0) - uv(i0, 0), ey1 = uv(i1, 1) - uv(i0, 1);
    const double ex2 = uv(i2, 0) - uv(i0, 0), ey2 = uv(i2, 1) - uv(i0, 1);
    const double dx1 = d(i1, 0) - d(i0, 0), dy1 = d(i1, 1) - d(i0, 1);
    const double dx2 = d(i2, 0) - d(i0, 0), dy2 = d(i2, 1) - d(i0, 1);
    // det(t) = c + b t + a t^2
    const double a = dx1 * dy2 - dy1 * dx2;
    const double b = ex1 * dy2 - ey1 * dx2 + dx1 * ey2 - dy1 * ex2;
    const double c = ex1 * ey2 - ey1 * ex2;  // doubled_signed_area of the current triangle
    double root = kInf;
    if (std::abs(a) <= 1e-14 * (std::abs(b) + std::abs(c))) {
      if (b < 0.0) root = -c / b;
    } else {
      const double disc = b * b - 4.0 * a * c;
      if (disc >= 0.0) {
        const double sq = std::sqrt(disc);
        // numerically stable pair of roots
        const double q = -0.5 * (b + (b >= 0.0 ? sq : -sq));
        const double r1 = q / a, r2 = q != 0.0 ? c / q : kInf;
        for (double r : {r1, r2})
          if (r > 0.0) root = std::min(root, r);
      }
    }
    best = std::min(best, root);
  }
  return best;
}

}  // namespace genusmap::uv_internal
