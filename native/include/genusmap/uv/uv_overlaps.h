#pragma once
/// @file uv_overlaps.h
/// Global overlap checks of UV charts: pairs of UV triangles of one chart whose interiors intersect, and whether a
/// chart's boundary polygon crosses itself. A chart without flipped triangles whose boundary is a simple polygon is a
/// bijection onto the polygon's interior, so the boundary test is the cheap global check used during refinement.
/// Both use a uniform grid over bounding boxes (expected linear time).

#include <cstdint>
#include <vector>

#include "genusmap/common/types.h"

namespace genusmap {

/// Per-corner UVs: row t holds (u0, v0, u1, v1, u2, v2) of triangle t.
using CornerUV = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;

struct OverlapCount {
  std::int64_t pairs = 0;  ///< pairs of triangles of the same chart whose interiors intersect
  bool capped = false;     ///< the pair-test budget ran out (a collapsed chart): `pairs` is a lower bound
};

/// @param[in] uv  per-corner UVs; chart  per triangle: its chart (-1: ignored)
/// Triangles with (numerically) zero UV area are ignored (they count as flipped in the metrics). Triangles that only
/// touch along an edge or at a vertex do not overlap.
OverlapCount count_uv_overlaps(const Eigen::Ref<const CornerUV>& uv, const VectorXi& chart,
                               std::int64_t max_pair_tests = 200000000);

/// @param[in] uv  per-vertex UVs; loop  a closed boundary loop (vertex indices into uv)
/// @return true if two edges of the loop that share no vertex intersect, or two edges sharing one vertex overlap
///         along a segment
bool boundary_self_intersects(const Eigen::Ref<const RowMatrixX2d>& uv, const std::vector<int>& loop);
/// @param[in] F  a disk's triangles; uv  per-vertex UVs; loop  its boundary loop
/// @return true if no triangle is flipped or collapsed (strictly positive UV area) and the boundary polygon is
///         simple: then the map is a bijection onto the polygon's inside (its degree is the boundary's winding
///         number, 1, so no point is covered twice) and no two triangles overlap. Linear time.
bool is_bijective_disk_map(const Eigen::Ref<const RowMatrixX3i>& F, const Eigen::Ref<const RowMatrixX2d>& uv,
                           const std::vector<int>& loop);

}  // namespace genusmap
