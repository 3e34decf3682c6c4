#pragma once
/// @file extremum_constraints.h
/// The constrained extrema of Para-Graph's harmonic field: one minimum at a source vertex and a maximum at the tip
/// of every protrusion, all maxima with the same value, so that (ideally) the constrained vertices are the field's
/// only extrema and the Reeb graph has one minimum, one leaf per protrusion, and 2g saddles besides.
/// Tips are the local maxima of the geodesic (edge-path) distance from the source over a neighbourhood of radius
/// `tip_radius` times the largest distance.

#include <vector>

#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

struct ExtremumConstraints {
  int minimum = -1;
  std::vector<int> maxima;
};

/// @param[in] source  the minimum (e.g. one end of the farthest pair)
ExtremumConstraints protrusion_extrema(const SurfaceGraph& graph, int source, double tip_radius = 0.1);

}  // namespace genusmap
