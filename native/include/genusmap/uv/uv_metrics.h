#pragma once
/// @file uv_metrics.h
/// Distortion of a UV map, as defined in DESIGN.md and shared by tests, benchmarks and the add-on's report. Per
/// triangle, J is the Jacobian from the triangle's own plane to UV with singular values s1 >= s2, after each chart's
/// UVs are scaled so its UV area equals its 3D area. Area-weighted over every triangle with a non-zero UV area (a
/// flipped one with the singular values of its mirror image, so flips do not hide their distortion): quasi-conformal
/// distortion s1/s2 (mean, max), symmetric Dirichlet s1^2 + s2^2 + s1^-2 + s2^-2 (4 for an isometry) and Sander's L2
/// stretch of the inverse map sqrt(sum A (s1^-2 + s2^-2)/2 / sum A) (1 for an isometry). Flipped triangles (det J <= 0)
/// are counted; overlaps are pairs of triangles of one chart whose interiors meet.
/// A degenerate triangle (UV area <= 1e-14 times its 3D area after the chart's scaling: collapsed to a point or a
/// segment) has no finite distortion: it is counted in `degenerate` and in `flipped` (det J <= 0), and any degenerate
/// triangle makes quasi_conformal_mean/max, symmetric_dirichlet and l2_stretch infinite, so a collapsed map never
/// reads as a good one. A 3D triangle of numerically zero area (at most 1e-12 of the mean, as the refinement's energy
/// counts it) has no shape to keep: it is left out of the distortion and counted flipped only if its UV image is
/// reversed. All metrics are invariant under scaling the UVs or the 3D positions (both are brought to a
/// unit frame before any determinant is taken); `area` is in the units of V.

#include <cstdint>
#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/uv/uv_overlaps.h"

namespace genusmap {

struct UVMetrics {
  std::int64_t triangles = 0;   ///< triangles measured (with a chart and a 3D area above zero-area)
  std::int64_t flipped = 0;     ///< det J <= 0 (degenerate triangles included)
  std::int64_t degenerate = 0;  ///< UV area numerically zero: infinitely distorted (also counted in flipped)
  std::int64_t overlaps = 0;    ///< see count_uv_overlaps
  bool overlaps_capped = false;
  double quasi_conformal_mean = 0.0;
  double quasi_conformal_max = 0.0;
  double symmetric_dirichlet = 0.0;
  double l2_stretch = 0.0;
  double area = 0.0;  ///< 3D area measured, in the units of V
  int charts = 0;
  std::vector<std::int64_t> flipped_per_chart;  ///< per chart (0 .. charts-1): its part of `flipped`
};

/// UVs of each triangle's corners from per-vertex UVs.
CornerUV corner_uv(const Eigen::Ref<const RowMatrixX3i>& F, const Eigen::Ref<const RowMatrixX2d>& uv);

/// Charts of a per-corner UV array: triangles are joined across an edge (the same two vertices of F) when both share
/// the edge's UVs at both ends (within 1e-6 of the UV extent, for float32 UVs read from Blender).
/// @return per triangle its chart, numbered 0.. by first triangle; `count` receives the number of charts
VectorXi uv_charts(const Eigen::Ref<const RowMatrixX3i>& F, const Eigen::Ref<const CornerUV>& uv, int& count);

/// @param[in] V, F  the triangles in 3D; uv  their corner UVs; chart  per triangle (-1: not measured)
/// @param[in] overlaps  also count overlapping pairs (the expensive part)
UVMetrics uv_metrics(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                     const Eigen::Ref<const CornerUV>& uv, const VectorXi& chart, bool overlaps = true);

}  // namespace genusmap
