#pragma once
// Internal to the uv module: unwrap's automatic seams around the holes it keeps inside a chart. Those holes are closed
// by a cone of faces for the cut and the map and opened again at the end; a seam that leaves a kept hole's rim and
// comes back to it cuts off the region between itself and the rim, which only the cone held to the rest of the
// chart: once the cone is gone, that region is a UV island of its own. Where the region is a disk bounded by one seam
// path and one arc of the rim, the seam runs along that arc instead: the same cut up to the disk between the two
// paths, so every chart stays a disk, and the arc is the mesh's own boundary, so the seam costs nothing. A disk
// bounded by several seam pieces and rim arcs (two chords across one hole's corner) swaps its whole boundary the same
// way, where the charts stay disks.

#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap::uv_internal {

// @param[in] F, graph  the working surface: faces 0..real_faces-1 the mesh's, the rest the kept holes' cones
//                         (each cone face has two rim vertices and the cone's apex)
// @param[in,out] seam, added  per edge of graph: cut along it; made by the handle cut (both updated)
// Every chart of F cut along `seam` must be a disk, and stays one: the seams are moved only if the cut then has
// as many charts, all disks. Returns the regions moved.
int reroute_seams_along_kept_holes(const RowMatrixX3i& F, const SurfaceGraph& graph, int real_faces,
                                   std::vector<char>& seam, std::vector<char>& added);

}  // namespace genusmap::uv_internal
