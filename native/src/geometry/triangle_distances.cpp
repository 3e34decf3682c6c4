#include "genusmap/geometry/triangle_distances.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace genusmap {

Eigen::VectorXd distances_to_triangles(const Eigen::Ref<const RowMatrixX3d>& points,
                                       const Eigen::Ref<const RowMatrixX3d>& V,
                                       const Eigen::Ref<const RowMatrixX3i>& F) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Triangle = Kernel::Triangle_3;
  using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  if (!V.allFinite() || !points.allFinite())
    throw std::invalid_argument("distances_to_triangles: a coordinate is not finite");
  auto point = [](const auto& row) { return Kernel::Point_3(row(0), row(1), row(2)); };
  std::vector<Triangle> triangles;
  triangles.reserve(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int c = 0; c < 3; ++c)
      if (F(f, c) < 0 || F(f, c) >= V.rows())
        throw std::invalid_argument("distances_to_triangles: face " + std::to_string(f) + " uses vertex " +
                                    std::to_string(F(f, c)) + " but there are " + std::to_string(V.rows()));
    const Triangle t(point(V.row(F(f, 0))), point(V.row(F(f, 1))), point(V.row(F(f, 2))));
    if (!t.is_degenerate()) triangles.push_back(t);
  }
  Eigen::VectorXd out = Eigen::VectorXd::Constant(points.rows(), std::numeric_limits<double>::infinity());
  if (triangles.empty()) return out;
  Tree tree(triangles.begin(), triangles.end());
  tree.accelerate_distance_queries();
  for (Eigen::Index i = 0; i < points.rows(); ++i) out[i] = std::sqrt(tree.squared_distance(point(points.row(i))));
  return out;
}

}  // namespace genusmap
