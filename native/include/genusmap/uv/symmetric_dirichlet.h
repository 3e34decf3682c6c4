#pragma once
/// @file symmetric_dirichlet.h
/// Flip-free minimisation of the symmetric Dirichlet energy sum_t A_t (s1^2 + s2^2 + s1^-2 + s2^-2) of a disk map
/// with a free boundary, by SLIM's local-global iterations (Rabinovich et al. 2017): per triangle the closest
/// rotation R and SLIM's weights W = U diag(w) U^T with w_i^2 = f'(s_i) / (2 (s_i - 1)) = (1 + s)(1 + s^2) / s^3;
/// then one sparse solve of the reweighted proxy sum_t A_t |W (J - R)|^2 for the search direction (its pattern is
/// analysed once; each iteration only refactors). The line search starts at 0.9 times the largest step before any
/// triangle's orientation reverses (the smallest positive root of det J(t), a quadratic) and halves the step until
/// the energy decreases and, with `prevent_overlap`, the boundary stays a simple polygon. Starting from a bijective
/// map (Tutte) the result is therefore bijective: locally injective with a simple boundary. Once the boundary has
/// refused a step by crossing itself, each later iteration adds a scaffold (SCAF, Jiang et al. 2017): the ring between
/// the boundary and a circle around it, its triangles flip-free like the chart's and weighted into the energy against
/// their shapes when it was triangulated, so the direction no longer runs the boundary into itself. The ring is
/// triangulated afresh whenever one of its triangles held a step back (SCAF: every iteration; kept, its pattern's
/// analysis is reused, which on 71k faces takes the refinement from 28 s to 8 s).

#include <array>
#include <vector>

#include "genusmap/common/enum_names.h"
#include "genusmap/common/findings.h"
#include "genusmap/common/progress.h"
#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

struct RefineOptions {
  int max_iterations = 100;
  double tolerance = 1e-3;        ///< stop when an iteration lowers the energy by less than this fraction of its
                                  ///< excess over the isometric bound (4 per unit area)
  double target_energy = 0.0;     ///< stop (or do not start) once the mean energy is at most this (4 = isometric)
  bool prevent_overlap = true;    ///< reject steps after which the boundary crosses itself
  bool isotropic_first = true;    ///< start with SLIM's isotropic proxy (n x n, cheaper) until its gains get small
  double conformal_weight = 0.0;  ///< beta: minimise symmetric Dirichlet + beta (s1/s2 + s2/s1 - 2) (0: pure)
  Progress progress;              ///< called once per iteration with the fraction of max_iterations done
  double progress_from = 0.0, progress_to = 1.0;  ///< the range of the overall progress this refinement covers
};

/// Why a refinement stopped. Converged: target_reached, converged and stalled_against_barrier.
enum class RefineStop {
  target_reached,           ///< the mean energy is at most target_energy (possibly from the start: no iteration)
  converged,                ///< a full step lowered the energy's excess over 4 by less than `tolerance`
  stalled_against_barrier,  ///< a step the flip barrier or the boundary cut short moved the energy by almost nothing
  max_iterations,           ///< max_iterations done without stopping otherwise
  line_search_stalled,      ///< no step along the full proxy's direction lowered the energy
  proxy_solve_failed,       ///< the proxy's solve gave non-finite values
};
template <>
struct EnumNames<RefineStop> {
  static constexpr const char* option = "refinement stop";
  static constexpr std::array<EnumName<RefineStop>, 6> names{
      {{RefineStop::target_reached, "target reached"},
       {RefineStop::converged, "converged"},
       {RefineStop::stalled_against_barrier, "stalled against the flip barrier or the boundary"},
       {RefineStop::max_iterations, "max_iterations"},
       {RefineStop::line_search_stalled, "line search stalled"},
       {RefineStop::proxy_solve_failed, "the proxy solve failed"}}};
};

struct RefineResult {
  RowMatrixX2d uv;  ///< the refined map (scaled: UV area = 3D area at the start)
  int iterations = 0;
  int isotropic_iterations = 0;  ///< of those, iterations with the isotropic proxy
  double initial_energy = 0.0;   ///< area-weighted mean symmetric Dirichlet energy (4 = isometric)
  double energy = 0.0;
  RefineStop stop = RefineStop::max_iterations;  ///< why it stopped (to_string gives its text)
  std::vector<StageTime> timings;                ///< setup, assemble, factor, line search
};

/// @param[in] V, F  a disk; graph  its SurfaceGraph; loop  its boundary loop; uv  a map with no flipped triangle
/// Throws std::invalid_argument if `uv` has a flipped or zero-area triangle, Cancelled if `progress` says so.
RefineResult refine_symmetric_dirichlet(const Eigen::Ref<const RowMatrixX3d>& V,
                                        const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                                        const std::vector<int>& loop, const Eigen::Ref<const RowMatrixX2d>& uv,
                                        const RefineOptions& options = {});

/// The area-weighted mean symmetric Dirichlet energy of a map (+infinity if a triangle is flipped or degenerate).
double symmetric_dirichlet_energy(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                  const Eigen::Ref<const RowMatrixX2d>& uv);

}  // namespace genusmap
