#pragma once
/// @file polygon_numbering.h
/// Findings and messages in the user's polygon numbering. The library numbers faces by input triangle; when those
/// triangles come from the user's polygons (Blender's loop triangles, a file's triangulated polygons), a message must
/// name the polygon the user can find, not a triangle of it.

#include <cstdint>
#include <limits>
#include <string>

#include "genusmap/common/findings.h"
#include "genusmap/common/types.h"

namespace genusmap {

/// Throws std::invalid_argument unless `tri_polygon` has one entry per input triangle (`triangles`) and each is a
/// polygon index in [0, largest] (the user's numbering, e.g. of a whole object's polygons when only some are given;
/// a caller that numbers polygons of its own after the user's leaves room for them), naming the first that is not.
void check_tri_polygon(const VectorXi& tri_polygon, Eigen::Index triangles,
                       std::int64_t largest = std::numeric_limits<int>::max());

/// @param[in] message  a library message naming input triangles as "face <t>", e.g. "face 27 (3, 4, 9) has zero area"
/// @param[in] tri_polygon  #input triangles: the user's polygon of each triangle
/// @return the message with every "face <t>" read as "polygon <tri_polygon[t]>" ("face 27 (3, 4, 9)" becomes
///         "polygon 5 (triangle 3, 4, 9)": the vertices are the triangle's) and "face(s)" as "triangle(s)" (counts
///         stay counts of triangles). A number outside tri_polygon is left as it is.
std::string polygon_wording(const std::string& message, const VectorXi& tri_polygon);

/// Rewords every finding with polygon_wording; a finding whose message names its example as "face <example>" (an
/// input triangle) gets the polygon's index as its example.
void number_findings_by_polygon(Findings& findings, const VectorXi& tri_polygon);

}  // namespace genusmap
