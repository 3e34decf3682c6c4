#include "genusmap/morph/sphere_alignment.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <array>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace genusmap {

namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;

/// A surface's area centre and the square root of its area: the frame its samples are compared in.
struct ShapeFrame {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double scale = 1.0;
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< principal axes (columns), by increasing variance
};

ShapeFrame shape_frame(const MappedSurface& s) {
  ShapeFrame frame;
  double area = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
    const Eigen::Vector3d a = s.surface.row(s.faces(f, 0)), b = s.surface.row(s.faces(f, 1)),
                          c = s.surface.row(s.faces(f, 2));
    const double A = 0.5 * (b - a).cross(c - a).norm();
    area += A;
    moment += A * (a + b + c) / 3.0;
  }
  if (!(area > 0.0)) throw std::invalid_argument("align_spheres: a surface has no area");
  frame.centre = moment / area;
  frame.scale = std::sqrt(area);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
    const Eigen::Vector3d a = s.surface.row(s.faces(f, 0)), b = s.surface.row(s.faces(f, 1)),
                          c = s.surface.row(s.faces(f, 2));
    const double A = 0.5 * (b - a).cross(c - a).norm();
    for (const Eigen::Vector3d& p : {a, b, c}) {
      const Eigen::Vector3d d = (p - frame.centre) / frame.scale;
      covariance += (A / 3.0) * d * d.transpose();
    }
  }
  frame.axes = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvectors();
  return frame;
}

}  // namespace

Eigen::Matrix3d best_rotation(const std::vector<Eigen::Vector3d>& x, const std::vector<Eigen::Vector3d>& y) {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < x.size(); ++i) H += x[i] * y[i].transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixV() * D * svd.matrixU().transpose();
}

namespace {

/// The samples of one surface: directions' surface points in the surface's normalised frame.
std::vector<Eigen::Vector3d> normalised_points(const MappedSurface& s, const SphereLocator& locator,
                                               const ShapeFrame& frame, const std::vector<Eigen::Vector3d>& dirs) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(dirs.size());
  for (const Eigen::Vector3d& d : dirs)
    points.push_back((locator.surface_point(s.surface, d) - frame.centre) / frame.scale);
  return points;
}

/// The points of a cloud in an R-tree (Boost.Geometry): the index of the one nearest to a query point.
class NearestPoint {
 public:
  explicit NearestPoint(const std::vector<Eigen::Vector3d>& cloud) {
    std::vector<Entry> entries;
    entries.reserve(cloud.size());
    for (size_t j = 0; j < cloud.size(); ++j) entries.emplace_back(point(cloud[j]), j);
    tree_ = Tree(entries.begin(), entries.end());  // bulk-loaded (packed)
  }
  size_t operator()(const Eigen::Vector3d& p) const {
    Entry found;
    tree_.query(bgi::nearest(point(p), 1), &found);
    return found.second;
  }

 private:
  using Point = bg::model::point<double, 3, bg::cs::cartesian>;
  using Entry = std::pair<Point, size_t>;
  using Tree = bgi::rtree<Entry, bgi::quadratic<16>>;
  static Point point(const Eigen::Vector3d& p) { return Point(p[0], p[1], p[2]); }
  Tree tree_;
};

}  // namespace

std::vector<Eigen::Vector3d> fibonacci_directions(int n) {
  if (n < 1) throw std::invalid_argument("fibonacci_directions: need at least one direction");
  std::vector<Eigen::Vector3d> dirs;
  dirs.reserve(static_cast<size_t>(n));
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    dirs.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return dirs;
}

SphereAlignment align_spheres(const MappedSurface& a, const MappedSurface& b, const SphereAlignmentOptions& options) {
  const SphereLocator locate_a(a.faces, a.sphere), locate_b(b.faces, b.sphere);
  const ShapeFrame frame_a = shape_frame(a), frame_b = shape_frame(b);
  const std::vector<Eigen::Vector3d> dirs = fibonacci_directions(std::max(16, options.samples));
  const std::vector<Eigen::Vector3d> xa = normalised_points(a, locate_a, frame_a, dirs);
  const std::vector<Eigen::Vector3d> xb = normalised_points(b, locate_b, frame_b, dirs);

  std::vector<Eigen::Matrix3d> starts{Eigen::Matrix3d::Identity()};
  for (const std::array<double, 2>& s : std::array<std::array<double, 2>, 4>{{{1, 1}, {1, -1}, {-1, 1}, {-1, -1}}}) {
    Eigen::Matrix3d D = Eigen::Vector3d(s[0], s[1], 1.0).asDiagonal();
    Eigen::Matrix3d turn = frame_b.axes * D * frame_a.axes.transpose();
    if (turn.determinant() < 0.0) {
      D(2, 2) = -1.0;
      turn = frame_b.axes * D * frame_a.axes.transpose();
    }
    starts.push_back(turn);
  }

  SphereAlignment best;
  best.residual = std::numeric_limits<double>::infinity();
  const NearestPoint nearest_b(xb);
  std::vector<Eigen::Vector3d> paired_dirs(dirs.size()), paired_points(dirs.size());
  for (size_t start = 0; start < starts.size(); ++start) {
    Eigen::Matrix3d turn = starts[start];
    for (int it = 0; it < std::max(1, options.iterations); ++it) {
      for (size_t i = 0; i < dirs.size(); ++i) paired_dirs[i] = dirs[nearest_b(turn * xa[i])];
      const Eigen::Matrix3d rotation = best_rotation(dirs, paired_dirs);
      double sum = 0.0;
      for (size_t i = 0; i < dirs.size(); ++i) {
        paired_points[i] = (locate_b.surface_point(b.surface, rotation * dirs[i]) - frame_b.centre) / frame_b.scale;
        sum += (turn * xa[i] - paired_points[i]).squaredNorm();
      }
      const double residual = std::sqrt(sum / static_cast<double>(dirs.size()));
      if (residual < best.residual) {
        best.rotation = rotation;
        best.shape_turn = turn;
        best.residual = residual;
        best.start = static_cast<int>(start);
      }
      turn = best_rotation(xa, paired_points);
    }
  }
  return best;
}

}  // namespace genusmap
