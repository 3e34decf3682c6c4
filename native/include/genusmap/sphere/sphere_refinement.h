#pragma once
/// @file sphere_refinement.h
/// Lowers the distortion of a spherical map without ever letting a triangle flip: vertex by vertex, each vertex moves
/// in its tangent plane down the gradient of its triangles' energy and back onto the sphere, with a backtracking line
/// search that accepts a step only if the energy drops and every chordal triangle around the vertex stays positive.
/// Both energies grow without bound as a triangle collapses, so the search never needs to cross a fold. This is the
/// vertex-wise nonlinear relaxation of Praun and Hoppe (2003), without their coarse-to-fine hierarchy: each sweep is
/// linear in the size of the mesh, and far-reaching changes take many sweeps (sobolev_refinement.h makes those).
///
/// Energies, per triangle with the surface area A and M = (surface metric)^-1 (chordal metric):
/// - conformal: A tr M / (2 sqrt det M) = A (sigma1 / sigma2 + sigma2 / sigma1) / 2, 1 per unit area for a conformal
///   map, blind to scale;
/// - symmetric Dirichlet: A (tr M + tr M / det M) = A (sigma1^2 + sigma2^2 + sigma1^-2 + sigma2^-2), with the
///   chordal triangles scaled to the surface's total area, which trades angle for area (4 per unit area: an isometry).

#include <Eigen/Core>
#include <array>

#include "genusmap/common/enum_names.h"
#include "genusmap/common/progress.h"
#include "genusmap/common/types.h"

namespace genusmap {

enum class SphereEnergy { conformal, symmetric_dirichlet };

struct SphereRefineOptions {
  SphereEnergy energy = SphereEnergy::conformal;
  int sweeps = 50;          ///< at most this many passes over the vertices
  double tolerance = 1e-4;  ///< stop when a sweep lowers the energy by less than this fraction
  Progress progress;        ///< called once per sweep (fraction of sweeps done)
};

struct SphereRefineResult {
  int sweeps = 0;
  double initial_energy = 0.0;  ///< per unit surface area
  double energy = 0.0;
};

/// @param[in] V, F  the surface; P  its map to the unit sphere, every chordal triangle positive (refined in place;
///                  positions stay on the unit sphere and every triangle stays positive)
/// Throws std::invalid_argument if P has a non-positive triangle to begin with.
SphereRefineResult refine_sphere_map(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                     RowMatrixX3d& P, const SphereRefineOptions& options);

/// Makes the chordal triangles of a spherical map positive where a start left some non-positive (a needle triangle
/// whose planar image is positive can bend the wrong way over the sphere: inverse stereographic projection maps a
/// straight edge to a circular arc, not to the great circle its chord lies over). Each round moves every vertex of
/// a non-positive triangle to the deepest point of its star's kernel on the sphere (star_kernel_point), where the
/// kernel is not empty; the rounds stop once one unfolds less than a twentieth of the triangles still folded.
/// Returns how many triangles are still non-positive.
int untangle_sphere_map(const Eigen::Ref<const RowMatrixX3i>& F, RowMatrixX3d& P, int rounds = 100);

/// The energy of the map per unit surface area (as refine_sphere_map reports it).
double sphere_map_energy(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                         const Eigen::Ref<const RowMatrixX3d>& P, SphereEnergy energy);

}  // namespace genusmap
