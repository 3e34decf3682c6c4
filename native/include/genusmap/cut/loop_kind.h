#pragma once
/// @file loop_kind.h
/// Whether a closed loop on a closed surface is a handle loop (it spans a disk inside the solid) or a tunnel loop (a
/// disk outside), told by the side of the surface its vertex centroid lies on: inside the solid for a handle loop,
/// outside for a tunnel loop.

#include <array>
#include <memory>
#include <vector>

#include "genusmap/common/enum_names.h"
#include "genusmap/common/types.h"

namespace genusmap {

/// What a loop cuts (HandleLoop::kind, CutLoop::kind): a handle loop spans a disk inside the solid, a tunnel loop one
/// outside it.
enum class LoopKind { handle, tunnel, unknown };
template <>
struct EnumNames<LoopKind> {
  static constexpr const char* option = "loop kind";
  static constexpr std::array<EnumName<LoopKind>, 3> names{
      {{LoopKind::handle, "handle"}, {LoopKind::tunnel, "tunnel"}, {LoopKind::unknown, "unknown"}}};
};

/// The kind of one loop, by the winding number of the surface around the loop's vertex centroid (|w| > 1/2: inside).
/// @param[in] V, F  a closed oriented surface (a bordered one with its holes closed, e.g. by fill_holes)
/// @param[in] loop  vertex indices of the loop
LoopKind classify_loop(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                       const std::vector<int>& loop);

/// The same for many loops on one surface. The first few are told by the winding number (a sum over every face);
/// from then on by a ray from the centroid counted against an AABB tree of the faces built once
/// (CGAL::Side_of_triangle_mesh), which gives the same answer on a closed surface without self-intersections, where
/// the winding number is 0 or 1. A centroid on the surface itself, or a surface CGAL cannot hold (a non-manifold
/// vertex), is told by the winding number.
class LoopClassifier {
 public:
  /// V and F are referenced, not copied: they must outlive the classifier.
  LoopClassifier(const RowMatrixX3d& V, const RowMatrixX3i& F);
  ~LoopClassifier();
  LoopClassifier(const LoopClassifier&) = delete;
  LoopClassifier& operator=(const LoopClassifier&) = delete;
  LoopKind operator()(const std::vector<int>& loop);

 private:
  struct Tree;
  const RowMatrixX3d& V_;
  const RowMatrixX3i& F_;
  int calls_ = 0;
  bool tree_failed_ = false;
  std::unique_ptr<Tree> tree_;
};

}  // namespace genusmap
