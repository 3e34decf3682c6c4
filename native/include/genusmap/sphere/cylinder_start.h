#pragma once
/// @file cylinder_start.h
/// A first map of a closed genus-0 surface onto the unit sphere that spreads a long shape evenly from pole to pole,
/// where a conformal map would shrink its ends exponentially (a tube of length L and girth C has a conformal modulus
/// of L / C; its ends' images shrink like exp(-pi L / C), below double precision once L / C passes about 10).
///
/// The two poles' stars are removed, leaving an annulus. Its height u is harmonic with u = 0 on one pole's link and
/// u = 1 on the other's; its angle theta is the harmonic function with the same (positive) weights, natural boundary
/// conditions and a jump of 2 pi across a path from pole to pole: together the discrete conformal map of the annulus
/// onto a cylinder. The latitude is then not u but the share of the surface's area below u (Archimedes' equal-area
/// projection from the cylinder to the sphere), so every band of the shape keeps its share of the sphere. A positive
/// weight keeps u free of interior extrema and saddles (it is a Morse function with the two poles as its only
/// critical points); whether every chordal triangle comes out positive is checked afterwards, not assumed.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

/// @param[in] V, F  a closed genus-0 surface; graph  its SurfaceGraph; poles  two vertices at least three edges apart
/// @return per vertex its position on the unit sphere (poles[0] at (0, 0, -1), poles[1] at (0, 0, 1))
/// @param[in] vertex_rank  optional, per vertex: a fill-reducing elimination rank (elimination_rank of the surface's
///                         Laplacian) its factorization follows instead of ordering itself
/// Throws std::invalid_argument if the poles are too close or the surface without their stars is not an annulus.
RowMatrixX3d cylinder_start(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                            const SurfaceGraph& graph, std::array<int, 2> poles,
                            const std::vector<int>& vertex_rank = {});

}  // namespace genusmap
