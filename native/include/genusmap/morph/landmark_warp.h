#pragma once
/// @file landmark_warp.h
/// Makes a sphere correspondence meet user landmarks: pairs (vertex of the first surface, vertex of the second) that
/// must end up at the same sphere point, so that the morph carries each source landmark onto its partner.
///
/// The correspondence becomes p -> rotation * W(p), with W a bijection of the sphere built for the landmarks: first
/// the rotation that best carries the landmarks onto their partners (Kabsch; the shortest turn for one landmark),
/// then the flow of smooth fields of small rotations, one Gaussian bump per landmark (its width three quarters of
/// the chord to the nearest other landmark: wide enough to spread the motion over the sphere, which the common mesh
/// then needs fewer vertices to follow, narrow enough for a well-conditioned interpolation),
/// solved so that each step moves every landmark the same fraction of its way along its great circle. A step is
/// short enough that its field's Lipschitz bound L stays below 1/2, which makes the step injective on the sphere
/// (|S(x) - S(y)| >= (1 - L)|x - y|), so W is a bijection by construction, whatever the triangles of either mesh look
/// like (a warp of the mesh's own vertices would have to keep every long, thin chordal triangle positive). The last
/// step carries the landmarks onto their partners exactly; the inverse of each step is a fixed-point iteration
/// (a contraction for L < 1/2).

#include <array>
#include <string>
#include <vector>

#include "genusmap/morph/rim_warp.h"
#include "genusmap/morph/sphere_locator.h"

namespace genusmap {

/// A bijection of the unit sphere: a rotation, radial maps in disjoint bands before the flow (`pre_bands`), a
/// sequence of flow steps x -> exp(omega(x)) x, omega a sum of Gaussian bumps, then radial maps in disjoint bands
/// after it (`bands`; fit_rims). Each part is a bijection, so their composition is. Default-constructed: the
/// identity.
class SphereWarp {
 public:
  struct Step {
    std::vector<Eigen::Vector3d> centres;
    std::vector<double> width2;                 ///< 2 sigma^2 per bump
    std::vector<Eigen::Vector3d> coefficients;  ///< rotation vector per bump
    Eigen::Vector3d field(const Eigen::Vector3d& x) const;
    double lipschitz() const;  ///< a bound on |omega(x) - omega(y)| / |x - y|
  };

  Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();
  std::vector<RimBand> pre_bands;
  std::vector<Step> steps;
  std::vector<RimBand> bands;

  Eigen::Vector3d forward(const Eigen::Vector3d& p) const;
  Eigen::Vector3d inverse(const Eigen::Vector3d& q) const;
  /// The flow steps alone, and their inverse (x after the turn and the pre-flow bands).
  Eigen::Vector3d flow(const Eigen::Vector3d& x) const;
  Eigen::Vector3d unflow(const Eigen::Vector3d& y) const;
  bool is_identity() const { return steps.empty() && bands.empty() && pre_bands.empty() && turn.isIdentity(0.0); }
};

struct LandmarkWarpOptions {
  int max_steps = 2000;  ///< flow steps before giving up (landmarks far out of order need many short ones)
};

struct LandmarkWarp {
  SphereWarp warp;
  double largest_move = 0.0;   ///< the longest way a landmark flowed after the turn (radians)
  double worst_inverse = 0.0;  ///< largest |inverse(forward(p)) - p| over the landmarks (a check on the inverse)
};

/// @param[in] a, b       closed genus-0 surfaces with certified sphere maps
/// @param[in] rotation   sphere of a -> sphere of b (align_spheres)
/// @param[in] landmarks  (row of a, row of b) pairs; no row twice on either side
/// @return W with rotation * W(sphere of a's landmark) = sphere of b's partner (to rounding).
/// Throws std::invalid_argument for landmarks it cannot meet: a row out of range or used twice, two landmarks at
/// one sphere point, or so far out of order that the step budget runs out.
LandmarkWarp warp_to_landmarks(const MappedSurface& a, const MappedSurface& b, const Eigen::Matrix3d& rotation,
                               const std::vector<std::array<int, 2>>& landmarks,
                               const LandmarkWarpOptions& options = {});

/// A rim of a (rows of a, a closed chain) and its partner rim of b, with the row of b at their caps' shared centre
/// (-1: none; the band is then centred on the rim's mean direction).
struct RimRows {
  std::vector<int> a, b;
  int b_centre = -1;
};

/// Adds radial bands (fit_rims) to `warp` so that rotation * warp carries each rim of a onto its partner rim of b,
/// leaving the landmarks (as warp_to_landmarks met them) where they are: after the flow where both rims are stars
/// there about a common direction, else before it, between the rim of a and the rim of b taken back through the
/// flow (the flow can bend a rim into no star, while its partner taken back is one; the rim then meets its partner
/// exactly at the partner's vertices, and between them within the flow's bend of its arcs).
/// @return per rim, why it was left unwarped ("" for a warped one)
/// Throws std::invalid_argument for a row out of range.
std::vector<std::string> warp_rims(const MappedSurface& a, const MappedSurface& b, const Eigen::Matrix3d& rotation,
                                   const std::vector<RimRows>& rims, const std::vector<std::array<int, 2>>& landmarks,
                                   SphereWarp& warp);

}  // namespace genusmap
