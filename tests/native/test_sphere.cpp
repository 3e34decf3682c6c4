// The sphere module's certificate and normalisation against values known in closed form: the octahedron's faces are
// the sphere's eight octants (area pi / 2 each), a mirrored or doubled cover fails the certificate, a Mobius push
// keeps points on the sphere, and the centring brings an off-centre map's area centre to the origin.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/sphere/cylinder_start.h"
#include "genusmap/sphere/mobius_centering.h"
#include "genusmap/sphere/sobolev_refinement.h"
#include "genusmap/sphere/sphere_metrics.h"
#include "genusmap/sphere/sphere_refinement.h"
#include "genusmap/sphere/stereographic_start.h"
#include "sphere/chordal_energy.h"

namespace genusmap::test {
namespace {

// The octahedron with vertices on the unit sphere, faces counter-clockwise seen from outside.
void octahedron(RowMatrixX3d& V, RowMatrixX3i& F) {
  V.resize(6, 3);
  V << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  F.resize(8, 3);
  F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
}

TEST(Sphere, AnOctantHasAnEighthOfTheSpheresArea) {
  const Eigen::Vector3d x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  EXPECT_NEAR(signed_spherical_area(x, y, z), M_PI / 2.0, 1e-14);
  EXPECT_NEAR(signed_spherical_area(x, z, y), -M_PI / 2.0, 1e-14);
}

TEST(Sphere, SmallAndLargeTrianglesHaveTheirSphericalAreaToRounding) {
  // Small triangles take atan's series, larger ones atan2: both against 2 atan2(det, 1 + a.b + b.c + c.a), and a
  // triangle's area scales with the square of its size down to 1e-7 radians.
  const Eigen::Vector3d centre = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const Eigen::Vector3d u = centre.cross(Eigen::Vector3d::UnitX()).normalized(), v = centre.cross(u);
  for (double size : {1.0, 0.3, 0.06, 0.05, 0.04, 0.03, 1e-2, 1e-3, 1e-5, 1e-7}) {
    const Eigen::Vector3d a = (centre + size * u).normalized(), b = (centre + size * (0.4 * u + v)).normalized(),
                          c = (centre - size * (0.6 * u + 0.3 * v)).normalized();
    const double det = a.dot(b.cross(c)), reference = 2.0 * std::atan2(det, 1.0 + a.dot(b) + b.dot(c) + c.dot(a));
    EXPECT_NEAR(signed_spherical_area(a, b, c), reference, 1e-15 * std::abs(reference)) << "size " << size;
    EXPECT_NEAR(signed_spherical_area(a, c, b), -reference, 1e-15 * std::abs(reference)) << "size " << size;
    if (size <= 1e-3) EXPECT_NEAR(reference / (size * size), 0.89, 1e-2) << "size " << size;  // planar area
  }
}

TEST(Sphere, TheOctahedronOnItsSphereIsCertified) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  octahedron(V, F);
  const SphereCertificate c = certify_sphere_map(F, V);
  EXPECT_EQ(c.flipped, 0);
  EXPECT_NEAR(c.area_sum, 4.0 * M_PI, 1e-12);
  EXPECT_TRUE(c.bijective());
}

TEST(Sphere, AMirroredOrDoubledOrOffSphereMapIsNotCertified) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  octahedron(V, F);
  RowMatrixX3d mirrored = V;
  mirrored.col(2) *= -1.0;
  EXPECT_EQ(certify_sphere_map(F, mirrored).flipped, 8);
  EXPECT_FALSE(certify_sphere_map(F, mirrored).bijective());
  // Every triangle positive but the sphere covered twice: degree 2.
  RowMatrixX3i twice(16, 3);
  twice << F, F;
  const SphereCertificate doubled = certify_sphere_map(twice, V);
  EXPECT_EQ(doubled.flipped, 0);
  EXPECT_NEAR(doubled.area_sum, 8.0 * M_PI, 1e-12);
  EXPECT_FALSE(doubled.bijective());
  RowMatrixX3d off = V;
  off.row(0) *= 1.001;
  EXPECT_FALSE(certify_sphere_map(F, off).bijective());
}

