#include "genusmap/morph/landmark_warp.h"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "genusmap/morph/sphere_alignment.h"

namespace genusmap {

namespace {

constexpr double kWidestBump = 1.0;       // chord length: a lone landmark's bump spans about a hemisphere
constexpr double kBumpShare = 0.75;       // a bump's width over the chord to the nearest other landmark
constexpr double kStepLipschitz = 0.5;    // each step's field stays below this Lipschitz bound
constexpr double kArrived = 1e-13;        // radians: a landmark this close to its partner has arrived
constexpr double kDistinct = 1e-9;        // chord: two landmarks closer than this are one point
constexpr double kNegligibleBump = 40.0;  // exp(-40) = 4e-18: a bump adds nothing this far out
constexpr int kInverseIterations = 100;   // a contraction by 1/2 or better gains 1e-30 in 100

/// The rotation vector (axis times angle) that carries unit a to unit b along their great circle.
Eigen::Vector3d rotation_vector(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d axis = a.cross(b);
  const double s = axis.norm(), c = a.dot(b);
  if (s < 1e-300) return c > 0.0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(M_PI * a.unitOrthogonal());
  return std::atan2(s, c) * axis / s;
}

// x turned about the axis of w by |w| (Rodrigues' formula), back on the unit sphere.
Eigen::Vector3d rotated(const Eigen::Vector3d& x, const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle == 0.0) return x;
  const Eigen::Vector3d k = w / angle;
  const double c = std::cos(angle), s = std::sin(angle);
  return (c * x + s * k.cross(x) + ((1.0 - c) * k.dot(x)) * k).normalized();
}

void check_landmarks(const MappedSurface& a, const MappedSurface& b, const std::vector<std::array<int, 2>>& pairs) {
  std::vector<char> used_a(static_cast<size_t>(a.sphere.rows()), 0), used_b(static_cast<size_t>(b.sphere.rows()), 0);
  for (size_t i = 0; i < pairs.size(); ++i) {
    const auto [va, vb] = pairs[i];
    if (va < 0 || va >= a.sphere.rows() || vb < 0 || vb >= b.sphere.rows())
      throw std::invalid_argument("warp_to_landmarks: landmark " + std::to_string(i) + " names a vertex out of range");
    if (used_a[static_cast<size_t>(va)]++ || used_b[static_cast<size_t>(vb)]++)
      throw std::invalid_argument("warp_to_landmarks: landmark " + std::to_string(i) +
                                  " uses a vertex another landmark uses");
  }
}

void check_distinct(const std::vector<Eigen::Vector3d>& points, const char* side) {
  for (size_t i = 0; i < points.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if ((points[i] - points[j]).norm() < kDistinct)
        throw std::invalid_argument("warp_to_landmarks: landmarks " + std::to_string(j) + " and " + std::to_string(i) +
                                    " lie at one point of the " + side + " sphere");
}

/// The rotation that best carries the landmarks p onto their partners q.
Eigen::Matrix3d landmark_turn(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& q) {
  if (p.empty()) return Eigen::Matrix3d::Identity();
  if (p.size() == 1) {
    const Eigen::Vector3d w = rotation_vector(p[0], q[0]);
    const double angle = w.norm();
    return angle > 0.0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  }
  return best_rotation(p, q);
}

/// The field that rotates each landmark (now at c) by the rotation vector w, bumps centred on the landmarks.
SphereWarp::Step interpolating_step(const std::vector<Eigen::Vector3d>& c, const std::vector<Eigen::Vector3d>& w) {
  SphereWarp::Step step;
  step.centres = c;
  const auto k = static_cast<Eigen::Index>(c.size());
  for (size_t j = 0; j < c.size(); ++j) {
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < c.size(); ++i)
      if (i != j) nearest = std::min(nearest, (c[i] - c[j]).norm());
    const double width = std::min(kWidestBump, kBumpShare * nearest);
    step.width2.push_back(2.0 * width * width);
  }
  step.coefficients.assign(c.size(), Eigen::Vector3d::Zero());
  Eigen::MatrixXd K(k, k), W(k, 3);
  for (Eigen::Index i = 0; i < k; ++i) {
    for (Eigen::Index j = 0; j < k; ++j) {
      const auto jj = static_cast<size_t>(j);
      K(i, j) = std::exp(-(c[static_cast<size_t>(i)] - c[jj]).squaredNorm() / step.width2[jj]);
    }
    W.row(i) = w[static_cast<size_t>(i)].transpose();
  }
  const Eigen::MatrixXd C = K.colPivHouseholderQr().solve(W);
  for (Eigen::Index j = 0; j < k; ++j) step.coefficients[static_cast<size_t>(j)] = C.row(j).transpose();
  return step;
}

}  // namespace

