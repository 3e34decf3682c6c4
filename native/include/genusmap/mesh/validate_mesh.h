#pragma once
/// @file validate_mesh.h
/// Validation of triangle arrays before any mesh is built: the hard errors (empty input, non-finite coordinates,
/// out-of-range indices) and the per-face problems (repeated vertices, duplicates, zero area, unreferenced vertices)
/// that are either repaired and reported or, in strict mode, refused.

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "genusmap/common/findings.h"
#include "genusmap/common/types.h"

namespace genusmap {

struct ValidationOptions {
  bool strict = false;                 ///< true: every per-face problem throws instead of being repaired/reported
  double zero_area_tolerance = 1e-14;  ///< zero-area face: area < tolerance * (its longest edge)^2
};

/// Throws std::invalid_argument naming the first problem: no vertices, no faces, a face index outside [0, #V), or a
/// non-finite coordinate (of any vertex, or with `used_only` of a vertex some face uses: one no face uses takes no
/// part in the surface, and build_mesh reports it as unreferenced).
/// @param[in] V  #V by 3 vertex positions
/// @param[in] F  #F by 3 vertex indices
void check_mesh_arrays(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                       bool used_only = false);

/// Keeps the faces that can take part in a surface: drops faces that repeat a vertex and exact duplicates of an
/// earlier face (same vertex set), reports zero-area faces and unreferenced vertices as warnings.
/// @param[in] V  #V by 3 vertex positions (already checked by check_mesh_arrays)
/// @param[in] F  #F by 3 vertex indices (possibly remapped by welding; indices refer to V)
/// @param[in] unreferenced_F  faces used to count unreferenced vertices (the user's faces before welding)
/// @return the indices into F of the faces kept, in order. Throws std::invalid_argument when none is left, or in
///         strict mode at the first problem.
VectorXi select_valid_faces(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                            const Eigen::Ref<const RowMatrixX3i>& unreferenced_F, const ValidationOptions& options,
                            Findings& findings);

/// True when the triangles F have no surface: their total area is at most `tolerance` times the squared diagonal of
/// the bounding box of the vertices they use (collinear or coincident vertices), at any scale.
/// @param[in] V  #V by 3 finite positions; F  #F by 3 indices into V
bool zero_area_surface(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                       double tolerance = 1e-14);

/// The axis-aligned bounding box (lo, hi) of the vertices the faces F use (a vertex no face uses has no say: it may lie
/// anywhere, or be non-finite); lo = +inf, hi = -inf when F has no faces.
std::pair<Eigen::RowVector3d, Eigen::RowVector3d> face_vertex_bounds(const Eigen::Ref<const RowMatrixX3d>& V,
                                                                     const Eigen::Ref<const RowMatrixX3i>& F);

/// Per vertex (vertex_count of them): 1 if some face of F uses it.
std::vector<char> used_vertices(Eigen::Index vertex_count, const Eigen::Ref<const RowMatrixX3i>& F);

/// Length of the diagonal of the axis-aligned bounding box of the vertices the faces F use (0 for a single point).
double bounding_box_diagonal(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F);

}  // namespace genusmap
