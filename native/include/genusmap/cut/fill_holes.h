#pragma once
/// @file fill_holes.h
/// Closes boundary loops of a surface with cones: one new vertex at the loop's centroid joined to each of its edges;
/// and builds the refined disks that handle removal fits into holes (disk_cap, placed by Poisson stitching).
/// The Reeb analysis of a bordered component runs on the surface with every hole closed (its Reeb graph then has
/// exactly g loops: the holes add none, and handle loops are looked for away from the cones); unwrap closes all
/// holes but the longest of each component, for the cut and the map only.

#include <array>
#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/planar_disk.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

struct FilledSurface {
  RowMatrixX3d positions;  ///< the surface's vertices, then one cone vertex per closed loop, in the loops' order
  RowMatrixX3i faces;      ///< the surface's faces, then per loop its cone faces (apex last), oriented consistently
  int original_vertices = 0;
  int cones = 0;
};

/// @param[in] V, F   an oriented manifold surface
/// @param[in] loops  boundary loops to close, each as its vertices in the faces' orientation (as boundary_loops gives
///                   them); a cone face runs each loop edge against the surface's face on it
/// Throws std::invalid_argument if a loop has fewer than three vertices or a vertex that is not one of V's.
FilledSurface cap_holes(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                        const std::vector<std::vector<int>>& loops);

/// Closes every boundary loop of `graph` (cap_holes of boundary_loops(graph)).
FilledSurface fill_holes(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                         const SurfaceGraph& graph);

/// A triangulated unit disk (the boundary vertices on the circle), the template of a cap with a given boundary:
/// concentric rings of vertices spaced like the boundary (a ring every sqrt(3)/2 of the mean boundary spacing, each
/// with as many vertices as its circumference holds at that spacing), consecutive rings zipped by angle, a fan at the
/// centre; fewer than seven boundary vertices give the fan alone.
/// @param[in] angles  the boundary vertices' angles, increasing, within [0, 2 pi) (e.g. by arc length of a hole)
/// Throws std::invalid_argument for fewer than three angles or angles that do not increase within [0, 2 pi).
DiskCap disk_cap(const std::vector<double>& angles);

}  // namespace genusmap
