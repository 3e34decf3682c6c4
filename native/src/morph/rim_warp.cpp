#include "genusmap/morph/rim_warp.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "genusmap/sphere/star_kernel.h"

namespace genusmap {

namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kWidestRim = 0.75 * M_PI;  // radians: no cap's rim lies further from its centre
constexpr double kReach = 1.0;  // a band reaches past its farther rim by this share of its radius, room allowing
constexpr double kFarthest = 0.95 * M_PI;  // a band reaches no further from its centre (polar coordinates end at pi)
constexpr double kLeastReach = 0.05;       // below this the band would squeeze the ring outside the rims too hard
constexpr double kShrink = 0.7;            // a band that meets another, or moves a fixed point, shrinks by this
constexpr double kOverlapSafety = 1.05;    // a band's boundary must stay this far out of another band
constexpr double kUnmoved = 1e-10;         // a fixed point the band moves less than this is left where it is
constexpr double kNearCentre = 1e-9;       // radians: a rim this close to the centre leaves the radial map no room

double wrapped(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0.0 ? a + kTwoPi : a;
}

struct Polar {
  double r, theta;
};

Polar polar(const RimBand& b, const Eigen::Vector3d& x) {
  return {std::atan2(b.centre.cross(x).norm(), b.centre.dot(x)), wrapped(std::atan2(x.dot(b.e2), x.dot(b.e1)))};
}

Eigen::Vector3d point(const RimBand& b, double r, double theta) {
  return (std::cos(r) * b.centre + std::sin(r) * (std::cos(theta) * b.e1 + std::sin(theta) * b.e2)).normalized();
}

/// A closed chain seen from the band's centre: its vertices' directions unwrapped into one increasing turn.
struct StarChain {
  std::vector<Eigen::Vector3d> points;  ///< in increasing direction
  std::vector<double> turn;             ///< per point: its direction, increasing from turn[0] to below turn[0] + 2 pi
};

/// The turn of each step of a closed chain about the band's centre (wrapped to (-pi, pi]), and their sum.
double steps_about(const RimBand& b, const std::vector<Eigen::Vector3d>& chain, std::vector<double>& steps) {
  const size_t n = chain.size();
  steps.resize(n);
  double total = 0.0;
  for (size_t k = 0; k < n; ++k) {
    double d = polar(b, chain[(k + 1) % n]).theta - polar(b, chain[k]).theta;
    if (d > M_PI) d -= kTwoPi;
    if (d <= -M_PI) d += kTwoPi;
    steps[k] = d;
    total += d;
  }
  return total;
}

/// The chain as a star about the centre, or why it is not one.
bool star_chain(const RimBand& b, const std::vector<Eigen::Vector3d>& chain, StarChain& out, std::string& why) {
  if (chain.size() < 3) {
    why = "a rim of fewer than three points";
    return false;
  }
  out.points = chain;
  std::vector<double> steps;
  double total = steps_about(b, out.points, steps);
  if (total < 0.0) {
    std::reverse(out.points.begin(), out.points.end());
    total = steps_about(b, out.points, steps);
  }
  if (std::abs(total - kTwoPi) > 1e-6) {
    why = "a rim that does not go once around its cap's centre";
    return false;
  }
  if (std::any_of(steps.begin(), steps.end(), [](double d) { return !(d > 0.0); })) {
    why = "a rim that is not star-shaped about its cap's centre";
    return false;
  }
  out.turn.resize(out.points.size());
  out.turn[0] = polar(b, out.points[0]).theta;
  for (size_t k = 1; k < out.points.size(); ++k) out.turn[k] = out.turn[k - 1] + steps[k - 1];
  return true;
}

/// The radius at which the direction theta meets the chain's arcs: exact where the arc is a great-circle arc.
double radius_at(const RimBand& b, const StarChain& c, double theta) {
  const double base = c.turn[0];
  const double t = base + wrapped(theta - base);
  const size_t n = c.points.size();
  // the arc k -> k + 1 whose directions span t
  const size_t k =
      static_cast<size_t>(std::upper_bound(c.turn.begin(), c.turn.end(), t) - c.turn.begin()) - 1;  // turn[0] <= t
  const Eigen::Vector3d& p = c.points[k];
  const Eigen::Vector3d& q = c.points[(k + 1) % n];
  const Eigen::Vector3d d = std::cos(theta) * b.e1 + std::sin(theta) * b.e2;
  const Eigen::Vector3d normal = b.centre.cross(d);  // the plane of the great circle through the centre along d
  Eigen::Vector3d x = normal.dot(q) * p - normal.dot(p) * q;
  const double size = x.norm();
  if (size < 1e-14) return polar(b, p).r;  // the direction passes through both ends: p itself
  x /= size;
  if (x.dot(d) < 0.0) x = -x;
  return polar(b, x).r;
}

/// Sample i - 1 and i about the direction theta (cyclically) and the share of the way from the first to the second.
struct Between {
  size_t lo, hi;
  double s;
};

Between between(const RimBand& b, double theta) {
  const size_t n = b.angle.size();
  const size_t i = static_cast<size_t>(std::upper_bound(b.angle.begin(), b.angle.end(), theta) - b.angle.begin());
  const size_t lo = (i + n - 1) % n, hi = i % n;
  double span = b.angle[hi] - b.angle[lo], along = theta - b.angle[lo];
  if (span <= 0.0) span += kTwoPi;
  if (along < 0.0) along += kTwoPi;
  return {lo, hi, span > 0.0 ? along / span : 0.0};
}

double lerp(const std::vector<double>& v, const Between& at) { return v[at.lo] + at.s * (v[at.hi] - v[at.lo]); }

Eigen::Vector3d banded(const RimBand& b, const Eigen::Vector3d& x, bool back) {
  if (b.angle.empty()) return x;
  const Polar p = polar(b, x);
  if (p.r < 1e-300) return x;
  const Between at = between(b, p.theta);
  const double outer = lerp(b.outer, at);
  if (p.r >= outer) return x;
  const double ru = lerp(back ? b.to : b.from, at), rv = lerp(back ? b.from : b.to, at);
  const double r = p.r <= ru ? p.r * rv / ru : rv + (p.r - ru) * (outer - rv) / (outer - ru);
  return point(b, r, p.theta);
}

/// Whether x lies in the band grown by `grow`.
bool inside(const RimBand& b, const Eigen::Vector3d& x, double grow) {
  const Polar p = polar(b, x);
  return p.r < grow * lerp(b.outer, between(b, p.theta));
}

}  // namespace

