// Rim bands (fit_rims) on curves whose answer is known: wavy closed curves about a centre, drawn with different
// vertex counts, so that each rim's vertices must land on the other's arcs, not on its vertices.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/morph/rim_warp.h"
#include "genusmap/sphere/sphere_metrics.h"
#include "test_support.h"

namespace genusmap::test {
namespace {

/// Angular distance from x to the closed chain of great-circle arcs.
double off_chain(const std::vector<Eigen::Vector3d>& chain, const Eigen::Vector3d& x) {
  double best = M_PI;
  for (size_t k = 0; k < chain.size(); ++k) {
    const Eigen::Vector3d& p = chain[k];
    const Eigen::Vector3d& q = chain[(k + 1) % chain.size()];
    const Eigen::Vector3d n = p.cross(q).normalized();
    const Eigen::Vector3d foot = (x - x.dot(n) * n).normalized();
    const bool within = p.cross(foot).dot(n) >= 0.0 && foot.cross(q).dot(n) >= 0.0;
    const double to_arc = within ? std::asin(std::min(1.0, std::abs(x.dot(n)))) : M_PI;
    best = std::min({best, to_arc, std::acos(std::min(1.0, x.dot(p)))});
  }
  return best;
}

const Eigen::Vector3d kCentre = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();

RimCurves wavy_pair() {
  RimCurves rim;
  rim.first = polar_curve(kCentre, 41, [](double t) { return 0.30 + 0.06 * std::sin(3.0 * t); });
  rim.second = polar_curve(
      kCentre, 57, [](double t) { return 0.36 + 0.05 * std::cos(2.0 * t); }, true);
  rim.centre = kCentre;
  return rim;
}

TEST(RimWarp, CarriesEachRimOntoItsPartnerAndIsABijectionThatEndsAtItsBand) {
  const RimCurves rim = wavy_pair();
  const RimFit fit = fit_rims({rim}, {});
  ASSERT_EQ(fit.bands.size(), 1u);
  EXPECT_EQ(fit.skipped[0], "");
  const RimBand& band = fit.bands[0];
  double first_off = 0.0, second_off = 0.0;
  for (const Eigen::Vector3d& p : rim.first) first_off = std::max(first_off, off_chain(rim.second, band.forward(p)));
  for (const Eigen::Vector3d& q : rim.second) second_off = std::max(second_off, off_chain(rim.first, band.inverse(q)));
  EXPECT_LT(first_off, 1e-12);
  EXPECT_LT(second_off, 1e-12);
  // inverse undoes forward, the map is the identity beyond twice the farther rim, and a fine sphere warped by it
  // keeps every triangle positive
  RowMatrixX3d V;
  RowMatrixX3i F;
  icosahedron_sphere(5, V, F);
  RowMatrixX3d warped(V.rows(), 3);
  double round_trip = 0.0, moved_far = 0.0, moved = 0.0;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = V.row(v).transpose(), q = band.forward(p);
    warped.row(v) = q.transpose();
    round_trip = std::max(round_trip, (band.inverse(q) - p).norm());
    const double r = std::acos(std::min(1.0, p.dot(kCentre)));
    if (r > 2.0 * 0.41 + 1e-9) moved_far = std::max(moved_far, (q - p).norm());
    moved = std::max(moved, (q - p).norm());
  }
  EXPECT_LT(round_trip, 1e-12);
  EXPECT_EQ(moved_far, 0.0);
  EXPECT_GT(moved, 0.03);  // it does move the inside of the band
  EXPECT_TRUE(certify_sphere_map(F, warped).bijective());
}

TEST(RimWarp, LeavesFixedPointsAndOtherRimsWhereTheyAre) {
  const RimCurves rim = wavy_pair();
  // a landmark just outside the rims, and a second rim pair near the first
  const Eigen::Vector3d landmark = polar_point(kCentre, 0.5, 1.0);
  RimCurves other;
  const Eigen::Vector3d elsewhere = polar_point(kCentre, 1.05, 2.5).normalized();
  other.first = polar_curve(elsewhere, 30, [](double) { return 0.2; });
  other.second = polar_curve(elsewhere, 30, [](double t) { return 0.22 + 0.02 * std::sin(t); });
  const RimFit fit = fit_rims({rim, other}, {landmark});
  ASSERT_EQ(fit.bands.size(), 2u);
  for (const RimBand& band : fit.bands) {
    EXPECT_LT((band.forward(landmark) - landmark).norm(), 1e-10);
  }
  // each band leaves the other pair's rims as they are
  for (const Eigen::Vector3d& p : other.first) EXPECT_LT((fit.bands[0].forward(p) - p).norm(), 1e-10);
  for (const Eigen::Vector3d& p : rim.second) EXPECT_LT((fit.bands[1].forward(p) - p).norm(), 1e-10);
  // and still carries its own first rim onto its second
  double off = 0.0;
  for (const Eigen::Vector3d& p : other.first) off = std::max(off, off_chain(other.second, fit.bands[1].forward(p)));
  EXPECT_LT(off, 1e-12);
}

/// A closed curve about c with a spike towards theta = 0, its points crowded along the spike (`crowd` of them within
/// 0.4 of its axis, `spread` over the whole turn): their mean direction lies inside the narrow spike, from where the
/// curve is no star, while from c it is one.
std::vector<Eigen::Vector3d> spike(const Eigen::Vector3d& c, int crowd, int spread, double scale) {
  std::vector<std::pair<double, double>> polar;  // (theta, r)
  auto r = [&](double t) { return scale * (0.1 + 0.3 * std::exp(-(t / 0.25) * (t / 0.25))); };
  for (int k = 0; k < spread; ++k) {
    const double t = -M_PI + 2.0 * M_PI * (k + 0.5) / spread;
    if (std::abs(t) >= 0.4) polar.push_back({t, r(t)});
  }
  for (int k = 0; k < crowd; ++k) {
    const double t = -0.4 + 0.8 * (k + 0.5) / crowd;
    polar.push_back({t, r(t)});
  }
  std::sort(polar.begin(), polar.end());
  std::vector<Eigen::Vector3d> out;
  for (const auto& [t, radius] : polar) out.push_back(polar_point(c, radius, t));
  return out;
}

TEST(RimWarp, CentresABandInTheRimsCommonStarKernelWhenTheirMeanDirectionsSeeNoStar) {
  RimCurves rim;  // no centre given
  rim.first = spike(kCentre, 60, 30, 1.0);
  rim.second = spike(kCentre, 45, 37, 1.15);
  std::reverse(rim.second.begin(), rim.second.end());  // clockwise: either way round
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : rim.first) mean += p;
  const RimFit fit = fit_rims({rim}, {});
  ASSERT_EQ(fit.bands.size(), 1u) << fit.skipped[0];
  const RimBand& band = fit.bands[0];
  EXPECT_GT(std::acos(std::min(1.0, band.centre.dot(mean.normalized()))), 0.05);  // not the mean direction
  double off = 0.0;
  for (const Eigen::Vector3d& p : rim.first) off = std::max(off, off_chain(rim.second, band.forward(p)));
  EXPECT_LT(off, 1e-12);
  RowMatrixX3d V;
  RowMatrixX3i F;
  icosahedron_sphere(5, V, F);
  RowMatrixX3d warped(V.rows(), 3);
  for (Eigen::Index v = 0; v < V.rows(); ++v) warped.row(v) = band.forward(V.row(v).transpose()).transpose();
  EXPECT_TRUE(certify_sphere_map(F, warped).bijective());
}

TEST(RimWarp, LeavesARimThatIsNoStarUnwarpedAndSaysWhy) {
  RimCurves rim = wavy_pair();
  // a rim that doubles back: the directions from the centre run backwards over three of its points
  rim.first[10] = polar_point(kCentre, 0.3, 2.0 * M_PI * 14 / 41 + 0.1);
  const RimFit fit = fit_rims({rim, wavy_pair()}, {});
  EXPECT_EQ(fit.skipped[0], "a rim that is not star-shaped about its cap's centre");
  // the same pair drawn well would be warped, but the unwarped rim lies between its rims, where a band moves it
  EXPECT_EQ(fit.bands.size(), 0u);
  EXPECT_EQ(fit.skipped[1], "a landmark or another rim lies between the rims");
}

}  // namespace
}  // namespace genusmap::test
