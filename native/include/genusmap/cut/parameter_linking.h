#pragma once
/// @file parameter_linking.h
/// Para-Graph's linking of the k boundaries of a genus-0 surface in the parameter domain: the surface is mapped to
/// the unit disk with respect to its longest boundary (a Tutte embedding of the surface with its other holes closed
/// by cones, so each hole maps to a star-shaped polygon); the shortest straight cut from the boundary set joined so
/// far to the nearest remaining hole is drawn there, mapped back to the mesh as the edge path closest to it, and the
/// step is repeated k - 1 times. Working in the plane, the cuts cannot cross each other or other holes (the nearest
/// hole is always taken) and do not follow the mesh's own irregularities.

#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

/// Same contract as link_boundaries_geodesic: `seam` holds the cuts so far (after which the surface must be connected
/// and genus 0) and receives the linking paths; `weights` (kBlocked: not allowed) restricts which edges they use.
/// @return false if the surface is not a connected genus-0 surface after `seam`, or a hole cannot be reached
bool link_boundaries_in_parameter_domain(const Eigen::Ref<const RowMatrixX3d>& V,
                                         const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                                         std::vector<char>& seam, const std::vector<double>& weights);

}  // namespace genusmap
