#pragma once
// Internal to the sphere module: the distortion energy of one chordal triangle of a spherical map against its surface
// triangle, and its gradient with respect to one corner, shared by the vertex-wise relaxation and the Sobolev descent
// (sphere_refinement.cpp, sobolev_refinement.cpp). The energies are described in sphere_refinement.h.

#include <Eigen/Geometry>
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

// Energy of the triangle whose chordal edges from the corner are e1, e2 (already scaled); with `gradient`, adds
// dE/dq0 for the corner q0 (unscaled: the caller multiplies by the scale). Infinite for a degenerate chordal
// triangle; 0 for a zero-area surface triangle (no metric to keep).
inline double triangle_energy(const CornerTriangle& t, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                              SphereEnergy energy, Eigen::Vector3d* gradient) {
  if (!(t.det_h > 0.0)) return 0.0;
  const double g00 = e1.dot(e1), g01 = e1.dot(e2), g11 = e2.dot(e2);
  const double det_g = g00 * g11 - g01 * g01;
  if (!(det_g > 0.0)) return std::numeric_limits<double>::infinity();
  const double tr = t.h00 * g00 + 2.0 * t.h01 * g01 + t.h11 * g11;
  const Eigen::Vector3d dtr1 = 2.0 * (t.h00 * e1 + t.h01 * e2), dtr2 = 2.0 * (t.h01 * e1 + t.h11 * e2);
  const Eigen::Vector3d ddet1 = 2.0 * (g11 * e1 - g01 * e2), ddet2 = 2.0 * (g00 * e2 - g01 * e1);
  if (energy == SphereEnergy::conformal) {
    const double k = 0.5 * t.area * std::sqrt(t.det_h), root = std::sqrt(det_g);
    if (gradient) {
      const double a = k / root, b = -0.5 * k * tr / (det_g * root);
      *gradient -= a * (dtr1 + dtr2) + b * (ddet1 + ddet2);
    }
    return k * tr / root;
  }
  const double ratio = t.det_h / det_g;
  if (gradient) {
    const double a = t.area * (1.0 + ratio), b = -t.area * tr * ratio / det_g;
    *gradient -= a * (dtr1 + dtr2) + b * (ddet1 + ddet2);
  }
  return t.area * tr * (1.0 + ratio);
}

inline bool positive(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return a.dot(b.cross(c)) > 0.0;
}

}  // namespace genusmap::sphere_internal
