#include "genusmap/cut/loop_kind.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace genusmap {

namespace {

// Generalized winding number of the closed surface around p (1 inside, 0 outside, sign by orientation).
double winding_number(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                      const Eigen::RowVector3d& p) {
  double total = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = (V.row(F(f, 0)) - p).transpose(), b = (V.row(F(f, 1)) - p).transpose(),
                          c = (V.row(F(f, 2)) - p).transpose();
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * M_PI);
}

Eigen::RowVector3d centroid(const Eigen::Ref<const RowMatrixX3d>& V, const std::vector<int>& loop) {
  Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
  for (int v : loop) c += V.row(v);
  return c / static_cast<double>(loop.size());
}

// Loops told by the winding number before the tree is built: below this many, its O(faces) sums cost less than
// building the tree.
constexpr int kDirectCalls = 8;

}  // namespace

LoopKind classify_loop(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                       const std::vector<int>& loop) {
  return std::abs(winding_number(V, F, centroid(V, loop))) > 0.5 ? LoopKind::handle : LoopKind::tunnel;
}

struct LoopClassifier::Tree {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
  explicit Tree(Mesh m) : mesh(std::move(m)), side(mesh) {}
  Mesh mesh;
  CGAL::Side_of_triangle_mesh<Mesh, Kernel> side;
};

LoopClassifier::LoopClassifier(const RowMatrixX3d& V, const RowMatrixX3i& F) : V_(V), F_(F) {}
LoopClassifier::~LoopClassifier() = default;

LoopKind LoopClassifier::operator()(const std::vector<int>& loop) {
  if (loop.empty()) throw std::invalid_argument("LoopClassifier needs a loop with vertices");
  if (!tree_ && !tree_failed_ && ++calls_ > kDirectCalls) {
    Tree::Mesh mesh;
    std::vector<Tree::Mesh::Vertex_index> vertex;
    vertex.reserve(static_cast<size_t>(V_.rows()));
    for (Eigen::Index v = 0; v < V_.rows(); ++v) vertex.push_back(mesh.add_vertex({V_(v, 0), V_(v, 1), V_(v, 2)}));
    for (Eigen::Index f = 0; f < F_.rows() && !tree_failed_; ++f)
      tree_failed_ = mesh.add_face(vertex[F_(f, 0)], vertex[F_(f, 1)], vertex[F_(f, 2)]) == Tree::Mesh::null_face();
    if (!tree_failed_ && CGAL::is_closed(mesh))
      tree_ = std::make_unique<Tree>(std::move(mesh));
    else
      tree_failed_ = true;
  }
  if (tree_) {
    const Eigen::RowVector3d c = centroid(V_, loop);
    const CGAL::Bounded_side side = tree_->side(Tree::Kernel::Point_3(c.x(), c.y(), c.z()));
    if (side == CGAL::ON_BOUNDED_SIDE) return LoopKind::handle;
    if (side == CGAL::ON_UNBOUNDED_SIDE) return LoopKind::tunnel;
  }
  return classify_loop(V_, F_, loop);
}

}  // namespace genusmap
