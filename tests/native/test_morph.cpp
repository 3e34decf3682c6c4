// The morph module's correspondence on shapes whose answer is known: spheres of subdivided polyhedra (certified
// maps by construction) carrying a lumpy, asymmetric surface; a rotated copy must be found rotated back, and the
// common mesh of two different triangulations must trace the first exactly and the second within its tolerance.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <utility>

#include "genusmap/common/types.h"
#include "genusmap/morph/common_mesh.h"
#include "genusmap/morph/landmark_warp.h"
#include "genusmap/morph/part_pairing.h"
#include "genusmap/morph/rim_warp.h"
#include "genusmap/morph/sphere_alignment.h"
#include "genusmap/morph/sphere_locator.h"
#include "test_support.h"

namespace genusmap::test {
namespace {

/// A lumpy, asymmetric star-shaped surface over the sphere: no rotation maps it onto itself.
Eigen::Vector3d lumpy(const Eigen::Vector3d& p) {
  const double r = 1.0 + 0.35 * p.x() + 0.2 * p.y() * p.y() + 0.25 * std::max(0.0, p.z()) * p.x() +
                   0.15 * std::sin(3.0 * p.y() + 1.0);
  return Eigen::Vector3d(2.0 * p.x(), p.y(), 0.7 * p.z()) * r;
}

MappedSurface lumpy_surface(const RowMatrixX3d& sphere, const RowMatrixX3i& faces) {
  MappedSurface s{sphere, faces, sphere};
  for (Eigen::Index v = 0; v < sphere.rows(); ++v) s.surface.row(v) = lumpy(sphere.row(v).transpose());
  return s;
}

/// The lumpy surface over a subdivided octahedron's or icosahedron's sphere (two different triangulations).
MappedSurface lumpy_octahedron(int levels) {
  RowMatrixX3d P;
  RowMatrixX3i F;
  octahedron_sphere(levels, P, F);
  return lumpy_surface(P, F);
}

MappedSurface lumpy_icosahedron(int levels) {
  RowMatrixX3d P;
  RowMatrixX3i F;
  icosahedron_sphere(levels, P, F);
  return lumpy_surface(P, F);
}

Eigen::Matrix3d turn(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

TEST(SphereLocator, FindsTheTriangleTheRayPassesThrough) {
  RowMatrixX3d P;
  RowMatrixX3i F;
  icosahedron_sphere(2, P, F);
  const SphereLocator locator(F, P);
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
    const SphereLocation l = locator.locate(d);
    ASSERT_GE(l.face, 0);
    EXPECT_GE(l.weights.minCoeff(), 0.0);
    EXPECT_NEAR(l.weights.sum(), 1.0, 1e-12);
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) p += l.weights[k] * P.row(F(l.face, k)).transpose();
    EXPECT_LT(p.normalized().cross(d).norm(), 1e-12) << "the barycentric point is not on the ray";
  }
}

TEST(SphereAlignment, FindsTheRotationOfATurnedCopy) {
  RowMatrixX3d P;
  RowMatrixX3i F;
  octahedron_sphere(4, P, F);
  const MappedSurface a = lumpy_surface(P, F);
  // b: the same shape turned in space by Q and mapped with its sphere turned by R; a's p pairs with b's R p
  const Eigen::Matrix3d Q = turn(0.9, {1, 2, 3}), R = turn(2.1, {-2, 1, 0.5});
  MappedSurface b = a;
  for (Eigen::Index v = 0; v < P.rows(); ++v) {
    b.surface.row(v) = (Q * a.surface.row(v).transpose()).transpose() + Eigen::RowVector3d(40.0, -3.0, 7.0);
    b.sphere.row(v) = (R * P.row(v).transpose()).transpose();
  }
  const SphereAlignment found = align_spheres(a, b);
  EXPECT_LT((found.rotation - R).norm(), 0.05) << "found\n" << found.rotation << "\nexpected\n" << R;
  EXPECT_LT((found.shape_turn - Q).norm(), 0.05);
  EXPECT_LT(found.residual, 0.02);
}

TEST(CommonMesh, TracesTheFirstSurfaceExactlyAndTheSecondWithinTheTolerance) {
  const MappedSurface a = lumpy_octahedron(3), b = lumpy_icosahedron(2);
  const Eigen::Matrix3d R = turn(0.3, {0, 1, 1});
  CommonMeshOptions options;
  options.tolerance = 0.002;
  const CommonMesh c = common_mesh(a, b, R, options);
  EXPECT_TRUE(c.certificate.bijective());
  EXPECT_EQ(c.faces.rows(), 2 * c.sphere.rows() - 4);  // a closed genus-0 triangulation
  EXPECT_EQ(c.inserted + c.merged + c.skipped, b.sphere.rows());
  EXPECT_GT(c.refined, 0);

  // every vertex of the second surface is a vertex of the common mesh, at its own position
  std::vector<int> seen(static_cast<size_t>(b.sphere.rows()), 0);
  for (Eigen::Index v = 0; v < c.sphere.rows(); ++v)
    if (c.target_vertex[v] >= 0) {
      ++seen[static_cast<size_t>(c.target_vertex[v])];
      EXPECT_EQ((c.target.row(v) - b.surface.row(c.target_vertex[v])).norm(), 0.0);
    }
  int missing = 0;
  for (int s : seen) missing += s == 0;
  EXPECT_EQ(missing, c.skipped);

  // source positions lie on the first surface: at points of its triangles, found by the locator
  const SphereLocator locate_a(a.faces, a.sphere), locate_b(b.faces, b.sphere);
  double source_error = 0.0, target_error = 0.0;
  for (Eigen::Index v = 0; v < c.sphere.rows(); ++v) {
    const Eigen::Vector3d p = c.sphere.row(v).transpose();
    source_error = std::max(source_error, (locate_a.surface_point(a.surface, p) - c.source.row(v).transpose()).norm());
  }
  // the target chords at edge midpoints: within the tolerance of the second surface
  const double diagonal = (b.surface.colwise().maxCoeff() - b.surface.colwise().minCoeff()).norm();
  for (Eigen::Index f = 0; f < c.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int u = c.faces(f, k), w = c.faces(f, (k + 1) % 3);
      const Eigen::Vector3d mid = (c.sphere.row(u) + c.sphere.row(w)).normalized().transpose();
      const Eigen::Vector3d chord = 0.5 * (c.target.row(u) + c.target.row(w)).transpose();
      target_error = std::max(target_error, (locate_b.surface_point(b.surface, R * mid) - chord).norm());
    }
  EXPECT_LT(source_error, 1e-12);
  EXPECT_LT(target_error, options.tolerance * diagonal * 1.0001);

  // each common triangle lies in the first surface's triangle it names: its centre's sphere point is there
  ASSERT_EQ(c.source_face.size(), c.faces.rows());
  for (Eigen::Index f = 0; f < c.faces.rows(); ++f) {
    const Eigen::Vector3d centre =
        (c.sphere.row(c.faces(f, 0)) + c.sphere.row(c.faces(f, 1)) + c.sphere.row(c.faces(f, 2)))
            .normalized()
            .transpose();
    EXPECT_EQ(locate_a.locate(centre).face, c.source_face[f]) << f;
  }
}

TEST(PairByCost, FindsTheCheapestAssignmentAndLeavesFarMembersUnpaired) {
  // greedy would pair (0, 0) at 0.1 and leave row 1 with column 1 at 0.9; the optimum pairs (0, 1) and (1, 0)
  Eigen::MatrixXd cost(3, 2);
  cost << 0.1, 0.2,  //
      0.15, 0.9,     //
      0.8, 0.85;
  const auto pairs = pair_by_cost(cost, 0.5);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], (std::array<int, 2>{0, 1}));
  EXPECT_EQ(pairs[1], (std::array<int, 2>{1, 0}));
  // nothing under the threshold: nothing paired; a cost matrix with no rows or columns: nothing
  EXPECT_TRUE(pair_by_cost(Eigen::MatrixXd::Constant(2, 2, 0.7), 0.5).empty());
  EXPECT_TRUE(pair_by_cost(Eigen::MatrixXd(0, 3), 0.5).empty());
  // every row paired when all can be, whatever the order: the sum is the least
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::MatrixXd square(5, 5);
  for (Eigen::Index i = 0; i < 25; ++i) square(i) = unit(random);
  const auto all = pair_by_cost(square, 2.0);
  ASSERT_EQ(all.size(), 5u);
  double sum = 0.0;
  for (const auto& p : all) sum += square(p[0], p[1]);
  std::array<int, 5> order = {0, 1, 2, 3, 4};
  double best = std::numeric_limits<double>::infinity();
  do {
    double s = 0.0;
    for (int i = 0; i < 5; ++i) s += square(i, order[static_cast<size_t>(i)]);
    best = std::min(best, s);
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_NEAR(sum, best, 1e-6);
  EXPECT_THROW(pair_by_cost(square, 0.0), std::invalid_argument);
  Eigen::MatrixXd bad = square;
  bad(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(pair_by_cost(bad, 1.0), std::invalid_argument);
}

TEST(CommonMesh, WithoutRefinementHasBothVertexSetsAndNoMore) {
  const MappedSurface a = lumpy_octahedron(2), b = lumpy_icosahedron(1);
  CommonMeshOptions options;
  options.tolerance = 0.0;
  const CommonMesh c = common_mesh(a, b, turn(0.7, {1, 0.3, 0.2}), options);
  EXPECT_TRUE(c.certificate.bijective());
  EXPECT_EQ(c.refined, 0);
  EXPECT_EQ(c.sphere.rows(), a.sphere.rows() + c.inserted);
  EXPECT_EQ(c.inserted, b.sphere.rows());  // generic positions: no point falls on a vertex
  for (Eigen::Index v = 0; v < a.sphere.rows(); ++v) EXPECT_EQ(c.source_vertex[v], v);
}

TEST(CommonMesh, APointOnAVertexOrAnEdgeMakesNoFlatTriangle) {
  // the second sphere is the first one's own vertices plus its edge midpoints: every insertion lands on a vertex or
  // an edge of the first
  RowMatrixX3d PA, PB;
  RowMatrixX3i FA, FB;
  octahedron_sphere(2, PA, FA);
  PB = PA;
  FB = FA;
  subdivide_on_sphere(PB, FB);
  CommonMeshOptions options;
  options.tolerance = 0.0;
  const CommonMesh c = common_mesh(lumpy_surface(PA, FA), lumpy_surface(PB, FB), Eigen::Matrix3d::Identity(), options);
  EXPECT_TRUE(c.certificate.bijective());
  EXPECT_EQ(c.merged, PA.rows());
  EXPECT_EQ(c.edge_splits, PB.rows() - PA.rows());
  EXPECT_EQ(c.sphere.rows(), PB.rows());
  EXPECT_GT(c.certificate.min_det, 1e-6);
}

TEST(CommonMesh, TheNearestOfTheSecondSurfacesVerticesOnACornerIsItsPartner) {
  // b is a's triangulation with its vertex 0 moved 1.5% of an edge off a's vertex 0 (within the 2% that snaps it
  // onto that corner), and one more vertex, inserted last, exactly at a's vertex 0 (as a landmark's partner is):
  // the exact one holds the corner.
  RowMatrixX3d PA;
  RowMatrixX3i FA;
  octahedron_sphere(2, PA, FA);
  const Eigen::Vector3d corner = PA.row(0).transpose();
  // moved towards the centre of one of its faces (off every edge, so the corner falls inside a face of b)
  double shortest = std::numeric_limits<double>::infinity();
  Eigen::Vector3d towards = Eigen::Vector3d::Zero();
  for (Eigen::Index f = 0; f < FA.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (FA(f, k) == 0) {
        const Eigen::Vector3d p1 = PA.row(FA(f, (k + 1) % 3)), p2 = PA.row(FA(f, (k + 2) % 3));
        shortest = std::min({shortest, (p1 - corner).norm(), (p2 - corner).norm()});
        if (towards.isZero()) towards = (0.5 * (p1 + p2) - corner).normalized();
      }
  RowMatrixX3d PB(PA.rows() + 1, 3);
  PB.topRows(PA.rows()) = PA;
  PB.row(0) = (corner + 0.015 * shortest * towards).normalized();
  PB.row(PA.rows()) = corner;
  // the new vertex splits b's face around it (the one whose edges all see it on their left)
  std::vector<Eigen::RowVector3i> faces;
  bool split = false;
  for (Eigen::Index f = 0; f < FA.rows(); ++f) {
    const Eigen::Vector3d p0 = PB.row(FA(f, 0)), p1 = PB.row(FA(f, 1)), p2 = PB.row(FA(f, 2));
    const bool inside = p0.cross(p1).dot(corner) > 0 && p1.cross(p2).dot(corner) > 0 && p2.cross(p0).dot(corner) > 0;
    if (!inside || split) {
      faces.push_back(FA.row(f));
      continue;
    }
    split = true;
    const int n = static_cast<int>(PA.rows());
    faces.emplace_back(FA(f, 0), FA(f, 1), n);
    faces.emplace_back(FA(f, 1), FA(f, 2), n);
    faces.emplace_back(FA(f, 2), FA(f, 0), n);
  }
  ASSERT_TRUE(split);
  RowMatrixX3i FB(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) FB.row(static_cast<Eigen::Index>(f)) = faces[f];
  const MappedSurface a = lumpy_surface(PA, FA), b = lumpy_surface(PB, FB);
  CommonMeshOptions options;
  options.tolerance = 0.0;
  const CommonMesh c = common_mesh(a, b, Eigen::Matrix3d::Identity(), options);
  EXPECT_TRUE(c.certificate.bijective());
  EXPECT_EQ(c.merged, PA.rows() + 1);  // all of b's vertices fall on a's corners, two of them on corner 0
  ASSERT_EQ(c.source_vertex[0], 0);
  EXPECT_EQ(c.target_vertex[0], PA.rows());
  EXPECT_LT((c.target.row(0) - b.surface.row(PA.rows())).norm(), 1e-12);
}

/// k landmark pairs: evenly spread rows of a, each paired with the row of b nearest to a point moved off its
/// rotated image by up to `spread` (radians, in a random direction), so the warp has real work to do.
std::vector<std::array<int, 2>> spread_landmarks(const MappedSurface& a, const MappedSurface& b,
                                                 const Eigen::Matrix3d& R, int k, double spread, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<std::array<int, 2>> pairs;
  const auto directions = fibonacci_directions(k);
  for (const Eigen::Vector3d& d : directions) {
    Eigen::Index va = 0, vb = 0;
    (a.sphere * d).maxCoeff(&va);
    const Eigen::Vector3d image = R * a.sphere.row(va).transpose();
    const Eigen::Vector3d off = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).cross(image).normalized();
    const Eigen::Vector3d wanted = Eigen::AngleAxisd(spread, off) * image;
    (b.sphere * wanted).maxCoeff(&vb);
    pairs.push_back({static_cast<int>(va), static_cast<int>(vb)});
  }
  return pairs;
}

TEST(LandmarkWarp, CarriesEachLandmarkOntoItsPartnerAndIsABijection) {
  RowMatrixX3d PF;
  RowMatrixX3i FF;
  icosahedron_sphere(4, PF, FF);  // a finer sphere to see the warp fold, if it did
  const MappedSurface a = lumpy_octahedron(4), b = lumpy_icosahedron(3);
  const Eigen::Matrix3d R = turn(0.4, {1, 0.2, -0.5});
  const auto pairs = spread_landmarks(a, b, R, 9, 0.35, 7);
  const LandmarkWarp w = warp_to_landmarks(a, b, R, pairs);
  EXPECT_GT(w.warp.steps.size(), 0u);
  for (const auto& [va, vb] : pairs) {
    EXPECT_LT((R * w.warp.forward(a.sphere.row(va).transpose()) - b.sphere.row(vb).transpose()).norm(), 1e-12);
    EXPECT_LT((w.warp.inverse(R.transpose() * b.sphere.row(vb).transpose()) - a.sphere.row(va).transpose()).norm(),
              1e-12);
  }
  // inverse undoes forward everywhere, and the warped fine sphere keeps every triangle positive
  RowMatrixX3d warped(PF.rows(), 3);
  double round_trip = 0.0;
  for (Eigen::Index v = 0; v < PF.rows(); ++v) {
    const Eigen::Vector3d p = PF.row(v).transpose(), q = w.warp.forward(p);
    warped.row(v) = q.transpose();
    round_trip = std::max(round_trip, (w.warp.inverse(q) - p).norm());
  }
  EXPECT_LT(round_trip, 1e-12);
  EXPECT_TRUE(certify_sphere_map(FF, warped).bijective());
}

TEST(LandmarkWarp, BandsBeforeTheFlowComeFirstAndAreUndoneLast) {
  const MappedSurface a = lumpy_octahedron(4), b = lumpy_icosahedron(3);
  const Eigen::Matrix3d R = turn(0.4, {1, 0.2, -0.5});
  LandmarkWarp w = warp_to_landmarks(a, b, R, spread_landmarks(a, b, R, 9, 0.35, 7));
  // a band between two circles about a direction away from the landmarks, before the flow
  const Eigen::Vector3d c = Eigen::Vector3d(0.2, 0.9, -0.4).normalized();
  RimCurves rim;
  rim.first = polar_curve(c, 24, [](double) { return 0.15; });
  rim.second = polar_curve(c, 24, [](double t) { return 0.22 + 0.03 * std::sin(2.0 * t); });
  rim.centre = c;
  RimFit fit = fit_rims({rim}, {});
  ASSERT_EQ(fit.bands.size(), 1u);
  const RimBand band = fit.bands[0];
  const SphereWarp flow_only = w.warp;
  w.warp.pre_bands.push_back(band);
  RowMatrixX3d PF;
  RowMatrixX3i FF;
  icosahedron_sphere(4, PF, FF);
  RowMatrixX3d warped(PF.rows(), 3);
  double order = 0.0, round_trip = 0.0;
  for (Eigen::Index v = 0; v < PF.rows(); ++v) {
    const Eigen::Vector3d p = PF.row(v).transpose(), q = w.warp.forward(p);
    warped.row(v) = q.transpose();
    order = std::max(order, (q - flow_only.flow(band.forward((w.warp.turn * p).normalized()))).norm());
    round_trip = std::max(round_trip, (w.warp.inverse(q) - p).norm());
  }
  EXPECT_LT(order, 1e-15);
  EXPECT_LT(round_trip, 1e-12);
  EXPECT_TRUE(certify_sphere_map(FF, warped).bijective());
  for (const Eigen::Vector3d& x : rim.second) EXPECT_LT((flow_only.unflow(flow_only.flow(x)) - x).norm(), 1e-12);
}

TEST(LandmarkWarp, TheCommonMeshMergesEachLandmarkWithItsPartner) {
  const MappedSurface a = lumpy_octahedron(3), b = lumpy_icosahedron(2);
  const Eigen::Matrix3d R = turn(0.3, {0, 1, 1});
  const auto pairs = spread_landmarks(a, b, R, 6, 0.5, 3);
  const LandmarkWarp w = warp_to_landmarks(a, b, R, pairs);
  const CommonMesh c = common_mesh(a, b, R, {}, w.warp);
  EXPECT_TRUE(c.certificate.bijective());
  for (const auto& [va, vb] : pairs) {
    Eigen::Index row = -1;
    for (Eigen::Index v = 0; v < c.sphere.rows(); ++v)
      if (c.source_vertex[v] == va) row = v;
    ASSERT_GE(row, 0);
    EXPECT_EQ(c.target_vertex[row], vb);
    EXPECT_EQ((c.target.row(row) - b.surface.row(vb)).norm(), 0.0);
    EXPECT_EQ((c.source.row(row) - a.surface.row(va)).norm(), 0.0);
  }
}

TEST(LandmarkWarp, RefusesLandmarksItCannotMeet) {
  const MappedSurface a = lumpy_octahedron(4);
  // a step budget too small for landmarks that have far to go
  LandmarkWarpOptions options;
  options.max_steps = 1;
  EXPECT_THROW(warp_to_landmarks(a, a, Eigen::Matrix3d::Identity(),
                                 spread_landmarks(a, a, turn(0.0, {0, 0, 1}), 8, 0.8, 5), options),
               std::invalid_argument);
  EXPECT_THROW(warp_to_landmarks(a, a, Eigen::Matrix3d::Identity(), {{0, 2}, {0, 3}}), std::invalid_argument);
  EXPECT_THROW(warp_to_landmarks(a, a, Eigen::Matrix3d::Identity(), {{0, 2}, {1, 2}}), std::invalid_argument);
  EXPECT_THROW(warp_to_landmarks(a, a, Eigen::Matrix3d::Identity(), {{0, static_cast<int>(a.sphere.rows())}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace genusmap::test
