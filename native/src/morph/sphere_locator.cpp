#include "genusmap/morph/sphere_locator.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace genusmap {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;
using AabbTree = CGAL::AABB_tree<Traits>;

Kernel::Point_3 point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

/// Central-projection barycentrics of `d` in the triangle (a, b, c): w with (a b c) w parallel to d, normalised to
/// sum 1 and clamped at 0 (a direction on an edge can come out a rounding error outside).
Eigen::Vector3d central_weights(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                const Eigen::Vector3d& d) {
  Eigen::Matrix3d M;
  M.col(0) = a;
  M.col(1) = b;
  M.col(2) = c;
  Eigen::Vector3d w = M.partialPivLu().solve(d);
  w = w.cwiseMax(0.0);
  const double sum = w.sum();
  if (!(sum > 0.0)) return Eigen::Vector3d::Constant(1.0 / 3.0);
  return w / sum;
}

}  // namespace

struct SphereLocator::Tree {
  Triangles triangles;
  AabbTree tree;
};

SphereLocator::SphereLocator(const Eigen::Ref<const RowMatrixX3i>& F, const Eigen::Ref<const RowMatrixX3d>& P)
    : tree_(std::make_unique<Tree>()), faces_(F), sphere_(P) {
  if (F.rows() == 0) throw std::invalid_argument("sphere_locator: the map has no triangles");
  tree_->triangles.reserve(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    tree_->triangles.emplace_back(point(P.row(F(f, 0))), point(P.row(F(f, 1))), point(P.row(F(f, 2))));
  tree_->tree.insert(tree_->triangles.begin(), tree_->triangles.end());
  tree_->tree.build();
}

SphereLocator::~SphereLocator() = default;
SphereLocator::SphereLocator(SphereLocator&&) noexcept = default;
SphereLocator& SphereLocator::operator=(SphereLocator&&) noexcept = default;

SphereLocation SphereLocator::locate(const Eigen::Vector3d& direction) const {
  const double length = direction.norm();
  if (!(length > 0.0) || !std::isfinite(length))
    throw std::invalid_argument("sphere_locator: a direction to locate is zero or not finite");
  const Eigen::Vector3d d = direction / length;
  // the ray leaves the centre and passes beyond the unit sphere's chordal triangles (all inside radius 1)
  const Kernel::Ray_3 ray(CGAL::ORIGIN, point(2.0 * d));
  int face = -1;
  if (const auto hit = tree_->tree.any_intersected_primitive(ray))
    face = static_cast<int>(*hit - tree_->triangles.begin());
  else {
    // a ray can only miss through a gap a certified map does not have; take the triangle nearest the sphere point
    const auto nearest = tree_->tree.closest_point_and_primitive(point(d));
    face = static_cast<int>(nearest.second - tree_->triangles.begin());
  }
  SphereLocation location;
  location.face = face;
  location.weights =
      central_weights(sphere_.row(faces_(face, 0)), sphere_.row(faces_(face, 1)), sphere_.row(faces_(face, 2)), d);
  return location;
}

Eigen::Vector3d SphereLocator::surface_point(const Eigen::Ref<const RowMatrixX3d>& X,
                                             const Eigen::Vector3d& direction) const {
  const SphereLocation l = locate(direction);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) p += l.weights[k] * X.row(faces_(l.face, k)).transpose();
  return p;
}

}  // namespace genusmap
