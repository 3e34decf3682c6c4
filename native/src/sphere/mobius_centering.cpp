#include "genusmap/sphere/mobius_centering.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace genusmap {

namespace {

// The longest step |c| taken at once: psi_c with |c| near 1 squeezes almost the whole sphere into a point, so a far
// centre is reached in several moderate steps instead.
constexpr double kMaxStep = 0.5;

Eigen::Vector3d weighted_centre(const RowMatrixX3d& P, const Eigen::Ref<const Eigen::VectorXd>& weight) {
  return P.transpose() * weight;
}

}  // namespace

Eigen::Vector3d mobius_push(const Eigen::Vector3d& x, const Eigen::Vector3d& c) {
  const Eigen::Vector3d y = x + c;
  return (1.0 - c.squaredNorm()) * y / y.squaredNorm() + c;
}

MobiusCentering mobius_center(RowMatrixX3d& P, const Eigen::Ref<const Eigen::VectorXd>& weight, double tolerance,
                              int max_iterations) {
  if (weight.size() != P.rows()) throw std::invalid_argument("mobius_center needs one weight per point");
  const double total = weight.sum();
  if (!(total > 0.0)) throw std::invalid_argument("mobius_center needs weights with a positive sum");
  const Eigen::VectorXd w = weight / total;
  MobiusCentering result;
  Eigen::Vector3d mu = weighted_centre(P, w);
  result.initial_offset = result.offset = mu.norm();
  for (; result.iterations < max_iterations && result.offset > tolerance; ++result.iterations) {
    // Newton step: the weighted centre's derivative at c = 0 is 2 sum w (I - x x^T).
    const Eigen::Matrix3d M = 2.0 * (Eigen::Matrix3d::Identity() - P.transpose() * w.asDiagonal() * P);
    Eigen::Vector3d c = -M.ldlt().solve(mu);
    if (!c.allFinite()) break;
    if (c.norm() > kMaxStep) c *= kMaxStep / c.norm();
    RowMatrixX3d moved(P.rows(), 3);
    for (Eigen::Index i = 0; i < P.rows(); ++i) moved.row(i) = mobius_push(P.row(i).transpose(), c).normalized();
    const Eigen::Vector3d next = weighted_centre(moved, w);
    if (!(next.norm() < result.offset)) {
      // The linearisation overshot (points crowded near -c): halve the step until the centre comes nearer.
      bool improved = false;
      for (int halving = 0; halving < 30 && !improved; ++halving) {
        c *= 0.5;
        for (Eigen::Index i = 0; i < P.rows(); ++i) moved.row(i) = mobius_push(P.row(i).transpose(), c).normalized();
        const Eigen::Vector3d trial = weighted_centre(moved, w);
        if (trial.norm() < result.offset) {
          improved = true;
          mu = trial;
        }
      }
      if (!improved) break;
    } else {
      mu = next;
    }
    P.swap(moved);
    result.offset = mu.norm();
  }
  return result;
}

}  // namespace genusmap