Eigen::Vector3d SphereWarp::Step::field(const Eigen::Vector3d& x) const {
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  for (size_t j = 0; j < centres.size(); ++j) {
    const double e = (x - centres[j]).squaredNorm() / width2[j];
    if (e < kNegligibleBump) w += std::exp(-e) * coefficients[j];
  }
  return w;
}

double SphereWarp::Step::lipschitz() const {
  // |d/dx exp(-|x - c|^2 / (2 s^2))| peaks at |x - c| = s with the value exp(-1/2) / s
  double bound = 0.0;
  for (size_t j = 0; j < centres.size(); ++j)
    bound += coefficients[j].norm() * std::exp(-0.5) / std::sqrt(0.5 * width2[j]);
  return bound;
}

Eigen::Vector3d SphereWarp::flow(const Eigen::Vector3d& x) const {
  Eigen::Vector3d y = x;
  for (const Step& step : steps) y = rotated(y, step.field(y));
  return y;
}

Eigen::Vector3d SphereWarp::unflow(const Eigen::Vector3d& y) const {
  Eigen::Vector3d x = y;
  for (auto step = steps.rbegin(); step != steps.rend(); ++step) {
    // z with exp(omega(z)) z = x: z = exp(-omega(z)) x, a contraction in z for a Lipschitz bound below 1
    Eigen::Vector3d z = rotated(x, -step->field(x));
    double last = std::numeric_limits<double>::infinity();
    for (int i = 0; i < kInverseIterations; ++i) {
      const Eigen::Vector3d next = rotated(x, -step->field(z));
      const double change = (next - z).norm();
      z = next;
      if (change < 1e-15 || change >= last) break;  // converged, or down to rounding
      last = change;
    }
    x = z;
  }
  return x;
}

Eigen::Vector3d SphereWarp::forward(const Eigen::Vector3d& p) const {
  Eigen::Vector3d x = (turn * p).normalized();
  for (const RimBand& band : pre_bands) x = band.forward(x);
  x = flow(x);
  for (const RimBand& band : bands) x = band.forward(x);
  return x;
}

Eigen::Vector3d SphereWarp::inverse(const Eigen::Vector3d& q) const {
  Eigen::Vector3d x = q.normalized();
  for (auto band = bands.rbegin(); band != bands.rend(); ++band) x = band->inverse(x);
  x = unflow(x);
  for (auto band = pre_bands.rbegin(); band != pre_bands.rend(); ++band) x = band->inverse(x);
  return (turn.transpose() * x).normalized();
}

LandmarkWarp warp_to_landmarks(const MappedSurface& a, const MappedSurface& b, const Eigen::Matrix3d& rotation,
                               const std::vector<std::array<int, 2>>& landmarks, const LandmarkWarpOptions& options) {
  check_landmarks(a, b, landmarks);
  LandmarkWarp out;
  std::vector<Eigen::Vector3d> here, goal;
  for (const auto& [va, vb] : landmarks) {
    here.push_back(a.sphere.row(va).transpose().normalized());
    // the same expression common_mesh inserts b's vertices at, so that each landmark merges with its partner
    goal.push_back((rotation.transpose() * b.sphere.row(vb).transpose()).normalized());
  }
  check_distinct(here, "first");
  check_distinct(goal, "second");
  const std::vector<Eigen::Vector3d> start = here;
  out.warp.turn = landmark_turn(here, goal);
  for (Eigen::Vector3d& c : here) c = (out.warp.turn * c).normalized();
  // per landmark, the rotation still to go, and the largest of them
  std::vector<Eigen::Vector3d> whole(here.size());
  auto left = [&] {
    double most = 0.0;
    for (size_t i = 0; i < here.size(); ++i) {
      whole[i] = rotation_vector(here[i], goal[i]);
      most = std::max(most, whole[i].norm());
    }
    return most;
  };
  out.largest_move = left();
  for (double most = out.largest_move; most > kArrived; most = left()) {
    if (static_cast<int>(out.warp.steps.size()) >= options.max_steps)
      throw std::invalid_argument("warp_to_landmarks: the landmarks are not reached after " +
                                  std::to_string(options.max_steps) +
                                  " flow steps (landmarks far out of order between the two shapes, or very close "
                                  "together on one and far apart on the other)");
    SphereWarp::Step step = interpolating_step(here, whole);
    const double bound = step.lipschitz();
    const double h = bound > kStepLipschitz ? kStepLipschitz / bound : 1.0;
    // the interpolation is linear in the rotations asked for: a step of h of the way has h times the coefficients
    for (Eigen::Vector3d& c : step.coefficients) c *= h;
    for (size_t i = 0; i < here.size(); ++i) here[i] = h < 1.0 ? rotated(here[i], h * whole[i]) : goal[i];
    out.warp.steps.push_back(std::move(step));
  }
  for (size_t i = 0; i < start.size(); ++i) {
    out.worst_inverse = std::max(out.worst_inverse, (out.warp.inverse(goal[i]) - start[i]).norm());
    out.worst_inverse = std::max(out.worst_inverse, (out.warp.forward(start[i]) - goal[i]).norm());
  }
  return out;
}

