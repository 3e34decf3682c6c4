#pragma once
/// @file mobius_centering.h
/// Normalises a spherical map by a Mobius transformation so the surface's area, carried onto the sphere, has its
/// centre of mass at the origin (Baden, Crane and Kazhdan 2018). A conformal map of a sphere is unique only up to the
/// Mobius group; this fixes the choice to the one that spreads the surface most evenly (the rotation stays free).
///
/// The transformations used are psi_c(x) = (1 - |c|^2)(x + c) / |x + c|^2 + c for |c| < 1, which map the unit
/// sphere onto itself and keep its orientation; to first order psi_c(x) = x + 2 (I - x x^T) c, so a Newton step for
/// c moves the weighted centre mu to 0 by solving 2 sum w_i (I - x_i x_i^T) c = -mu.

#include <Eigen/Core>

#include "genusmap/common/types.h"

namespace genusmap {

struct MobiusCentering {
  int iterations = 0;
  double initial_offset = 0.0;  ///< |weighted centre| before
  double offset = 0.0;          ///< and after
};

/// Applies psi_c for the c that brings the weighted centre sum_i w_i P_i / sum_i w_i to the origin, in place.
/// @param[in,out] P  points on the unit sphere (renormalised to it after each step)
/// @param[in] weight  per point, >= 0 with a positive sum (e.g. each vertex's share of the surface area)
MobiusCentering mobius_center(RowMatrixX3d& P, const Eigen::Ref<const Eigen::VectorXd>& weight,
                              double tolerance = 1e-12, int max_iterations = 200);

/// psi_c(x) for a point x on the unit sphere (see the file comment).
Eigen::Vector3d mobius_push(const Eigen::Vector3d& x, const Eigen::Vector3d& c);

}  // namespace genusmap
