#pragma once
/// @file sphere_locator.h
/// Point location on a certified sphere map: which chordal triangle a direction passes through, and where.
///
/// A bijective sphere map (every chordal triangle positive, spherical areas summing to 4 pi) makes the triangles'
/// cones from the centre tile space, so the ray from the centre along any direction meets exactly one triangle (two
/// or more on a shared edge or vertex). The locator finds it with an AABB tree of the chordal triangles (CGAL, exact
/// predicates) and returns the central-projection barycentric coordinates: the weights w >= 0, summing to 1, with
/// w0 p0 + w1 p1 + w2 p2 on the ray. Central projection maps great-circle arcs to straight segments in a triangle's
/// plane, so points on one arc inside a triangle get barycentrics on one segment: the surface point of the arc is a
/// straight segment of the surface triangle.

#include <memory>

#include "genusmap/common/types.h"

namespace genusmap {

/// A closed genus-0 surface with a certified map onto the unit sphere: one row of `sphere` per row of `surface`.
struct MappedSurface {
  RowMatrixX3d surface;  ///< positions in space
  RowMatrixX3i faces;
  RowMatrixX3d sphere;  ///< unit-sphere positions of the same vertices
};

struct SphereLocation {
  int face = -1;                                           ///< row of the faces the locator was built on
  Eigen::Vector3d weights = Eigen::Vector3d::Constant(0);  ///< central-projection barycentrics, >= 0, summing to 1
};

class SphereLocator {
 public:
  /// @param[in] F  #F by 3 triangles of a closed genus-0 surface
  /// @param[in] P  #V by 3 unit-sphere positions of a certified map of it (certify_sphere_map)
  SphereLocator(const Eigen::Ref<const RowMatrixX3i>& F, const Eigen::Ref<const RowMatrixX3d>& P);
  ~SphereLocator();
  SphereLocator(SphereLocator&&) noexcept;
  SphereLocator& operator=(SphereLocator&&) noexcept;

  /// The triangle the ray from the centre along `direction` (non-zero) meets, and its barycentrics there.
  SphereLocation locate(const Eigen::Vector3d& direction) const;

  /// The point of a surface with the faces above and positions X (#V by 3) that the direction maps to.
  Eigen::Vector3d surface_point(const Eigen::Ref<const RowMatrixX3d>& X, const Eigen::Vector3d& direction) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
  RowMatrixX3i faces_;
  RowMatrixX3d sphere_;
};

}  // namespace genusmap
