// The triangle kernels against values computed independently: areas of right triangles, the frame and Jacobian of a
// tilted 3D triangle mapped by a known similarity, mirror and stretch (singular values checked against Eigen's SVD),
// and what degenerate triangles return.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <array>
#include <cmath>

#include "genusmap/common/types.h"
#include "genusmap/geometry/triangle_kernels.h"

namespace genusmap::test {
namespace {

constexpr double kTol = 1e-12;

// The 3D triangle whose frame coordinates are (0, 0), (l1, 0), (x2, y2), placed at `origin` in the plane spanned by
// two orthonormal vectors of a tilted basis.
struct Tilted {
  Eigen::Vector3d p[3];
  std::array<Eigen::Vector2d, 3> planar;
};

Tilted tilted_triangle(double l1, double x2, double y2) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
                             Eigen::AngleAxisd(-1.1, Eigen::Vector3d(0.3, -1, 0.2).normalized()))
                                .toRotationMatrix();
  const Eigen::Vector3d ex = R.col(0), ey = R.col(1), origin(1.5, -2.0, 0.25);
  Tilted t;
  t.planar = {Eigen::Vector2d(0, 0), Eigen::Vector2d(l1, 0), Eigen::Vector2d(x2, y2)};
  for (int k = 0; k < 3; ++k) t.p[k] = origin + t.planar[k].x() * ex + t.planar[k].y() * ey;
  return t;
}

// The Jacobian of the map from the triangle's frame to the images q = M x + offset of its planar points.
Jacobian2 jacobian_of_linear_map(const Tilted& t, const Eigen::Matrix2d& M) {
  const Eigen::Vector2d offset(-0.4, 7.0);
  std::array<Eigen::Vector2d, 3> q;
  for (int k = 0; k < 3; ++k) q[k] = M * t.planar[k] + offset;
  const TriangleFrame f = triangle_frame(t.p[0], t.p[1], t.p[2]);
  return jacobian(f, q[1].x() - q[0].x(), q[1].y() - q[0].y(), q[2].x() - q[0].x(), q[2].y() - q[0].y());
}

Eigen::Matrix2d rotation(double angle) {
  Eigen::Matrix2d R;
  R << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return R;
}

void expect_matrix(const Jacobian2& J, const Eigen::Matrix2d& M) {
  EXPECT_NEAR(J[0], M(0, 0), kTol);
  EXPECT_NEAR(J[1], M(0, 1), kTol);
  EXPECT_NEAR(J[2], M(1, 0), kTol);
  EXPECT_NEAR(J[3], M(1, 1), kTol);
}

TEST(TriangleKernels, SignedAreaOfRightTriangleBothOrientations) {
  const Eigen::Vector2d a(0, 0), b(2, 0), c(0, 1);
  EXPECT_DOUBLE_EQ(doubled_signed_area(a, b, c), 2.0);
  EXPECT_DOUBLE_EQ(signed_area(a, b, c), 1.0);
  EXPECT_DOUBLE_EQ(signed_area(a, c, b), -1.0);  // clockwise
  EXPECT_DOUBLE_EQ(signed_area(b, c, a), 1.0);   // a cyclic shift keeps the sign
  // The same points as an interleaved array (the corner-UV layout) and as rows of a row-major matrix.
  const double xy[6] = {5, 5, 7, 5, 5, 6};
  EXPECT_DOUBLE_EQ(signed_area(xy + 0, xy + 2, xy + 4), 1.0);
  RowMatrixX2d uv(3, 2);
  uv << 5, 5, 5, 6, 7, 5;
  EXPECT_DOUBLE_EQ(signed_area(uv.row(0), uv.row(1), uv.row(2)), -1.0);
}

TEST(TriangleKernels, DegenerateTrianglesHaveZeroAreaAndNoJacobian) {
  const Eigen::Vector2d a(1, 1), b(2, 2), c(4, 4);  // collinear
  EXPECT_EQ(signed_area(a, b, c), 0.0);
  const Eigen::Vector3d p0(1, 2, 3), p1(2, 3, 4), p2(4, 5, 6);  // collinear in 3D
  EXPECT_EQ(triangle_area(p0, p1, p2), 0.0);
  const TriangleFrame f = triangle_frame(p0, p1, p2);
  EXPECT_TRUE(f.degenerate());
  EXPECT_DOUBLE_EQ(f.l1, std::sqrt(3.0));
  EXPECT_EQ(f.y2, 0.0);
  for (double x : jacobian(f, 1, 0, 0, 1)) EXPECT_TRUE(std::isnan(x));
  for (const auto& row : gradient_operator(f))
    for (double x : row) EXPECT_TRUE(std::isnan(x));
  // p1 == p0: no first edge at all
  const TriangleFrame g = triangle_frame(p0, p0, p2);
  EXPECT_TRUE(g.degenerate());
  EXPECT_EQ(g.l1, 0.0);
  EXPECT_EQ(g.x2, 0.0);
  // A collapsed image: the zero Jacobian has both singular values 0 and zero angles.
  const SignedSvd2 s = signed_svd({0, 0, 0, 0});
  EXPECT_EQ(s.sigma1, 0.0);
  EXPECT_EQ(s.sigma2, 0.0);
  EXPECT_EQ(s.phi, 0.0);
  EXPECT_EQ(s.rotation, 0.0);
}

