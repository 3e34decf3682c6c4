#pragma once
/// @file stereographic_start.h
/// A first map of a closed genus-0 surface onto the unit sphere that cannot fold in the plane: the surface with one
/// vertex star removed is a disk; its harmonic map onto the unit disk (positive cotangent weights, the link of the
/// removed vertex pinned to the circle at the angles it has around that vertex) is a bijection (Tutte, Floater);
/// inverse stereographic projection wraps the disk around the sphere and the removed vertex closes it at the pole.
/// The projection keeps circles and angles, so the result is as conformal as the disk map; whether every chordal
/// triangle stays positive is checked afterwards (certify_sphere_map), not assumed.

#include <Eigen/Core>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

/// The vertex to remove: one halfway (along edges) between the two vertices farthest apart, so a long shape's two
/// ends are both far from the disk's centre, where a conformal map crowds them most; among those near halfway one with
/// six or more neighbours (a rounder link), and of those the one whose corner angles are most even.
int choose_puncture(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                    const SurfaceGraph& graph);

/// @param[in] V, F  a closed genus-0 surface (one component); graph  its SurfaceGraph; puncture  a vertex
/// @return per vertex its position on the unit sphere (the puncture at the north pole (0, 0, 1))
/// Throws std::invalid_argument if the surface without the puncture's star is not a disk.
RowMatrixX3d stereographic_start(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                 const SurfaceGraph& graph, int puncture);

/// The same with the punctured disk mapped conformally by Boundary First Flattening (exact cotangent weights)
/// instead of harmonically onto a circle: the link goes where conformality puts it, centred on the origin and scaled
/// to the unit circle's area before the projection. Two boundary scales are tried, the link's lengths kept and the
/// scale of an inversion of the star (see stereographic_start.cpp), and the map with the lower mean quasi-conformal
/// distortion is returned. Closer to conformal than the circle start but, with obtuse triangles, not guaranteed to
/// keep every triangle positive: the caller certifies it.
/// Throws std::runtime_error if the disk map reverses the link.
/// vertex_rank: optional, as for cylinder_start.
RowMatrixX3d conformal_stereographic_start(const Eigen::Ref<const RowMatrixX3d>& V,
                                           const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                                           int puncture, const std::vector<int>& vertex_rank = {});

}  // namespace genusmap