Eigen::Vector3d RimBand::forward(const Eigen::Vector3d& x) const { return banded(*this, x, false); }

Eigen::Vector3d RimBand::inverse(const Eigen::Vector3d& y) const { return banded(*this, y, true); }

void RimBand::reach(double share) {
  outer.resize(angle.size());
  for (size_t i = 0; i < angle.size(); ++i) outer[i] = std::min((1.0 + share) * std::max(from[i], to[i]), kFarthest);
}

namespace {

/// The mean direction of the chain's points (zero for none).
Eigen::Vector3d mean_direction(const std::vector<Eigen::Vector3d>& chain) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : chain) c += p.normalized();
  return c;
}

void centre_at(RimBand& band, const Eigen::Vector3d& c) {
  band.centre = c.normalized();
  band.e1 = band.centre.unitOrthogonal();
  band.e2 = band.centre.cross(band.e1);
}

/// The deepest direction about which both rims are stars: each rim's arcs, run counter-clockwise about `about`, bound
/// the hemispheres p . (a x b) > 0 a centre must lie in, so the directions are the intersection of those
/// hemispheres (star_kernel_point; a rim with corners, like a square hole's, is a star about no mean direction yet
/// about a region beside it). False if a rim does not go once around `about` or no such direction is found.
bool common_kernel(const RimCurves& rim, const Eigen::Vector3d& about, Eigen::Vector3d& centre) {
  RimBand seen;
  centre_at(seen, about);
  std::vector<std::array<Eigen::Vector3d, 2>> arcs;
  for (const std::vector<Eigen::Vector3d>* chain : {&rim.first, &rim.second}) {
    std::vector<double> steps;
    const double total = steps_about(seen, *chain, steps);
    if (std::abs(std::abs(total) - kTwoPi) > 1e-6) return false;
    const size_t n = chain->size();
    for (size_t k = 0; k < n; ++k) {
      const Eigen::Vector3d p = (*chain)[k].normalized(), q = (*chain)[(k + 1) % n].normalized();
      arcs.push_back(total > 0.0 ? std::array<Eigen::Vector3d, 2>{p, q} : std::array<Eigen::Vector3d, 2>{q, p});
    }
  }
  return star_kernel_point(arcs, &seen.centre, centre);
}

/// The band of one rim pair without its radius (RimBand::reach), or why there is none. Its centre is the first of
/// the given centre, the second rim's mean direction, the first's, the mean of both, and the deepest direction of
/// their common star kernel, about which both rims are stars.
bool band_of(const RimCurves& rim, RimBand& band, std::string& why) {
  const Eigen::Vector3d second = mean_direction(rim.second), first = mean_direction(rim.first);
  const Eigen::Vector3d both = first.normalized() + second.normalized();
  StarChain a, b;
  why = "a rim around no centre";
  auto stars_about = [&](const Eigen::Vector3d& c) {
    if (!(c.norm() > 1e-12)) return false;
    centre_at(band, c);
    std::string reason;
    if (star_chain(band, rim.first, a, reason) && star_chain(band, rim.second, b, reason)) return true;
    if (why == "a rim around no centre") why = reason;  // the first centre's reason is the one reported
    return false;
  };
  bool star = false;
  for (const Eigen::Vector3d& c : {rim.centre, second, first, both})
    if ((star = stars_about(c))) break;
  Eigen::Vector3d deepest;
  if (!star && both.norm() > 1e-12 && common_kernel(rim, both, deepest)) star = stars_about(deepest);
  if (!star) return false;
  why.clear();
  double widest = 0.0;
  for (const std::vector<Eigen::Vector3d>* chain : {&rim.first, &rim.second})
    for (const Eigen::Vector3d& p : *chain) widest = std::max(widest, polar(band, p.normalized()).r);
  if (widest > kWidestRim) {
    why = "a rim too wide for a cap";
    return false;
  }
  band.angle.clear();
  for (const StarChain* chain : {&a, &b})
    for (double t : chain->turn) band.angle.push_back(wrapped(t));
  std::sort(band.angle.begin(), band.angle.end());
  band.angle.erase(
      std::unique(band.angle.begin(), band.angle.end(), [](double a, double b) { return std::abs(a - b) < 1e-13; }),
      band.angle.end());
  band.from.resize(band.angle.size());
  band.to.resize(band.angle.size());
  for (size_t i = 0; i < band.angle.size(); ++i) {
    band.from[i] = radius_at(band, a, band.angle[i]);
    band.to[i] = radius_at(band, b, band.angle[i]);
    if (std::min(band.from[i], band.to[i]) < kNearCentre) {
      why = "a rim that passes through its cap's centre";
      return false;
    }
  }
  return true;
}