TEST(Sphere, AMobiusPushKeepsPointsOnTheSphereAndCentringUndoesIt) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  octahedron(V, F);
  const Eigen::Vector3d c(0.1, -0.15, 0.2);  // small enough for the octants to stay positive
  RowMatrixX3d pushed(V.rows(), 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    pushed.row(i) = mobius_push(V.row(i).transpose(), c).transpose();
    EXPECT_NEAR(pushed.row(i).norm(), 1.0, 1e-14);
  }
  EXPECT_TRUE(certify_sphere_map(F, pushed).bijective());
  const Eigen::VectorXd weight = Eigen::VectorXd::Ones(V.rows());
  ASSERT_GT((pushed.transpose() * weight).norm(), 0.1);
  const MobiusCentering m = mobius_center(pushed, weight);
  EXPECT_LT(m.offset, 1e-12);
  EXPECT_LT((pushed.transpose() * weight).norm(), 1e-11);
}

TEST(Sphere, TheStereographicStartOfTheOctahedronIsCertifiedAndTheRefinementKeepsIt) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  octahedron(V, F);
  V.col(0) *= 3.0;  // an elongated octahedron: not already on the sphere
  const SurfaceGraph graph = build_surface_graph(V, F);
  RowMatrixX3d P = stereographic_start(V, F, graph, choose_puncture(V, F, graph));
  EXPECT_TRUE(certify_sphere_map(F, P).bijective());
  for (const SphereEnergy energy : {SphereEnergy::conformal, SphereEnergy::symmetric_dirichlet}) {
    RowMatrixX3d refined = P;
    SphereRefineOptions options;
    options.energy = energy;
    const SphereRefineResult r = refine_sphere_map(V, F, refined, options);
    EXPECT_LE(r.energy, r.initial_energy);
    EXPECT_NEAR(r.energy, sphere_map_energy(V, F, refined, energy), 1e-12);
    EXPECT_EQ(certify_sphere_map(F, refined).flipped, 0);
  }
}

// The octahedron with every face split into four `levels` times, its vertices pushed onto the unit sphere.
void round_sphere(int levels, RowMatrixX3d& V, RowMatrixX3i& F) {
  octahedron(V, F);
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    std::vector<Eigen::RowVector3d> points(V.rows());
    for (Eigen::Index v = 0; v < V.rows(); ++v) points[v] = V.row(v);
    auto middle = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto found = midpoint.find(key);
      if (found != midpoint.end()) return found->second;
      points.push_back((points[a] + points[b]).normalized());
      return midpoint[key] = static_cast<int>(points.size()) - 1;
    };
    RowMatrixX3i finer(4 * F.rows(), 3);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
      const int ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      finer.middleRows(4 * f, 4) << a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca;
    }
    F = finer;
    V.resize(static_cast<Eigen::Index>(points.size()), 3);
    for (size_t v = 0; v < points.size(); ++v) V.row(static_cast<Eigen::Index>(v)) = points[v];
  }
}

// A latitude-longitude sphere stretched along z: the poles, then `rings` - 1 rings of n vertices (ring r at polar
// angle pi r / rings), each quad between rings split by the same diagonal, faces counter-clockwise from outside.
void stretched_globe(int rings, int n, double stretch, RowMatrixX3d& V, RowMatrixX3i& F) {
  V.resize(2 + (rings - 1) * n, 3);
  const int north = static_cast<int>(V.rows()) - 1;
  V.row(0) << 0, 0, -stretch;
  V.row(north) << 0, 0, stretch;
  auto at = [&](int r, int k) { return 1 + (r - 1) * n + (k % n); };
  for (int r = 1; r < rings; ++r)
    for (int k = 0; k < n; ++k) {
      const double polar = M_PI * r / rings, azimuth = 2.0 * M_PI * k / n;
      V.row(at(r, k)) << std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth),
          -stretch * std::cos(polar);
    }
  std::vector<Eigen::RowVector3i> faces;
  for (int k = 0; k < n; ++k) {
    faces.emplace_back(0, at(1, k + 1), at(1, k));
    faces.emplace_back(north, at(rings - 1, k), at(rings - 1, k + 1));
    for (int r = 1; r + 1 < rings; ++r) {
      faces.emplace_back(at(r, k), at(r, k + 1), at(r + 1, k + 1));
      faces.emplace_back(at(r, k), at(r + 1, k + 1), at(r + 1, k));
    }
  }
  F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) F.row(static_cast<Eigen::Index>(f)) = faces[f];
}

