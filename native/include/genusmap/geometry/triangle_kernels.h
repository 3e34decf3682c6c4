#pragma once
// Per-triangle kernels shared by every map measure and solver: the signed area of a 2D triangle, the area of a 3D
// triangle, the triangle's own planar frame, the 2x2 Jacobian of the map from that frame to a 2D image (UV or any
// other planar map) and the Jacobian's closed-form singular value decomposition. Header-only: each is a few
// multiplications called once per triangle inside hot loops.
//
// Conventions used throughout:
// - A 2D point is anything indexable as p[0], p[1] (an Eigen 2-vector or matrix row, a `const double*`, a
//   std::array<double, N> with the point at an offset).
// - Orientation: the signed area is positive when p0, p1, p2 turn counter-clockwise (x to the right, y up).
// - A Jacobian is stored row-major as {a, b, c, d} for (a b; c d): column 0 is the image of the frame's x axis,
//   column 1 the image of its y axis (a = du/dx, b = du/dy, c = dv/dx, d = dv/dy).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <limits>

namespace genusmap {

/// Twice the signed area of the 2D triangle p0 p1 p2: det [p1 - p0, p2 - p0] = (x1 - x0)(y2 - y0) - (y1 - y0)(x2 - x0).
/// Positive counter-clockwise, negative clockwise, 0 for collinear (degenerate) points. Also the orientation test of
/// p2 against the directed line p0 -> p1 (positive: p2 lies to its left).
template <class Point>
inline double doubled_signed_area(const Point& p0, const Point& p1, const Point& p2) {
  return (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
}

/// Signed area of the 2D triangle p0 p1 p2: half of doubled_signed_area (same sign convention; 0 when degenerate).
template <class Point>
inline double signed_area(const Point& p0, const Point& p1, const Point& p2) {
  return 0.5 * doubled_signed_area(p0, p1, p2);
}

/// A 3D triangle at or below this share of its surface's mean triangle area has (numerically) zero area: no shape for
/// a map to keep. The refinement's energy and the UV metrics both leave such triangles out.
constexpr double kZeroAreaShare = 1e-12;

/// Area (unsigned) of the 3D triangle p0 p1 p2: |(p1 - p0) x (p2 - p0)| / 2; 0 for a degenerate triangle.
inline double triangle_area(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2) {
  return 0.5 * (p1 - p0).cross(p2 - p0).norm();
}

/// A 3D triangle in its own plane: p0 at the origin, p1 on the positive x axis at (l1, 0), p2 at (x2, y2) with
/// y2 > 0, so the frame keeps the triangle counter-clockwise. The edge matrix X = [[l1, x2], [0, y2]] holds the
/// edges p1 - p0 and p2 - p0 as columns; the map's Jacobian is J = [q1 - q0, q2 - q0] X^-1.
struct TriangleFrame {
  double l1 = 0.0;  // |p1 - p0|
  double x2 = 0.0;  // (p2 - p0) . (p1 - p0) / l1
  double y2 = 0.0;  // 2 area / l1: the height of p2 over the edge p0 p1
  /// True when the frame has no inverse (zero area or a zero-length first edge): no Jacobian exists.
  bool degenerate() const { return !(l1 > 0.0) || !(y2 > 0.0); }
};

/// The planar frame of the 3D triangle p0 p1 p2 (see TriangleFrame), given its area (triangle_area(p0, p1, p2), or
/// a value the caller already holds for it). A degenerate triangle (area 0 or p1 == p0) returns a frame whose
/// degenerate() is true, with its unusable fields set to 0.
inline TriangleFrame triangle_frame(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                                    double area) {
  TriangleFrame f;
  const Eigen::Vector3d e1 = p1 - p0, e2 = p2 - p0;
  f.l1 = e1.norm();
  if (!(f.l1 > 0.0)) return f;
  f.x2 = e2.dot(e1) / f.l1;
  f.y2 = 2.0 * area / f.l1;
  return f;
}

/// The planar frame of the 3D triangle p0 p1 p2, computing its area.
inline TriangleFrame triangle_frame(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2) {
  return triangle_frame(p0, p1, p2, triangle_area(p0, p1, p2));
}

using Jacobian2 = std::array<double, 4>;  // (a b; c d) row-major, see the conventions above

/// Jacobian of the affine map that sends the frame's triangle to the 2D triangle with edge vectors (u1, v1) = q1 - q0
/// and (u2, v2) = q2 - q0. det J > 0 when the map keeps orientation, < 0 when it mirrors the triangle, 0 when the
/// image collapses. A degenerate frame has no Jacobian: all four entries are NaN.
inline Jacobian2 jacobian(const TriangleFrame& f, double u1, double v1, double u2, double v2) {
  if (f.degenerate()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan, nan};
  }
  const double a = u1 / f.l1, c = v1 / f.l1;
  return {a, (u2 - a * f.x2) / f.y2, c, (v2 - c * f.x2) / f.y2};
}

/// The Jacobian as a linear function of the three image points: column c of J is sum_k g[c][k] q_k, for a solver
/// that assembles J (or its gradient) from vertex unknowns. g[c] sums to 0 over k (a translation does not change J).
/// A degenerate frame returns NaN coefficients.
using GradientOperator = std::array<std::array<double, 3>, 2>;

inline GradientOperator gradient_operator(const TriangleFrame& f) {
  if (f.degenerate()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {{{nan, nan, nan}, {nan, nan, nan}}};
  }
  // X^-1 = [[i00, i01], [0, i11]]
  const double i00 = 1.0 / f.l1, i01 = -f.x2 / (f.l1 * f.y2), i11 = 1.0 / f.y2;
  return {{{-i00, i00, 0.0}, {-(i01 + i11), i01, i11}}};
}

/// J from a gradient operator and the image points' coordinates u[k], v[k] (k = 0, 1, 2 in the triangle's order).
inline Jacobian2 jacobian(const GradientOperator& g, const std::array<double, 3>& u, const std::array<double, 3>& v) {
  Jacobian2 J = {0, 0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    J[0] += g[0][k] * u[k];
    J[1] += g[1][k] * u[k];
    J[2] += g[0][k] * v[k];
    J[3] += g[1][k] * v[k];
  }
  return J;
}

/// det J = a d - b c: the ratio of image area to frame area, signed (negative: the map mirrors the triangle).
inline double determinant(const Jacobian2& J) { return J[0] * J[3] - J[1] * J[2]; }

/// Squared Frobenius norm a^2 + b^2 + c^2 + d^2 = sigma1^2 + sigma2^2.
inline double frobenius_squared(const Jacobian2& J) { return J[0] * J[0] + J[1] * J[1] + J[2] * J[2] + J[3] * J[3]; }

/// |(x, y)|: sqrt(x^2 + y^2) where the squares neither overflow nor underflow (a few times cheaper than hypot, to the
/// same last-bit accuracy), std::hypot outside that range and for NaN.
inline double planar_norm(double x, double y) {
  const double s = x * x + y * y;
  return s > 1e-290 && s < 1e290 ? std::sqrt(s) : std::hypot(x, y);
}

/// Closed-form SVD of a 2x2 matrix with signed second singular value:
/// J = Rot(phi) diag(sigma1, sigma2) Rot(rotation - phi), Rot(x) = [[cos x, -sin x], [sin x, cos x]].
struct SignedSvd2 {
  double sigma1 = 0.0;    // the larger singular value, >= 0
  double sigma2 = 0.0;    // the smaller, signed: sigma1 sigma2 = det J (negative when J mirrors); |sigma2| <= sigma1
  double phi = 0.0;       // angle of the left rotation
  double rotation = 0.0;  // angle of Rot(rotation), the rotation closest to J (the polar factor when det J > 0)
};

/// The singular values of J only (sigma1, sigma2 as in SignedSvd2; the angles are left 0). The zero matrix (a collapsed
/// image) returns sigma1 = sigma2 = 0; NaN entries (a degenerate frame) give NaN.
inline SignedSvd2 singular_values(const Jacobian2& J) {
  // J = (E + F, G - H; G + H, E - F): a similarity (E, H) plus an anti-similarity (F, G); sigma = |(E,H)| +- |(F,G)|
  const double a = J[0], b = J[1], c = J[2], d = J[3];
  const double E = 0.5 * (a + d), F = 0.5 * (a - d), G = 0.5 * (c + b), H = 0.5 * (c - b);
  const double Q = planar_norm(E, H), R = planar_norm(F, G);
  SignedSvd2 s;
  s.sigma1 = Q + R;
  s.sigma2 = Q - R;
  return s;
}

/// The full signed SVD of J, rotations included (for the zero matrix the angles are 0).
inline SignedSvd2 signed_svd(const Jacobian2& J) {
  const double a = J[0], b = J[1], c = J[2], d = J[3];
  const double E = 0.5 * (a + d), F = 0.5 * (a - d), G = 0.5 * (c + b), H = 0.5 * (c - b);
  SignedSvd2 s = singular_values(J);
  const double ta = std::atan2(G, F), tb = std::atan2(H, E);
  s.phi = 0.5 * (tb + ta);
  s.rotation = tb;
  return s;
}

}  // namespace genusmap
