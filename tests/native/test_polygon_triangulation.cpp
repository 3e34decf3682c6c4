// triangulate_polygon against what a disk must be: every polygon edge on one face, every other edge on two, Euler
// characteristic 1, all faces counter-clockwise, their areas summing to the polygon's; and non-simple polygons
// refused. triangulate_surround against what a ring must be: chi 0, the polygon and the circle its two boundaries,
// its area the circle polygon's less the polygon's.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>
#include <vector>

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

// A comb: a base with `teeth` long thin teeth whose gaps are `gap` wide, counter-clockwise.
RowMatrixX2d comb(int teeth, double gap) {
  std::vector<Eigen::RowVector2d> p;
  const double width = 1.0;
  p.emplace_back(0.0, 0.0);
  p.emplace_back(teeth * (width + gap) - gap, 0.0);
  for (int t = teeth - 1; t >= 0; --t) {
    const double right = t * (width + gap) + width, left = t * (width + gap);
    p.emplace_back(right, 10.0);
    p.emplace_back(left, 10.0);
    if (t > 0) p.emplace_back(left, 1.0), p.emplace_back(left - gap, 1.0);
  }
  RowMatrixX2d out(static_cast<Eigen::Index>(p.size()), 2);
  for (size_t i = 0; i < p.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = p[i];
  return out;
}

TEST(PolygonTriangulation, TheRingAroundAPolygonIsAnAnnulusUpToTheCircle) {
  for (const double gap : {1.0, 1e-6}) {  // teeth a hair apart: the slivers a jammed map's boundary makes
    const RowMatrixX2d polygon = comb(6, gap);
    ASSERT_TRUE(is_simple_polygon(polygon));
    ASSERT_GT(polygon_signed_area(polygon), 0.0);
    const Eigen::Index m = polygon.rows();
    const int points = 32;
    const PolygonSurround ring = triangulate_surround(polygon, 0.25, points);
    ASSERT_EQ(ring.circle.rows(), points);
    RowMatrixX2d all(m + points, 2);
    all << polygon, ring.circle;
    // the circle lies outside the polygon's bounding box, at the radius asked for
    const Eigen::RowVector2d low = polygon.colwise().minCoeff(), high = polygon.colwise().maxCoeff();
    for (int k = 0; k < points; ++k)
      EXPECT_NEAR((ring.circle.row(k) - 0.5 * (low + high)).norm(), 1.25 * 0.5 * (high - low).norm(), 1e-9);
    std::map<std::pair<int, int>, int> directed;
    double area = 0.0;
    for (Eigen::Index f = 0; f < ring.faces.rows(); ++f) {
      const Eigen::RowVector2d a = all.row(ring.faces(f, 0)), b = all.row(ring.faces(f, 1)),
                               c = all.row(ring.faces(f, 2));
      const double twice = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
      EXPECT_GT(twice, 0.0) << "face " << f;
      area += 0.5 * twice;
      for (int k = 0; k < 3; ++k) ++directed[{ring.faces(f, k), ring.faces(f, (k + 1) % 3)}];
    }
    int edges = 0, polygon_edges = 0, circle_edges = 0;
    for (const auto& [e, count] : directed) {
      EXPECT_EQ(count, 1);
      const bool reverse = directed.count({e.second, e.first}) > 0;
      if (!reverse) {  // a boundary edge: the polygon's, run backwards, or the circle's, run forwards
        const bool polygon_edge = e.first < m && e.second < m && e.first == (e.second + 1) % m;
        const bool circle_edge = e.first >= m && e.second >= m && e.second - m == (e.first - m + 1) % points;
        EXPECT_TRUE(polygon_edge || circle_edge) << e.first << "-" << e.second;
        polygon_edges += polygon_edge, circle_edges += circle_edge;
      }
      if (e.first < e.second || !reverse) ++edges;
    }
    EXPECT_EQ(polygon_edges, m);
    EXPECT_EQ(circle_edges, points);
    EXPECT_EQ(all.rows() - edges + ring.faces.rows(), 0);  // an annulus
    EXPECT_NEAR(area, polygon_signed_area(ring.circle) - polygon_signed_area(polygon), 1e-9 * area);
  }
}

TEST(PolygonTriangulation, TheRingRefusesAPolygonThatCrossesOrTouchesItselfOrRunsClockwise) {
  RowMatrixX2d bowtie(4, 2);
  bowtie << 0, 0, 1, 1, 1, 0, 0, 1;
  EXPECT_THROW(triangulate_surround(bowtie, 0.25, 16), std::invalid_argument);
  RowMatrixX2d touching(6, 2);  // vertex 4 lies on edge 0-1
  touching << 0, 0, 2, 0, 2, 1, 1.5, 1, 1, 0, 0, 1;
  EXPECT_THROW(triangulate_surround(touching, 0.25, 16), std::invalid_argument);
  RowMatrixX2d clockwise(3, 2);
  clockwise << 0, 0, 0, 1, 1, 0;
  EXPECT_THROW(triangulate_surround(clockwise, 0.25, 16), std::invalid_argument);
  RowMatrixX2d triangle = clockwise.colwise().reverse();
  EXPECT_NO_THROW(triangulate_surround(triangle, 0.25, 16));
  EXPECT_THROW(triangulate_surround(triangle, 0.0, 16), std::invalid_argument);
  EXPECT_THROW(triangulate_surround(triangle, 0.25, 2), std::invalid_argument);
}

}  // namespace
}  // namespace genusmap::test
