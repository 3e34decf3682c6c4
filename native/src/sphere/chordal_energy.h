#pragma once
// Internal to the sphere module: the distortion energy of one chordal triangle of a spherical map against its surface
// triangle, and its gradient with respect to one corner, shared by the vertex-wise relaxation and the Sobolev descent
// (sphere_refinement.cpp, sobolev_refinement.cpp). The energies are described in sphere_refinement.h.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "genusmap/sphere/sphere_refinement.h"

namespace genusmap::sphere_internal {

// One corner's view of a surface triangle: the inverse of its metric [e1.e1 e1.e2; e1.e2 e2.e2] in the edges from
// the corner, and its area.
struct CornerTriangle {
  double area = 0.0;
  double h00 = 0.0, h01 = 0.0, h11 = 0.0;
  double det_h = 0.0;  // det of the surface metric: (2 area)^2
};

inline CornerTriangle corner_triangle(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1, const Eigen::Vector3d& x2) {
  const Eigen::Vector3d e1 = x1 - x0, e2 = x2 - x0;
  const double g00 = e1.dot(e1), g01 = e1.dot(e2), g11 = e2.dot(e2);
  CornerTriangle c;
  c.det_h = e1.cross(e2).squaredNorm();
  c.area = 0.5 * std::sqrt(c.det_h);
  if (c.det_h > 0.0) {
    c.h00 = g11 / c.det_h;
    c.h01 = -g01 / c.det_h;
    c.h11 = g00 / c.det_h;
  }
  return c;
}

// A chordal triangle's energy and, when asked for, the pieces of its gradient: with edges e1, e2 from a corner,
// dE/de_i = a dtr_i + b ddet_i.
struct TriangleEnergy {
  double value = 0.0;
  double a = 0.0, b = 0.0;
  Eigen::Vector3d dtr1 = Eigen::Vector3d::Zero(), dtr2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d ddet1 = Eigen::Vector3d::Zero(), ddet2 = Eigen::Vector3d::Zero();
};

// Energy of the triangle whose chordal edges from a corner are e1, e2 (already scaled), with the gradient pieces if
// `with_gradient`. Infinite for a degenerate chordal triangle and 0 for a zero-area surface triangle (no metric to
// keep), both with a zero gradient.
inline TriangleEnergy energy_pieces(const CornerTriangle& t, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                                    SphereEnergy energy, bool with_gradient) {
  TriangleEnergy out;
  if (!(t.det_h > 0.0)) return out;
  const double g00 = e1.dot(e1), g01 = e1.dot(e2), g11 = e2.dot(e2);
  const double det_g = g00 * g11 - g01 * g01;
  if (!(det_g > 0.0)) {
    out.value = std::numeric_limits<double>::infinity();
    return out;
  }
  const double tr = t.h00 * g00 + 2.0 * t.h01 * g01 + t.h11 * g11;
  if (with_gradient) {
    out.dtr1 = 2.0 * (t.h00 * e1 + t.h01 * e2);
    out.dtr2 = 2.0 * (t.h01 * e1 + t.h11 * e2);
    out.ddet1 = 2.0 * (g11 * e1 - g01 * e2);
    out.ddet2 = 2.0 * (g00 * e2 - g01 * e1);
  }
  if (energy == SphereEnergy::conformal) {
    const double k = 0.5 * t.area * std::sqrt(t.det_h), root = std::sqrt(det_g);
    out.a = k / root;
    out.b = -0.5 * k * tr / (det_g * root);
    out.value = k * tr / root;
    return out;
  }
  const double ratio = t.det_h / det_g;
  out.a = t.area * (1.0 + ratio);
  out.b = -t.area * tr * ratio / det_g;
  out.value = t.area * tr * (1.0 + ratio);
  return out;
}

// The energy (energy_pieces); with `gradient`, adds dE/dq0 for the corner q0 the edges start from (unscaled: the
// caller multiplies by the scale).
inline double triangle_energy(const CornerTriangle& t, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                              SphereEnergy energy, Eigen::Vector3d* gradient) {
  const TriangleEnergy p = energy_pieces(t, e1, e2, energy, gradient != nullptr);
  if (gradient) *gradient -= p.a * (p.dtr1 + p.dtr2) + p.b * (p.ddet1 + p.ddet2);
  return p.value;
}

// The energy with the edges from corner q0 to q1 and q2; adds dE/dq for all three corners to g0, g1, g2 (unscaled).
inline double triangle_energy(const CornerTriangle& t, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                              SphereEnergy energy, Eigen::Vector3d& g0, Eigen::Vector3d& g1, Eigen::Vector3d& g2) {
  const TriangleEnergy p = energy_pieces(t, e1, e2, energy, true);
  const Eigen::Vector3d d1 = p.a * p.dtr1 + p.b * p.ddet1, d2 = p.a * p.dtr2 + p.b * p.ddet2;
  g1 += d1;
  g2 += d2;
  g0 -= d1 + d2;
  return p.value;
}

inline bool positive(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return a.dot(b.cross(c)) > 0.0;
}

// The point as float32 stores it. Through volatile floats: GCC 12 at -O3 vectorises a pair of
// double -> float -> double conversions (written out or as Eigen's chained cast<float>().cast<double>()) into a
// plain copy, so the first two coordinates came back unrounded.
inline Eigen::Vector3d rounded_to_float(const Eigen::Vector3d& a) {
  volatile float x = static_cast<float>(a.x()), y = static_cast<float>(a.y()), z = static_cast<float>(a.z());
  return {static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)};
}

// Below this, the sign of det(a, b, c) for unit vectors computed in double may depend on which corner comes first
// (the rounding error of the triple product is about 1e-16).
constexpr double kStoredDetMargin = 1e-13;

// A Blender shape key stores the sphere scaled by the object's radius and moved to its centre. For an object whose
// centre lies within kStorageRadii radii of its origin, float32 moves each point by up to that many ulps of the unit
// sphere (2^-24 each), which changes det(a, b, c) by at most three such moves times the longest edge.
constexpr double kStorageRadii = 64.0;
constexpr double kStorageTurn = 3.0 * kStorageRadii / 16777216.0;

// How far the triangle is from turning over once stored: det(a, b, c) above that bound (and above kStoredDetMargin,
// so the sign does not depend on which corner comes first), and with the corners rounded to float32 as stored.
// Positive: it stays positive.
inline double storage_slack(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double longest = std::sqrt(std::max({(a - b).squaredNorm(), (b - c).squaredNorm(), (c - a).squaredNorm()}));
  const double det = a.dot(b.cross(c));
  const double rounded = rounded_to_float(a).dot(rounded_to_float(b).cross(rounded_to_float(c)));
  return std::min(det - std::max(kStoredDetMargin, kStorageTurn * longest), rounded - kStoredDetMargin);
}

// Whether the refinements may move a triangle whose slack was `before` to corners a, b, c: it ends with a positive
// slack, or (a start's triangle already that small) positive and with no less slack than it had.
inline bool storable_move(double before, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double after = storage_slack(a, b, c);
  if (after > 0.0) return true;
  return after >= before && positive(a, b, c) &&
         positive(rounded_to_float(a), rounded_to_float(b), rounded_to_float(c));
}

}  // namespace genusmap::sphere_internal
