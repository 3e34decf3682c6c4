// The sphere module's certificate and normalisation against values known in closed form: the octahedron's faces are
// the sphere's eight octants (area pi / 2 each), a mirrored or doubled cover fails the certificate, a Mobius push
// keeps points on the sphere, and the centring brings an off-centre map's area centre to the origin.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/sphere/mobius_centering.h"
#include "genusmap/sphere/sphere_metrics.h"
#include "genusmap/sphere/sphere_refinement.h"
#include "genusmap/sphere/stereographic_start.h"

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

TEST(Sphere, TheRefinementRefusesAFoldedStart) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  octahedron(V, F);
  RowMatrixX3d mirrored = V;
  mirrored.col(2) *= -1.0;
  EXPECT_THROW(refine_sphere_map(V, F, mirrored, {}), std::invalid_argument);
}

}  // namespace
}  // namespace genusmap::test