std::vector<std::string> warp_rims(const MappedSurface& a, const MappedSurface& b, const Eigen::Matrix3d& rotation,
                                   const std::vector<RimRows>& rims, const std::vector<std::array<int, 2>>& landmarks,
                                   SphereWarp& warp) {
  auto row = [](const MappedSurface& s, int r) -> Eigen::Vector3d {
    if (r < 0 || r >= s.sphere.rows()) throw std::invalid_argument("warp_rims: a rim row is out of range");
    return s.sphere.row(r).transpose().normalized();
  };
  auto of_b = [&](int r) -> Eigen::Vector3d { return (rotation.transpose() * row(b, r)).normalized(); };
  auto turned = [&](int r) -> Eigen::Vector3d { return (warp.turn * row(a, r)).normalized(); };
  auto unflowed = [&](int r) -> Eigen::Vector3d { return warp.unflow(of_b(r)); };
  // a rim pair with a's points and b's points (and the caps' centre) as the given maps place them
  auto curves = [&](const RimRows& rim, auto&& first, auto&& second) {
    RimCurves c;
    for (int r : rim.a) c.first.push_back(first(r));
    for (int r : rim.b) c.second.push_back(second(r));
    if (rim.b_centre >= 0) c.centre = second(rim.b_centre);
    return c;
  };
  // after the flow: a's rims carried by the whole warp so far, b's as they are
  std::vector<RimCurves> after;
  for (const RimRows& rim : rims)
    after.push_back(curves(
        rim, [&](int r) { return warp.forward(row(a, r)); }, of_b));
  // the caps' centres may move: the caps are what the rims bound, and no morph keeps them
  std::vector<char> centre(static_cast<size_t>(b.sphere.rows()), 0);
  for (const RimRows& rim : rims)
    if (rim.b_centre >= 0) centre[static_cast<size_t>(rim.b_centre)] = 1;
  std::vector<Eigen::Vector3d> fixed_after, fixed_before;  // the landmarks after and before the flow
  for (const auto& [va, vb] : landmarks) {
    if (centre[static_cast<size_t>(vb)]) continue;
    fixed_after.push_back(of_b(vb));
    fixed_before.push_back(turned(va));
  }
  RimFit fit = fit_rims(after, fixed_after);
  std::vector<std::string> skipped = fit.skipped;
  for (RimBand& band : fit.bands) warp.bands.push_back(std::move(band));
  if (std::all_of(skipped.begin(), skipped.end(), [](const std::string& why) { return why.empty(); })) return skipped;
  // before the flow, for the rims left: a's rims turned, b's taken back through the flow; a's rims carried after the
  // flow stay where they are (as the landmarks), which keeps their bands after the flow exact
  std::vector<size_t> left;
  std::vector<RimCurves> before;
  for (size_t i = 0; i < rims.size(); ++i) {
    if (skipped[i].empty()) {
      for (int r : rims[i].a) fixed_before.push_back(turned(r));
      continue;
    }
    before.push_back(curves(rims[i], turned, unflowed));
    left.push_back(i);
  }
  RimFit early = fit_rims(before, fixed_before);
  size_t band = 0;
  for (size_t k = 0; k < left.size(); ++k) {
    if (!early.skipped[k].empty()) continue;  // the reason after the flow is the one reported
    skipped[left[k]].clear();
    warp.pre_bands.push_back(std::move(early.bands[band++]));
  }
  return skipped;
}

}  // namespace genusmap
