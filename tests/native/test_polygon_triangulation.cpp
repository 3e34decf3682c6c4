// triangulate_polygon against what a disk must be: every polygon edge on one face, every other edge on two, Euler
// characteristic 1, all faces counter-clockwise, their areas summing to the polygon's; and non-simple polygons
// refused.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

#include "genusmap/geometry/polygon_triangulation.h"

namespace genusmap::test {
namespace {

void expect_disk(const RowMatrixX2d& polygon, const DiskCap& cap) {
  const Eigen::Index m = polygon.rows();
  ASSERT_EQ(cap.boundary, m);
  EXPECT_TRUE(cap.disk.topRows(m).isApprox(polygon));
  std::map<std::pair<int, int>, int> directed;
  double area = 0.0;
  for (Eigen::Index f = 0; f < cap.faces.rows(); ++f) {
    const Eigen::RowVector2d a = cap.disk.row(cap.faces(f, 0)), b = cap.disk.row(cap.faces(f, 1)),
                             c = cap.disk.row(cap.faces(f, 2));
    const double twice = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    EXPECT_GT(twice, 0.0) << "face " << f;
    area += 0.5 * twice;
    for (int k = 0; k < 3; ++k) ++directed[{cap.faces(f, k), cap.faces(f, (k + 1) % 3)}];
  }
  EXPECT_NEAR(area, polygon_signed_area(polygon), 1e-9 * std::abs(polygon_signed_area(polygon)));
  int edges = 0;
  for (const auto& [e, count] : directed) {
    EXPECT_EQ(count, 1);
    const bool rim = (e.first < m && e.second == (e.first + 1) % m);
    const bool reverse = directed.count({e.second, e.first}) > 0;
    EXPECT_TRUE(rim != reverse) << e.first << "-" << e.second;
    if (e.first < e.second || !reverse) ++edges;
    if (e.first < m && e.second < m) EXPECT_TRUE(rim || (e.second < m && e.first == (e.second + 1) % m));
  }
  EXPECT_EQ(cap.disk.rows() - edges + cap.faces.rows(), 1);
}

TEST(PolygonTriangulation, ASquareIsFilledAtTheSpacing) {
  RowMatrixX2d square(4, 2);
  square << 0, 0, 1, 0, 1, 1, 0, 1;
  EXPECT_DOUBLE_EQ(polygon_signed_area(square), 1.0);
  const DiskCap cap = triangulate_polygon(square, 0.1);
  expect_disk(square, cap);
  EXPECT_GT(cap.disk.rows(), 60);
}

TEST(PolygonTriangulation, ALongBentNonConvexOutlineIsFilled) {
  // a thin crescent: 60 vertices on an outer arc and back on an inner one, 8 times longer than wide
  const int n = 30;
  RowMatrixX2d crescent(2 * n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = M_PI * i / (n - 1);
    crescent.row(i) << 4.0 * std::cos(t), 4.0 * std::sin(t);
    crescent.row(2 * n - 1 - i) << 3.5 * std::cos(t), 3.5 * std::sin(t);
  }
  ASSERT_GT(polygon_signed_area(crescent), 0.0);
  expect_disk(crescent, triangulate_polygon(crescent, 0.2));
  expect_disk(crescent, triangulate_polygon(crescent, 2.0));  // no lattice point fits: chords split
}

TEST(PolygonTriangulation, PolygonsThatAreNotSimpleOrClockwiseAreRefused) {
  RowMatrixX2d bowtie(4, 2);
  bowtie << 0, 0, 1, 1, 1, 0, 0, 1;
  EXPECT_FALSE(is_simple_polygon(bowtie));
  EXPECT_THROW(triangulate_polygon(bowtie, 0.1), std::invalid_argument);
  RowMatrixX2d clockwise(3, 2);
  clockwise << 0, 0, 0, 1, 1, 0;
  EXPECT_TRUE(is_simple_polygon(clockwise));
  EXPECT_THROW(triangulate_polygon(clockwise, 0.1), std::invalid_argument);
  RowMatrixX2d doubled(4, 2);
  doubled << 0, 0, 1, 0, 1, 0, 0, 1;
  EXPECT_FALSE(is_simple_polygon(doubled));
}

}  // namespace
}  // namespace genusmap::test
