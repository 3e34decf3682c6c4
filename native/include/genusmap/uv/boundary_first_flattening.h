#pragma once
/// @file boundary_first_flattening.h
/// Boundary First Flattening (Sawhney & Crane 2017): the conformal map of a disk with a prescribed boundary scale
/// factor. Steps: the log scale factor u solves A u = -K inside (cotangent Laplacian A, angle defects K) with the
/// prescribed values on the boundary; the boundary's new turning angles are k + (A u)_B; the boundary curve is
/// integrated from them with its edge lengths scaled by e^u, minimally changed so it closes; the interior is its
/// harmonic extension. One Cholesky factorization of the interior block (or a lent one), then solves. Not guaranteed
/// flip-free: the caller checks.
///
/// Boundary scale u_B = 0 keeps the boundary's lengths (BFF's default). `area_balanced_scale` chooses u_B to lower the
/// area distortion instead: a conformal map with log scale u has symmetric Dirichlet energy 4 cosh 2u per unit area,
/// about 4 + 8 u^2, so after the global rescale the energy grows with the area-weighted variance of u. u is
/// u0 + H g (u0 the solution with u_B = 0, H g the harmonic extension of boundary values g), so the variance is a
/// quadratic in g; a few conjugate-gradient steps on its normal equations, two solves each, take most of the gain
/// (rocker-arm with cones: symmetric Dirichlet 4.385 -> 4.211 in 3 steps, quasi-conformal 1.034 -> 1.039).

#include <memory>
#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/solve/sparse_solver.h"

namespace genusmap {

/// BFF of one disk, with its factorization kept: maps for any boundary scale factor.
class BoundaryFirstFlattening {
 public:
  /// @param[in] V, F  a disk; graph  its SurfaceGraph; loop  its boundary loop in the faces' orientation
  /// @param[in] clamp  0: exact cotangent weights; > 0: weights raised to at least clamp times their mean magnitude,
  ///                   which is no longer exactly conformal but avoids the flips that obtuse triangles' negative
  ///                   weights cause in the harmonic extension
  /// Throws std::invalid_argument for a loop of < 3 vertices, std::runtime_error if the factorization fails.
  /// @param[in] vertex_rank  optional, per vertex: a fill-reducing elimination order for the interior (ranks
  ///                   distinct on interior vertices, e.g. ConePlacement::elimination_rank of the uncut disk); its
  ///                   factorization then computes none. Empty: it orders itself.
  /// @param[in] lent  optional: a factorization of this disk's interior block (LentFactor::row per vertex of the
  ///                   disk, e.g. ConePlacer::lend_factor of the uncut disk, mapped to this cut); used instead of a
  ///                   factorization of its own, and it must outlive this object. Ignored unless it has a distinct
  ///                   row for every interior vertex.
  BoundaryFirstFlattening(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                          const SurfaceGraph& graph, const std::vector<int>& loop, double clamp = 0.0,
                          const std::vector<int>& vertex_rank = {}, const LentFactor* lent = nullptr);
  ~BoundaryFirstFlattening();
  BoundaryFirstFlattening(const BoundaryFirstFlattening&) = delete;
  BoundaryFirstFlattening& operator=(const BoundaryFirstFlattening&) = delete;

  /// Boundary log scale factors (one per loop vertex) that lower the area-weighted variance of u, from
  /// `iterations` conjugate-gradient steps started at 0 (0 steps: all zero).
  Eigen::VectorXd area_balanced_scale(int iterations) const;
  /// #V by 2 UV positions for the boundary log scale `boundary_scale` (one per loop vertex; empty: all zero).
  /// Throws std::runtime_error if a solve fails or the result is not finite.
  RowMatrixX2d flatten(const Eigen::VectorXd& boundary_scale = Eigen::VectorXd()) const;

 private:
  struct Data;
  std::unique_ptr<Data> d_;
};

/// BFF with u_B = 0 (lengths along the boundary about as in 3D). See BoundaryFirstFlattening.
RowMatrixX2d boundary_first_flattening(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                       const SurfaceGraph& graph, const std::vector<int>& loop, double clamp = 0.0);

}  // namespace genusmap
