#include "genusmap/sphere/sphere_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "genusmap/geometry/triangle_kernels.h"

namespace genusmap {

namespace {

constexpr double kFourPi = 4.0 * M_PI;

Eigen::Vector3d row(const Eigen::Ref<const RowMatrixX3d>& P, int v) { return P.row(v).transpose(); }

}  // namespace

double signed_spherical_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double det = a.dot(b.cross(c));
  const double denominator = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
  // A small triangle (det far below the denominator, both of the triangle's size): atan's odd series, exact to
  // rounding there and several times faster than atan2, which dominates the bijectivity checks of fine meshes.
  if (denominator > 0.0 && std::abs(det) < 1e-3 * denominator) {
    const double x = det / denominator, x2 = x * x;
    return 2.0 * x * (1.0 - x2 * (1.0 / 3.0 - x2 * (1.0 / 5.0 - x2 * (1.0 / 7.0 - x2 / 9.0))));
  }
  return 2.0 * std::atan2(det, denominator);
}

bool SphereCertificate::bijective() const {
  return finite && flipped == 0 && triangles > 0 && std::abs(area_sum / kFourPi - 1.0) < 1e-6 &&
         max_radius_error < 1e-9;
}

SphereCertificate certify_sphere_map(const Eigen::Ref<const RowMatrixX3i>& F, const Eigen::Ref<const RowMatrixX3d>& P) {
  SphereCertificate c;
  c.triangles = static_cast<int>(F.rows());
  c.min_det = std::numeric_limits<double>::infinity();
  for (Eigen::Index v = 0; v < P.rows(); ++v) {
    if (!P.row(v).allFinite()) {
      c.finite = false;
      continue;
    }
    c.max_radius_error = std::max(c.max_radius_error, std::abs(P.row(v).norm() - 1.0));
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = row(P, F(f, 0)), b = row(P, F(f, 1)), d = row(P, F(f, 2));
    const double det = a.dot(b.cross(d));
    if (!(det > 0.0)) ++c.flipped;
    c.min_det = std::min(c.min_det, det);
    c.area_sum += signed_spherical_area(a, b, d);
  }
  if (!c.finite) c.area_sum = std::numeric_limits<double>::quiet_NaN();
  return c;
}

int float32_flips(const Eigen::Ref<const RowMatrixX3i>& F, const Eigen::Ref<const RowMatrixX3d>& P) {
  const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> rounded = P.cast<float>();
  int flips = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = rounded.row(F(f, 0)).cast<double>().transpose(),
                          b = rounded.row(F(f, 1)).cast<double>().transpose(),
                          c = rounded.row(F(f, 2)).cast<double>().transpose();
    if (!(a.dot(b.cross(c)) > 0.0)) ++flips;
  }
  return flips;
}

SphereDistortion sphere_distortion(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                   const Eigen::Ref<const RowMatrixX3d>& P) {
  SphereDistortion d;
  // Total areas, to scale the chordal triangles to the surface's area.
  double surface_area = 0.0, chordal_area = 0.0;
  std::vector<double> area(static_cast<size_t>(F.rows()), 0.0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    area[f] = triangle_area(row(V, F(f, 0)), row(V, F(f, 1)), row(V, F(f, 2)));
    if (!(area[f] > 0.0)) continue;
    surface_area += area[f];
    chordal_area += triangle_area(row(P, F(f, 0)), row(P, F(f, 1)), row(P, F(f, 2)));
  }
  if (!(surface_area > 0.0)) return d;
  const double inf = std::numeric_limits<double>::infinity();
  const double scale = chordal_area > 0.0 ? std::sqrt(surface_area / chordal_area) : inf;
  double qc = 0.0, sd = 0.0, l2 = 0.0, ad = 0.0, measured_area = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (!(area[f] > 0.0)) continue;
    ++d.triangles;
    measured_area += area[f];
    const Eigen::Vector3d p0 = row(P, F(f, 0)), p1 = row(P, F(f, 1)), p2 = row(P, F(f, 2));
    if (!(p0.dot(p1.cross(p2)) > 0.0)) ++d.flipped;
    // J maps the surface triangle's frame to the chordal triangle's own frame (a flipped triangle is measured as its
    // mirror image, as in uv_metrics).
    const TriangleFrame from = triangle_frame(row(V, F(f, 0)), row(V, F(f, 1)), row(V, F(f, 2)), area[f]);
    const TriangleFrame to = triangle_frame(scale * p0, scale * p1, scale * p2);
    const SignedSvd2 s = singular_values(jacobian(from, to.l1, 0.0, to.x2, to.y2));
    if (!(s.sigma2 > 0.0) || !std::isfinite(s.sigma1)) {
      qc = sd = l2 = ad = inf;
      d.quasi_conformal_max = inf;
      continue;
    }
    const double ratio = s.sigma1 / s.sigma2, det = s.sigma1 * s.sigma2;
    const double inverse_squares = 1.0 / (s.sigma1 * s.sigma1) + 1.0 / (s.sigma2 * s.sigma2);
    qc += area[f] * ratio;
    d.quasi_conformal_max = std::max(d.quasi_conformal_max, ratio);
    sd += area[f] * (s.sigma1 * s.sigma1 + s.sigma2 * s.sigma2 + inverse_squares);
    l2 += area[f] * 0.5 * inverse_squares;
    ad += area[f] * std::max(det, 1.0 / det);
  }
  d.quasi_conformal_mean = qc / measured_area;
  d.symmetric_dirichlet = sd / measured_area;
  d.l2_stretch = std::sqrt(l2 / measured_area);
  d.area_distortion = ad / measured_area;
  return d;
}

}  // namespace genusmap
