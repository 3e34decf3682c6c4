#pragma once
// Internal to the uv module: unwrap's cone stage for one disk chart. Distortion cones (distortion_cones.h) are placed
// where a conformal map of the chart would stretch most and joined to its boundary; the seams are kept if the chart
// cut along them has a conformal map verified bijective, the map the refinement then starts from, or, for the
// automatic method where the first greedy set has none, that set unverified (its refinement starts from a circle map).

#include <array>
#include <string>
#include <vector>

#include "chart.h"
#include "genusmap/common/stopwatch.h"
#include "genusmap/cut/cut_open.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/uv/unwrap.h"

namespace genusmap::uv_internal {

struct ConedChart {
  std::vector<int> cones;                 // chart vertices that are cones (empty: the chart keeps no cone)
  std::vector<std::array<int, 2>> seams;  // chart vertex pairs of the paths joining them to the boundary
  CutMesh cut;                            // the chart cut along the seams (the same faces, in order)
  SurfaceGraph graph;                     // of `cut`
  std::vector<std::vector<int>> loops;    // of `cut`: one loop
  RowMatrixX2d start_uv;                  // the verified bijective map of `cut` for the options' method
  std::string start_name;                 // which map that is (automatic method)
  bool unverified = false;                // no conformal map of `cut` is bijective: start_uv is empty
};

// @param[in] c  a disk chart; g  its graph; loop  its boundary loop
// @param[in] blocked  per edge of g: no seam may use it (cone faces, polygon diagonals)
// Cones are added (ConePlacer) until the predicted scale is within options.cones.max_scale or the budget max_cones
// is used; a candidate whose cut chart does not map bijectively is replaced by the next candidate (at most
// max_rejected times). Where the first greedy set does not, the automatic method keeps it, unverified.
// `vertex_rank`: per chart vertex, an elimination step to order the cone prediction's factorization by (the handle
// cut's field; empty or incomplete: it orders its own). Laps "cones: place", "cones: join" and "cones: map" on `clock`.
ConedChart cone_chart(const Chart& c, const SurfaceGraph& g, const std::vector<int>& loop,
                      const std::vector<char>& blocked, const UnwrapOptions& options,
                      const std::vector<int>& vertex_rank, Stopwatch& clock);

}  // namespace genusmap::uv_internal
