#pragma once
/// @file handle_strip.h
/// The strip removed with one handle (Lee et al., "Boundary Smoothing"): the faces grown on both sides of the
/// handle's non-separating loop, as far as the growth distance, their boundary smoothed, checked to be an annulus whose
/// two boundaries are simple loops of the surface that stays.
///
/// Growth distance: the largest graph distance from the loop to a vertex of the loop's one-ring faces (the seed's
/// "longest distance" of Figure 2), times `growth_steps`, so the strip's width follows the triangles beside the loop
/// rather than their count. Boundary smoothing works on whole triangles: a boundary vertex where the surface that stays
/// keeps only a narrow fan (a notch into the strip) has that fan added to the strip (the seed's inflation of concave
/// boundary edges); one where the strip keeps only a narrow fan (a spike) has the fan given back, unless it touches
/// the loop. Deviation from the seed: sharp fans are not split by a cutting plane (its eq. 2-3); whole triangles keep
/// every vertex of the surface a vertex of the positive or a negative mesh, so each vertex keeps its own sphere
/// position, and the Poisson caps smooth what is left of the boundary's corners.

#include <array>
#include <string>
#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

struct StripOptions {
  double growth_steps = 1.0;  ///< growth distance in units of the loop's one-ring distance (Lee: one)
  double narrow_fan = 0.3;    ///< a fan narrower than this fraction of its vertex's angle sum is smoothed away
  int smoothing_rounds = 4;   ///< passes of boundary smoothing
};

struct HandleStrip {
  std::vector<int> faces;  ///< the strip's faces (surface face ids, increasing)
  /// The two boundary loops as holes of the surface that stays: consecutive vertices (and last, first) joined by an
  /// edge that the surface's remaining face runs in that direction.
  std::array<std::vector<int>, 2> boundaries;
  std::vector<int> interior_vertices;  ///< vertices of strip faces only (they leave the positive mesh)
  double growth_distance = 0.0;        ///< the distance the faces were grown to (surface units)
  int smoothed_faces = 0;              ///< faces added or given back by boundary smoothing
};

/// @param[in] V, F     a closed oriented manifold surface
/// @param[in] graph    build_surface_graph(V, F)
/// @param[in] loop     a simple closed vertex loop on edges of the surface (consecutive vertices, and last and first,
///                     joined by an edge)
/// @param[in] blocked  per vertex: 1 if no strip face may use it (earlier strips, their boundaries and caps); empty:
///                     none
/// @param[out] why     when no strip is found, the reason
/// @return the widest valid strip at the growth distance or, where that strip is not an annulus with two simple
///         boundaries clear of `blocked`, at a shorter one (halved, down to the loop's one-ring faces); empty faces if
///         none is valid
HandleStrip grow_handle_strip(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                              const SurfaceGraph& graph, const std::vector<int>& loop, const std::vector<char>& blocked,
                              const StripOptions& options, std::string* why);

}  // namespace genusmap
