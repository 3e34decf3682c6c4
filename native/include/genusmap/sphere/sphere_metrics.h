#pragma once
/// @file sphere_metrics.h
/// What a map of a closed surface onto the unit sphere is: its bijection certificate and its distortion.
///
/// Certificate: a continuous map of a closed genus-0 surface to the sphere whose triangles are all positively
/// oriented (against the outward normal) has a degree, and the signed spherical areas of its triangles sum to
/// 4 pi times that degree. Every triangle positive and a sum of 4 pi is degree 1 with no branch points: a bijection.
/// A triangle is measured by its chordal triangle (the flat triangle through its three sphere points): positive
/// when det(p0, p1, p2) > 0, i.e. its normal p0 x p1 + p1 x p2 + p2 x p0 points away from the centre.
///
/// Distortion: the terms of DESIGN.md's metrics on the chordal triangles, which are scaled together so their total
/// area equals the surface's. Per triangle J is the map from the triangle's own plane to its chordal triangle's plane,
/// with singular values sigma1 >= sigma2.

#include <Eigen/Core>

#include "genusmap/common/types.h"

namespace genusmap {

/// Signed area of the geodesic triangle a b c on the unit sphere (Van Oosterom and Strackee):
/// tan(omega / 2) = det(a, b, c) / (1 + a.b + b.c + c.a). Positive counter-clockwise seen from outside, in (-2 pi, 2
/// pi).
double signed_spherical_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

struct SphereCertificate {
  int triangles = 0;
  int flipped = 0;                ///< triangles with det(p0, p1, p2) <= 0 (degenerate ones included)
  double area_sum = 0.0;          ///< sum of the signed spherical areas (4 pi for a bijection)
  double max_radius_error = 0.0;  ///< max over vertices of | |p| - 1 |
  double min_det = 0.0;           ///< smallest det(p0, p1, p2) (how close to a fold the map comes)
  bool finite = true;             ///< every position finite
  /// flipped == 0, |area_sum / 4 pi - 1| < 1e-6, every |p| within 1e-9 of 1 and every position finite.
  bool bijective() const;
};

/// @param[in] F  a closed genus-0 surface's triangles; P  per vertex its position on the unit sphere
SphereCertificate certify_sphere_map(const Eigen::Ref<const RowMatrixX3i>& F, const Eigen::Ref<const RowMatrixX3d>& P);

/// Triangles whose chordal triangle is not positive once the positions are rounded to float32 (as a Blender shape
/// key or a float32 mesh file stores them).
int float32_flips(const Eigen::Ref<const RowMatrixX3i>& F, const Eigen::Ref<const RowMatrixX3d>& P);

struct SphereDistortion {
  int triangles = 0;                  ///< measured (the surface's non-degenerate ones)
  int flipped = 0;                    ///< as the certificate counts them, over the measured triangles
  double quasi_conformal_mean = 0.0;  ///< area-weighted mean of sigma1 / sigma2 (1: conformal)
  double quasi_conformal_max = 0.0;
  double symmetric_dirichlet =
      0.0;                  ///< area-weighted mean of sigma1^2 + sigma2^2 + sigma1^-2 + sigma2^-2 (4: isometry)
  double l2_stretch = 0.0;  ///< sqrt(sum A (sigma1^-2 + sigma2^-2) / 2 / sum A) of the inverse map
  /// area-weighted mean of max(s, 1 / s), s = sigma1 sigma2 the triangle's share of the sphere's area over its share
  /// of the surface's (1: every part keeps its share of the area)
  double area_distortion = 0.0;
};

/// Distortion of the map of the surface V, F onto the sphere positions P (one row per vertex of V). Triangles of zero
/// area on the surface are left out; a collapsed chordal triangle makes every term infinite.
SphereDistortion sphere_distortion(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                   const Eigen::Ref<const RowMatrixX3d>& P);

}  // namespace genusmap