TEST(Sphere, TheCylinderStartOfARoundTubeTurnsEachRingEvenly) {
  // The globe is symmetric under a turn by 2 pi / n about z, so the annulus's angle (solved from the height's
  // factorization by block elimination over the pole links) steps by exactly 2 pi / n along every ring, and the
  // latitude climbs ring by ring, one latitude per ring; the map is certified.
  const int rings = 12, n = 16;
  RowMatrixX3d V;
  RowMatrixX3i F;
  stretched_globe(rings, n, 4.0, V, F);
  const SurfaceGraph graph = build_surface_graph(V, F);
  const RowMatrixX3d P = cylinder_start(V, F, graph, {0, static_cast<int>(V.rows()) - 1});
  EXPECT_TRUE(certify_sphere_map(F, P).bijective());
  double sense = 0.0;
  for (int r = 1; r < rings; ++r) {
    const int first = 1 + (r - 1) * n;
    if (r > 1)  // every vertex of the ring above every one of the ring below
      EXPECT_GT(P.block(first, 2, n, 1).minCoeff(), P.block(first - n, 2, n, 1).maxCoeff()) << "ring " << r;
    EXPECT_LT(P.block(first, 2, n, 1).maxCoeff() - P.block(first, 2, n, 1).minCoeff(), 1e-9) << "ring " << r;
    for (int k = 0; k < n; ++k) {
      const int a = first + k, b = first + (k + 1) % n;
      double step = std::atan2(P(b, 1), P(b, 0)) - std::atan2(P(a, 1), P(a, 0));
      step = std::remainder(step, 2.0 * M_PI);
      if (sense == 0.0) sense = step > 0.0 ? 1.0 : -1.0;
      EXPECT_NEAR(sense * step, 2.0 * M_PI / n, 1e-9) << "ring " << r << ", vertex " << k;
    }
  }
}

TEST(Sphere, TheCylinderStartPutsAVertexOfDegreeThreeBesideAPoleBetweenTheLinkAndThePole) {
  // A face at the south pole split at its centroid: the new vertex's neighbours are the pole and two link vertices,
  // so its only face outside the pole's star has all three corners on the link and lies on the pole's side of the
  // link edge. The map is certified whichever number the new vertex has (first after the pole, or last; tied
  // latitudes used to go by number), and the new vertex lies below the link.
  RowMatrixX3d globe;
  RowMatrixX3i faces;
  stretched_globe(8, 12, 2.0, globe, faces);
  Eigen::Index cap = 0;
  while (faces(cap, 0) != 0 && faces(cap, 1) != 0 && faces(cap, 2) != 0) ++cap;
  for (bool first : {true, false}) {
    SCOPED_TRACE(first ? "numbered 1" : "numbered last");
    const Eigen::Index n = globe.rows();
    // new numbering: the pole 0, then the new vertex (first) or the old vertices then the new one (last)
    auto renumber = [&](int v) { return first && v > 0 ? v + 1 : v; };
    const int tip = first ? 1 : static_cast<int>(n);
    RowMatrixX3d V(n + 1, 3);
    for (Eigen::Index v = 0; v < n; ++v) V.row(renumber(static_cast<int>(v))) = globe.row(v);
    V.row(tip) = (globe.row(faces(cap, 0)) + globe.row(faces(cap, 1)) + globe.row(faces(cap, 2))) / 3.0;
    RowMatrixX3i F(faces.rows() + 2, 3);
    for (Eigen::Index f = 0; f < faces.rows(); ++f)
      for (int k = 0; k < 3; ++k) F(f, k) = renumber(faces(f, k));
    const int a = F(cap, 0), b = F(cap, 1), c = F(cap, 2);
    F.row(cap) << a, b, tip;
    F.row(faces.rows()) << b, c, tip;
    F.row(faces.rows() + 1) << c, a, tip;
    const SurfaceGraph graph = build_surface_graph(V, F);
    const int north = renumber(static_cast<int>(n) - 1);
    const RowMatrixX3d P = cylinder_start(V, F, graph, {0, north});
    EXPECT_TRUE(certify_sphere_map(F, P).bijective());
    const int link = a == 0 ? b : a;  // a link vertex of the same face
    EXPECT_LT(P(tip, 2), P(link, 2));
  }
}

