#pragma once
/// @file pack_charts.h
/// A simple native packer for use outside Blender (inside Blender, Blender's own packer is used): every chart is
/// turned so its principal axis is horizontal, its bounding box padded by the margin, the boxes are placed on shelves
/// in order of decreasing height, and the layout is scaled uniformly into the unit square, so all charts keep one
/// texel density.

#include "genusmap/common/types.h"

namespace genusmap {

/// @param[in,out] uv  per vertex UVs of all charts (each chart already at its final relative scale)
/// @param[in] F  faces over those vertices; vertex_chart  per vertex its chart (-1: not packed)
/// @param[in] margin  gap around each chart as a fraction of the unit square's side
/// @return packing efficiency: the UV area of the charts over the area of the unit square
double pack_charts(RowMatrixX2d& uv, const Eigen::Ref<const RowMatrixX3i>& F, const VectorXi& vertex_chart,
                   double margin);

}  // namespace genusmap
