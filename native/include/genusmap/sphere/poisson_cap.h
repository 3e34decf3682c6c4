#pragma once
/// @file poisson_cap.h
/// A cap fitted into a hole by Poisson stitching (Lee et al., after Yu et al. 2004): a template disk with the hole's
/// vertices as its rim is lifted into a dome whose rim slope follows the directions the caller asks the cap to leave
/// the rim in; its gradient field is the guidance, and the cap's positions solve the Poisson equation of that field
/// with the rim fixed on the hole's vertices (cotangent Laplacian of the template, CHOLMOD).
/// Two templates: the hole's own outline, projected on the plane of its vector area and filled at its spacing
/// (triangulate_polygon), wherever that projection is a simple polygon: the cap is then a height field over that
/// plane and cannot fold, however long or bent the hole (the rims of a fine mesh's narrow strips are many times
/// longer than wide). Or a round template (disk_cap) with the hole's arc-length spacing, placed by the similarity that
/// best fits its rim to the hole, where what the similarity cannot fit spreads over the cap: smooth rings that follow
/// a round hole, but folding over one much longer than wide or bent out of its plane. Deviation: Yu et al. rotate the
/// guidance field per triangle by transforms interpolated from the boundary; here the template is either the outline
/// itself or one similarity fits it.

#include <array>
#include <vector>

#include "genusmap/common/types.h"

namespace genusmap {

/// The cap's template (see the file comment).
enum class CapTemplate { outline, round };

struct PoissonCap {
  RowMatrixX3d positions;  ///< the template's vertices: the hole's (in the order given) first, then the interior
  RowMatrixX3i faces;      ///< oriented like a counter-clockwise run of the rim
  int boundary = 0;
  double bulge = 0.0;  ///< dome height over the fitted radius, signed along the rim's vector area (0: flat)
};

/// @param[in] rim        the hole's vertex positions, in the order the cap's faces run its edges
/// @param[in] departure  per rim vertex, the direction the cap should leave it in (unit; zero: no preference): the
///                       dome's height is set so that its rim slope is the mean slope of these over the rim's plane
///                       (to either side), at most that of a hemisphere
/// @param[in] max_apex   the dome's apex height at most (surface units); 0 gives a flat Poisson membrane
/// @param[in] dome_scale the height the departures ask for is scaled by this (1: as asked, 0: flat)
/// @param[in] shape      the template: the hole's outline where its projection is simple (else the round one), or
///                       the round one
PoissonCap poisson_cap(const Eigen::Ref<const RowMatrixX3d>& rim, const Eigen::Ref<const RowMatrixX3d>& departure,
                       double max_apex, double dome_scale = 1.0, CapTemplate shape = CapTemplate::outline);

}  // namespace genusmap