TEST(TriangleKernels, FrameOfTiltedRightTriangle) {
  const Tilted t = tilted_triangle(3.0, 0.0, 4.0);
  EXPECT_NEAR(triangle_area(t.p[0], t.p[1], t.p[2]), 6.0, kTol);
  const TriangleFrame f = triangle_frame(t.p[0], t.p[1], t.p[2]);
  EXPECT_FALSE(f.degenerate());
  EXPECT_NEAR(f.l1, 3.0, kTol);
  EXPECT_NEAR(f.x2, 0.0, kTol);
  EXPECT_NEAR(f.y2, 4.0, kTol);
  // The frame of the map to its own planar coordinates is the identity.
  expect_matrix(jacobian_of_linear_map(t, Eigen::Matrix2d::Identity()), Eigen::Matrix2d::Identity());
}

TEST(TriangleKernels, RotatedScaledCopyHasBothSingularValuesEqualToTheScale) {
  const Tilted t = tilted_triangle(2.0, 0.5, 1.5);
  const double scale = 2.5, angle = 0.9;
  const Eigen::Matrix2d M = scale * rotation(angle);
  const Jacobian2 J = jacobian_of_linear_map(t, M);
  expect_matrix(J, M);
  EXPECT_NEAR(determinant(J), scale * scale, 1e-11);
  EXPECT_NEAR(frobenius_squared(J), 2.0 * scale * scale, 1e-11);
  const SignedSvd2 s = signed_svd(J);
  EXPECT_NEAR(s.sigma1, scale, kTol);
  EXPECT_NEAR(s.sigma2, scale, kTol);
  EXPECT_NEAR(s.rotation, angle, kTol);  // the closest rotation is the map's own
}

TEST(TriangleKernels, ReflectedMapHasNegativeDeterminantAndSignedSecondValue) {
  const Tilted t = tilted_triangle(2.0, 0.5, 1.5);
  Eigen::Matrix2d mirror;
  mirror << 1, 0, 0, -1;
  const Eigen::Matrix2d M = 1.5 * rotation(-0.4) * mirror;
  const Jacobian2 J = jacobian_of_linear_map(t, M);
  expect_matrix(J, M);
  EXPECT_NEAR(determinant(J), -1.5 * 1.5, 1e-11);
  const SignedSvd2 s = singular_values(J);
  EXPECT_NEAR(s.sigma1, 1.5, kTol);
  EXPECT_NEAR(s.sigma2, -1.5, kTol);
  // The image triangle turns the other way.
  std::array<Eigen::Vector2d, 3> q;
  for (int k = 0; k < 3; ++k) q[k] = M * t.planar[k];
  EXPECT_NEAR(signed_area(q[0], q[1], q[2]), -1.5 * 1.5 * signed_area(t.planar[0], t.planar[1], t.planar[2]), 1e-11);
}

TEST(TriangleKernels, StretchedMapMatchesEigenSvdAndReassembles) {
  const Tilted t = tilted_triangle(1.0, -0.3, 0.8);
  Eigen::Matrix2d D = Eigen::Matrix2d::Zero();
  D(0, 0) = 3.0;
  D(1, 1) = 0.5;
  for (const Eigen::Matrix2d& M :
       {Eigen::Matrix2d(rotation(0.3) * D * rotation(-1.2)),
        Eigen::Matrix2d(rotation(2.0) * D * rotation(0.7) * Eigen::Vector2d(1, -1).asDiagonal())}) {
    const Jacobian2 J = jacobian_of_linear_map(t, M);
    const Eigen::JacobiSVD<Eigen::Matrix2d> svd(M);
    const SignedSvd2 s = signed_svd(J);
    EXPECT_NEAR(s.sigma1, svd.singularValues()[0], 1e-11);
    EXPECT_NEAR(std::abs(s.sigma2), svd.singularValues()[1], 1e-11);
    EXPECT_EQ(s.sigma2 < 0.0, M.determinant() < 0.0);
    // J = Rot(phi) diag(sigma1, sigma2) Rot(rotation - phi)
    Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
    S(0, 0) = s.sigma1;
    S(1, 1) = s.sigma2;
    const Eigen::Matrix2d back = rotation(s.phi) * S * rotation(s.rotation - s.phi);
    EXPECT_LT((back - M).norm(), 1e-11);
  }
}

TEST(TriangleKernels, GradientOperatorGivesTheSameJacobian) {
  const Tilted t = tilted_triangle(2.0, 0.5, 1.5);
  const TriangleFrame f = triangle_frame(t.p[0], t.p[1], t.p[2]);
  const GradientOperator g = gradient_operator(f);
  for (const auto& row : g) EXPECT_NEAR(row[0] + row[1] + row[2], 0.0, kTol);
  Eigen::Matrix2d M;
  M << 0.7, -1.3, 2.1, 0.4;
  std::array<double, 3> u, v;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d q = M * t.planar[k] + Eigen::Vector2d(3, -1);
    u[k] = q.x();
    v[k] = q.y();
  }
  expect_matrix(jacobian(g, u, v), M);
}

}  // namespace
}  // namespace genusmap::test
