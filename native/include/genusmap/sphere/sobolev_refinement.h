#pragma once
/// @file sobolev_refinement.h
/// Lowers the distortion of a spherical map by moving all its vertices at once, never letting a triangle flip: the
/// energy's gradient, projected into each vertex's tangent plane, is smoothed by the surface's cotangent Laplacian
/// (the Sobolev H1 gradient: (L + M / area) d = g, one Cholesky factorization for every step), projected again and
/// followed by a backtracking line search that accepts a step only if the energy drops, every chordal triangle stays
/// positive and the spherical areas still sum to 4 pi (the map stays a bijection). The vertex-wise relaxation
/// (sphere_refinement.h) removes error local to a few triangles quickly but error spread over the whole surface (a
/// start sheared as a whole, as a puncture's star that is longer one way than the other leaves it) only over
/// hundreds of sweeps; the smoothed gradient moves the whole surface together, so tens of steps remove it.
/// Energies as in sphere_refinement.h.

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/sphere/sphere_refinement.h"

namespace genusmap {

/// A measure of a map, lower is better (e.g. its mean quasi-conformal distortion).
using MapMeasure = std::function<double(const RowMatrixX3d&)>;

/// @param[in] V, F  the surface; P  its map to the unit sphere, a certified bijection (refined in place; it stays on
///                  the unit sphere and a bijection)
/// @param[in] measure  optional: P becomes the map of lowest measure among the start and every step's (the energy's
///                  minimum need not be the measure's), and the descent also stops after three steps in a row that
///                  did not lower it; the result's `sweeps` then counts the steps to that map
/// options.sweeps is the number of steps at most; the descent stops after three steps in a row that each lowered
/// the energy by less than options.tolerance of it, or once ten steps together lowered it by less than 0.1%. Throws
/// std::invalid_argument if P has a non-positive triangle to begin with, std::runtime_error if the Laplacian cannot be
/// factored.
/// @param[in] vertex_rank  optional, per vertex: the elimination rank its factorization follows (elimination_rank of
///                  the surface's Laplacian, shared with the start) instead of ordering itself
SphereRefineResult sobolev_refine_sphere_map(const Eigen::Ref<const RowMatrixX3d>& V,
                                             const Eigen::Ref<const RowMatrixX3i>& F, RowMatrixX3d& P,
                                             const SphereRefineOptions& options, const MapMeasure& measure = {},
                                             const std::vector<int>& vertex_rank = {});

}  // namespace genusmap
