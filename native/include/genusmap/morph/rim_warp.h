#pragma once
/// @file rim_warp.h
/// Makes a sphere correspondence carry a closed curve of the first surface onto a closed curve of the second: a
/// paired handle's cap rim onto its partner's rim, so that the morph's paired caps coincide at their rims instead of
/// only at a few landmark points on them.
///
/// Each rim pair gets a band: a star-shaped region on the sphere around the caps' centre, inside which the map moves
/// points along the great circles through the centre (in polar coordinates about the centre, (r, theta) ->
/// (rho(r, theta), theta)) and outside which it is the identity. For each direction theta, rho is piecewise linear in
/// r: [0, r_a] onto [0, r_b] and [r_a, R] onto [r_b, R], with r_a and r_b where the two rims cross that direction and
/// R(theta) the band's radius there (up to twice the farther rim's, less where another band, rim or landmark is
/// near). So rho is increasing in r for every theta and the band map is a bijection of the disk by construction; the
/// first rim lands on the second at every one of either rim's vertices (the directions where r_a and r_b are taken
/// exactly; linear in theta between them). This needs both rims to be star-shaped about the centre (every direction
/// meets each once): the caps' centre or the rims' mean directions, else the deepest direction of the rims' common
/// star kernel (rims with corners, e.g. square holes', are often stars only about directions beside their means). A
/// rim pair that is a star about no direction, or a band that would reach another band or a landmark, is left
/// unwarped.

#include <string>
#include <vector>

#include "genusmap/common/types.h"

namespace genusmap {

/// One band's radial map. Default-constructed: no band.
struct RimBand {
  Eigen::Vector3d centre = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX(), e2 = Eigen::Vector3d::UnitY();  ///< tangent frame at the centre
  std::vector<double> angle;  ///< increasing directions in [0, 2 pi): both rims' vertices'
  std::vector<double> from;   ///< per direction: the first rim's radius (radians from the centre)
  std::vector<double> to;     ///< per direction: the second rim's radius
  std::vector<double> outer;  ///< per direction: the band's radius, the identity from there out

  Eigen::Vector3d forward(const Eigen::Vector3d& x) const;
  Eigen::Vector3d inverse(const Eigen::Vector3d& y) const;
  /// Sets the band's radius in every direction `share` of the farther rim's radius past it.
  void reach(double share);
};

/// A rim of the first surface and its partner, as closed chains of unit-sphere points in one frame (the first's
/// after its warp, the second's turned back by the alignment), and the centre both caps share.
struct RimCurves {
  std::vector<Eigen::Vector3d> first, second;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< zero: none given (see fit_rims for the others tried)
};

struct RimFit {
  std::vector<RimBand> bands;        ///< one per rim that could be warped
  std::vector<std::string> skipped;  ///< per rim left unwarped: why ("" for a warped one), in the order given
};

/// Bands for the rims: disjoint, leaving `fixed` (points that must not move: landmarks) and the other rims where they
/// are, each reaching past both of its rims by a margin.
RimFit fit_rims(const std::vector<RimCurves>& rims, const std::vector<Eigen::Vector3d>& fixed);

}  // namespace genusmap