/// Points on the band's boundary: at each sample direction and half-way between.
std::vector<Eigen::Vector3d> boundary_points(const RimBand& b) {
  std::vector<Eigen::Vector3d> out;
  const size_t n = b.angle.size();
  for (size_t i = 0; i < n; ++i) {
    out.push_back(point(b, b.outer[i], b.angle[i]));
    double next = b.angle[(i + 1) % n];
    if (next <= b.angle[i]) next += kTwoPi;
    const double mid = 0.5 * (b.angle[i] + next);
    out.push_back(point(b, 0.5 * (b.outer[i] + b.outer[(i + 1) % n]), wrapped(mid)));
  }
  return out;
}

bool overlap(const RimBand& a, const RimBand& b) {
  if (inside(a, b.centre, kOverlapSafety) || inside(b, a.centre, kOverlapSafety)) return true;
  for (const Eigen::Vector3d& x : boundary_points(a))
    if (inside(b, x, kOverlapSafety)) return true;
  for (const Eigen::Vector3d& x : boundary_points(b))
    if (inside(a, x, kOverlapSafety)) return true;
  return false;
}

/// Whether the band moves a point that must stay: a fixed point, or a point of another rim.
bool moves_any(const RimBand& b, const std::vector<Eigen::Vector3d>& points) {
  for (const Eigen::Vector3d& x : points)
    if (inside(b, x, 1.0) && (b.forward(x) - x).norm() > kUnmoved) return true;
  return false;
}

}  // namespace

RimFit fit_rims(const std::vector<RimCurves>& rims, const std::vector<Eigen::Vector3d>& fixed) {
  RimFit fit;
  const size_t n = rims.size();
  std::vector<RimBand> bands(n);
  std::vector<double> share(n, kReach);
  fit.skipped.assign(n, "");
  for (size_t i = 0; i < n; ++i) band_of(rims[i], bands[i], fit.skipped[i]);
  std::vector<char> live(n);
  for (size_t i = 0; i < n; ++i) live[i] = fit.skipped[i].empty();
  // what band i must leave where it is: the fixed points and every other rim's points
  std::vector<std::vector<Eigen::Vector3d>> keep(n);
  for (size_t i = 0; i < n; ++i) {
    if (!live[i]) continue;
    for (const Eigen::Vector3d& f : fixed) keep[i].push_back(f.normalized());
    for (size_t j = 0; j < n; ++j)
      if (j != i)
        for (const std::vector<Eigen::Vector3d>* chain : {&rims[j].first, &rims[j].second})
          for (const Eigen::Vector3d& p : *chain) keep[i].push_back(p.normalized());
  }
  auto give_up = [&](size_t i) {
    live[i] = 0;
    bands[i].reach(1e-6);  // what still moves with next to no ring outside the rims lies between them
    fit.skipped[i] = moves_any(bands[i], keep[i]) ? "a landmark or another rim lies between the rims"
                                                  : "no room around the rim (another rim or a landmark is too near)";
  };
  for (size_t i = 0; i < n; ++i) {
    if (!live[i]) continue;
    for (bands[i].reach(share[i]); live[i] && moves_any(bands[i], keep[i]); bands[i].reach(share[i]))
      if ((share[i] *= kShrink) < kLeastReach) give_up(i);
  }
  // disjoint bands: two that meet both shrink
  for (bool met = true; met;) {
    met = false;
    for (size_t i = 0; i < n; ++i)
      for (size_t j = i + 1; j < n; ++j) {
        if (!live[i] || !live[j] || !overlap(bands[i], bands[j])) continue;
        met = true;
        for (size_t k : {i, j}) {
          if ((share[k] *= kShrink) < kLeastReach) give_up(k);
          bands[k].reach(share[k]);
        }
      }
  }
  for (size_t i = 0; i < n; ++i)
    if (live[i]) fit.bands.push_back(std::move(bands[i]));
  return fit;
}

}  // namespace genusmap
