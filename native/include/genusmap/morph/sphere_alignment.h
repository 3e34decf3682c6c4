#pragma once
/// @file sphere_alignment.h
/// The rotation between two certified sphere maps that makes them correspond best: a point p of the first sphere is
/// paired with R p on the second, so that the first surface's point at p lies near the second's at R p once both
/// surfaces are centred, scaled to unit area and turned onto each other.
///
/// Both spheres are sampled at the same evenly spread directions. Starting turns of the shapes: none (the user's
/// frame, where two assets usually already face the same way) and the four proper turns of the principal axes
/// (area-weighted covariance) onto each other. From each, alternately: the sphere rotation that best carries each
/// sample to the sample of the second sphere whose surface point is nearest (Kabsch), then the shape turn that best
/// fits the surface points so paired (Kabsch); the pair of lowest mean squared distance is kept.

#include <vector>

#include "genusmap/morph/sphere_locator.h"

namespace genusmap {

struct SphereAlignmentOptions {
  int samples = 1500;   ///< directions on each sphere (a Fibonacci lattice)
  int iterations = 12;  ///< alternations per start
};

struct SphereAlignment {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();    ///< sphere of a -> sphere of b
  Eigen::Matrix3d shape_turn = Eigen::Matrix3d::Identity();  ///< a's normalised shape -> b's
  double residual = 0.0;  ///< RMS distance of paired surface points, in units of sqrt(area) of each surface
  int start = 0;          ///< 0: the user's frame, 1-4: a turn of the principal axes
};

/// The proper rotation R minimising sum |R x_i - y_i|^2 over paired points (Kabsch; x and y of equal size).
Eigen::Matrix3d best_rotation(const std::vector<Eigen::Vector3d>& x, const std::vector<Eigen::Vector3d>& y);

/// Evenly spread unit directions (Fibonacci lattice), n >= 1.
std::vector<Eigen::Vector3d> fibonacci_directions(int n);

/// @param[in] a, b  closed genus-0 surfaces with certified sphere maps
SphereAlignment align_spheres(const MappedSurface& a, const MappedSurface& b,
                              const SphereAlignmentOptions& options = {});

}  // namespace genusmap
