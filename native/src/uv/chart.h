#pragma once
// Internal to the uv module: one chart of unwrap's cut working surface as its own arrays, and the per-chart measures
// unwrap's stages share.

#include <vector>

#include "genusmap/common/types.h"

namespace genusmap::uv_internal {

// One chart of the cut working surface. Cutting keeps the faces in order, so a chart's faces are working faces; its
// vertices are copies of working vertices (a seam vertex has one copy per side).
struct Chart {
  RowMatrixX3d V;
  RowMatrixX3i F;
  std::vector<int> work_vertex;  // per local vertex: the working surface's vertex
  std::vector<int> cut_face;     // per local face: the working (and cut) face
};

// Triangles of F whose UV area is not strictly positive.
int count_flips(const Eigen::Ref<const RowMatrixX3i>& F, const RowMatrixX2d& uv);

// Scales a chart's map so its UV area is its 3D area and centres it at the origin.
void normalise(const Chart& c, RowMatrixX2d& uv);

// The map scaled so its UV area is the chart's 3D area (the symmetric Dirichlet energy is not scale invariant).
RowMatrixX2d scaled_to_area(const Chart& c, const RowMatrixX2d& uv);

}  // namespace genusmap::uv_internal
