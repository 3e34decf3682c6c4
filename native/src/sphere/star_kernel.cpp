#include "genusmap/sphere/star_kernel.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace genusmap {

namespace {

constexpr size_t kTripleSearchEdges = 16;  // every triple of great circles is tried up to this many edges
constexpr int kClimbSteps = 200;

// How deep p is in the kernel: its smallest p . n over the great circles' unit normals n (the sine of its angular
// distance to the nearest one; negative outside).
double depth(const std::vector<Eigen::Vector3d>& normals, const Eigen::Vector3d& p, size_t* nearest = nullptr) {
  double low = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < normals.size(); ++i) {
    const double d = p.dot(normals[i]);
    if (d < low) {
      low = d;
      if (nearest) *nearest = i;
    }
  }
  return low;
}

// The point equally far from three great circles (p . n_i = p . n_j = p . n_l on the unit sphere) that is deepest
// among all triples.
bool deepest_by_triples(const std::vector<Eigen::Vector3d>& normals, Eigen::Vector3d& best) {
  double best_depth = 0.0;
  bool found = false;
  for (size_t i = 0; i < normals.size(); ++i)
    for (size_t j = i + 1; j < normals.size(); ++j)
      for (size_t l = j + 1; l < normals.size(); ++l) {
        Eigen::Vector3d p = (normals[i] - normals[j]).cross(normals[j] - normals[l]);
        const double length = p.norm();
        if (!(length > 1e-300)) continue;
        p /= length;
        if (p.dot(normals[i]) < 0.0) p = -p;
        const double d = p.dot(normals[i]);
        if (!(d > best_depth) || depth(normals, p) < d * (1.0 - 1e-9)) continue;
        best_depth = d;
        best = p;
        found = true;
      }
  return found;
}

// Climbs from any point towards the deepest one (from outside the kernel, into it). The smallest depth is not
// smooth where two great circles are equally near, so the step follows the gradient of a soft minimum (the normals
// weighted by exp(-(depth - smallest) / tau), tau a tenth of the smallest depth): near a corner of the kernel it
// heads between the circles instead of towards one of them. A step is kept only if the point gets deeper.
void climb(const std::vector<Eigen::Vector3d>& normals, Eigen::Vector3d& p, double step) {
  double d = depth(normals, p);
  for (int k = 0; k < kClimbSteps && step > 1e-14; ++k) {
    const double tau = std::max(0.1 * std::abs(d), 1e-15);
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& n : normals) direction += std::exp(-(p.dot(n) - d) / tau) * n;
    direction -= direction.dot(p) * p;
    const double length = direction.norm();
    if (!(length > 0.0)) break;
    const Eigen::Vector3d next = (p + (step / length) * direction).normalized();
    const double next_depth = depth(normals, next);
    if (next_depth > d) {
      p = next;
      d = next_depth;
      step *= 1.5;
    } else {
      step *= 0.5;
    }
  }
}

}  // namespace

bool star_kernel_point(const std::vector<std::array<Eigen::Vector3d, 2>>& link, const Eigen::Vector3d* start,
                       Eigen::Vector3d& point) {
  std::vector<Eigen::Vector3d> normals;
  double shortest = 2.0;
  for (const auto& edge : link) {
    const Eigen::Vector3d n = edge[0].cross(edge[1]);
    const double length = n.norm();
    if (!(length > 0.0)) return false;  // a zero-length link edge: no half-space to be in
    normals.push_back(n / length);
    shortest = std::min(shortest, (edge[1] - edge[0]).norm());
  }
  if (normals.size() < 3) return false;
  if (normals.size() <= kTripleSearchEdges && deepest_by_triples(normals, point)) return true;
  if (!start) return false;
  point = start->normalized();
  climb(normals, point, 0.25 * shortest);
  return depth(normals, point) > 0.0;
}

}  // namespace genusmap