TEST(Sphere, TheWholeSurfaceDescentRemovesAShearThatVertexSweepsKeep) {
  // The round sphere mapped to itself through a 1.6 : 1 stretch: bijective, sheared everywhere, and the identity (1
  // per unit area) is the best conformal map.
  RowMatrixX3d V;
  RowMatrixX3i F;
  round_sphere(4, V, F);
  RowMatrixX3d sheared = V;
  sheared.col(0) *= 1.6;
  sheared.rowwise().normalize();
  ASSERT_TRUE(certify_sphere_map(F, sheared).bijective());
  SphereRefineOptions options;
  options.sweeps = 30;
  options.tolerance = 0.0;
  RowMatrixX3d descended = sheared, swept = sheared;
  const SphereRefineResult whole = sobolev_refine_sphere_map(V, F, descended, options);
  const SphereRefineResult local = refine_sphere_map(V, F, swept, options);
  EXPECT_GT(whole.initial_energy, 1.02);
  EXPECT_LT(whole.energy - 1.0, 1e-3);
  EXPECT_GT(local.energy - 1.0, 5.0 * (whole.energy - 1.0));
  EXPECT_NEAR(whole.energy, sphere_map_energy(V, F, descended, SphereEnergy::conformal), 1e-12);
  EXPECT_TRUE(certify_sphere_map(F, descended).bijective());
  EXPECT_LT(sphere_distortion(V, F, descended).quasi_conformal_mean, 1.01);
}

TEST(Sphere, TheWholeSurfaceDescentLowersTheSymmetricDirichletEnergyAndStaysBijective) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  round_sphere(3, V, F);
  V.col(2) *= 2.5;  // a prolate ellipsoid, its round sphere's map as the start
  RowMatrixX3d P = V;
  P.rowwise().normalize();
  SphereRefineOptions options;
  options.energy = SphereEnergy::symmetric_dirichlet;
  options.sweeps = 40;
  const SphereRefineResult r = sobolev_refine_sphere_map(V, F, P, options);
  EXPECT_GT(r.sweeps, 0);
  EXPECT_LT(r.energy, r.initial_energy - 0.05);
  EXPECT_TRUE(certify_sphere_map(F, P).bijective());
}

TEST(Sphere, TheWholeSurfaceDescentStopsWhereTenStepsGainLittle) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  round_sphere(3, V, F);
  V.col(2) *= 5.0;  // a long ellipsoid: without the rule, 80 steps
  RowMatrixX3d P = V;
  P.rowwise().normalize();
  SphereRefineOptions options;
  options.energy = SphereEnergy::symmetric_dirichlet;
  options.sweeps = 1000;
  options.tolerance = 0.0;  // no single small step stops it
  std::vector<double> energies{sphere_map_energy(V, F, P, options.energy)};
  const MapMeasure energy = [&](const RowMatrixX3d& Q) {  // (falls at every step: the last step's map is kept)
    energies.push_back(sphere_map_energy(V, F, Q, options.energy));
    return energies.back();
  };
  const SphereRefineResult r = sobolev_refine_sphere_map(V, F, P, options, energy);
  size_t first_slow = 0;  // the first step that ends ten steps that together lowered the energy by less than 0.1%
  for (size_t k = 10; k < energies.size() && first_slow == 0; ++k)
    if (energies[k - 10] - energies[k] < 1e-3 * energies[k]) first_slow = k;
  ASSERT_GT(first_slow, 0u);
  EXPECT_LE(static_cast<size_t>(r.sweeps), first_slow + 1);
  EXPECT_GE(static_cast<size_t>(r.sweeps), first_slow - 1);
  EXPECT_LT(r.energy, r.initial_energy - 0.05);
  EXPECT_TRUE(certify_sphere_map(F, P).bijective());
}

TEST(Sphere, PointsAreRoundedAsFloat32StoresThemAndCrowdedTrianglesCountAsStored) {
  // Many points through the same path the refinements use, so the compiler sees a loop it could vectorise.
  std::vector<Eigen::Vector3d> points;
  for (int i = 1; i <= 64; ++i)
    points.push_back(Eigen::Vector3d(std::sin(0.37 * i), std::cos(0.91 * i), std::sin(1.3 * i + 0.2)).normalized());
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d r = sphere_internal::rounded_to_float(p);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(r[k], static_cast<double>(static_cast<float>(p[k])));
  }
  // A sliver positive in double but folded once rounded to float32, and its corners in every cyclic order.
  const Eigen::Vector3d a = Eigen::Vector3d(1.0, 0.0, 0.0), b = Eigen::Vector3d(1.0, 1e-8, 0.0).normalized(),
                        c = Eigen::Vector3d(1.0, 0.5e-8, 1e-9).normalized();
  ASSERT_GT(a.dot(b.cross(c)), 0.0);
  EXPECT_LE(sphere_internal::storage_slack(a, b, c), 0.0);
  EXPECT_LE(sphere_internal::storage_slack(b, c, a), 0.0);
  EXPECT_LE(sphere_internal::storage_slack(c, a, b), 0.0);
  // edges of 1e-3 keep their sign stored 64 radii from the origin; edges of 1e-6 would not, though positive in float32
  const Eigen::Vector3d d = Eigen::Vector3d(1.0, 0.0, 1e-3).normalized(), e = Eigen::Vector3d(1.0, 1e-3, 0.0);
  EXPECT_GT(sphere_internal::storage_slack(a, e.normalized(), d), 0.0);
  const Eigen::Vector3d g = Eigen::Vector3d(1.0, 0.0, 1e-6).normalized(), h = Eigen::Vector3d(1.0, 1e-6, 0.0);
  ASSERT_GT(sphere_internal::rounded_to_float(a).dot(
                sphere_internal::rounded_to_float(h.normalized()).cross(sphere_internal::rounded_to_float(g))),
            0.0);
  const double small = sphere_internal::storage_slack(a, h.normalized(), g);
  EXPECT_LT(small, 0.0);
  // such a triangle may move only to where it is no closer to turning over
  EXPECT_TRUE(sphere_internal::storable_move(small, a, h.normalized(), g));
  EXPECT_FALSE(sphere_internal::storable_move(small + 1e-15, a, h.normalized(), g));
  EXPECT_TRUE(sphere_internal::storable_move(small, a, e.normalized(), d));
}

TEST(Sphere, TheRefinementsRefuseAFoldedStart) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  octahedron(V, F);
  RowMatrixX3d mirrored = V;
  mirrored.col(2) *= -1.0;
  EXPECT_THROW(refine_sphere_map(V, F, mirrored, {}), std::invalid_argument);
  EXPECT_THROW(sobolev_refine_sphere_map(V, F, mirrored, {}), std::invalid_argument);
}

}  // namespace
}  // namespace genusmap::test
