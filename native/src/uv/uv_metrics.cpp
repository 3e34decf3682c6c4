#include "genusmap/uv/uv_metrics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "common/union_find.h"
#include "genusmap/geometry/triangle_kernels.h"

namespace genusmap {

CornerUV corner_uv(const Eigen::Ref<const RowMatrixX3i>& F, const Eigen::Ref<const RowMatrixX2d>& uv) {
  CornerUV out(F.rows(), 6);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      out(t, 2 * k) = uv(F(t, k), 0);
      out(t, 2 * k + 1) = uv(F(t, k), 1);
    }
  return out;
}

VectorXi uv_charts(const Eigen::Ref<const RowMatrixX3i>& F, const Eigen::Ref<const CornerUV>& uv, int& count) {
  const Eigen::Index m = F.rows();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (Eigen::Index t = 0; t < m; ++t)
    for (int c = 0; c < 6; ++c)
      if (std::isfinite(uv(t, c))) lo = std::min(lo, uv(t, c)), hi = std::max(hi, uv(t, c));
  const double tol = hi > lo ? 1e-6 * (hi - lo) : 0.0;
  UnionFind sets(static_cast<int>(m));
  // edge (a < b) -> the first triangle corner pair seen on it
  std::unordered_map<std::uint64_t, std::vector<std::array<int, 2>>> seen;  // (triangle, side)
  seen.reserve(static_cast<size_t>(2 * m));
  auto same = [&](Eigen::Index t, int ct, Eigen::Index s, int cs) {
    return std::abs(uv(t, 2 * ct) - uv(s, 2 * cs)) <= tol && std::abs(uv(t, 2 * ct + 1) - uv(s, 2 * cs + 1)) <= tol;
  };
  for (Eigen::Index t = 0; t < m; ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = F(t, k), b = F(t, (k + 1) % 3);
      const std::uint64_t key =
          (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
      auto& list = seen[key];
      for (const auto& [s, side] : list) {
        // corners of a and b in triangle s
        const int sa = F(s, side) == a ? side : (side + 1) % 3;
        const int sb = F(s, side) == a ? (side + 1) % 3 : side;
        if (same(t, k, s, sa) && same(t, (k + 1) % 3, s, sb)) sets.unite(static_cast<int>(t), s);
      }
      list.push_back({static_cast<int>(t), k});
    }
  VectorXi chart(m);
  std::vector<int> id(static_cast<size_t>(m), -1);
  count = 0;
  for (Eigen::Index t = 0; t < m; ++t) {
    const int r = sets.find(static_cast<int>(t));
    if (id[r] < 0) id[r] = count++;
    chart[t] = id[r];
  }
  return chart;
}

namespace {

// Centre and half of the largest side of a bounding box, computed so that nothing overflows for finite input.
struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  void add(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Eigen::Vector3d centre() const { return 0.5 * lo + 0.5 * hi; }
  double half_size() const { return lo[0] <= hi[0] ? (0.5 * hi - 0.5 * lo).maxCoeff() : 0.0; }
};

}  // namespace

UVMetrics uv_metrics(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                     const Eigen::Ref<const CornerUV>& uv, const VectorXi& chart, bool overlaps) {
  const Eigen::Index m = F.rows();
  UVMetrics out;
  int charts = 0;
  for (Eigen::Index t = 0; t < m; ++t) charts = std::max(charts, chart[t] + 1);
  out.charts = charts;
  // Every quantity below is scale invariant, so both sides are first brought to a unit frame: the 3D triangles by
  // their bounding box, each chart's UVs by the chart's bounding box. Determinants of UVs at 1e300 or 1e-300 would
  // otherwise overflow or underflow (every triangle "flipped" or "collapsed").
  Box box3;
  std::vector<Box> box2(static_cast<size_t>(charts));
  for (Eigen::Index t = 0; t < m; ++t) {
    if (chart[t] < 0) continue;
    for (int k = 0; k < 3; ++k) {
      box3.add(V.row(F(t, k)).transpose());
      box2[chart[t]].add(Eigen::Vector3d(uv(t, 2 * k), uv(t, 2 * k + 1), 0.0));
    }
  }
  const double h3 = box3.half_size();
  const Eigen::Vector3d c3 = box3.centre();
  auto point = [&](Eigen::Index t, int k) -> Eigen::Vector3d {
    return h3 > 0.0 ? Eigen::Vector3d((0.5 * V.row(F(t, k)).transpose() - 0.5 * c3) / h3) : Eigen::Vector3d::Zero();
  };
  // per chart: 3D area and unsigned UV area, for the scale that makes them equal
  std::vector<double> area3(static_cast<size_t>(charts), 0.0), area2(static_cast<size_t>(charts), 0.0);
  std::vector<double> a3(static_cast<size_t>(m), 0.0), det2(static_cast<size_t>(m), 0.0);
  std::vector<std::array<double, 6>> q2(static_cast<size_t>(m));  // the chart's UVs in its unit frame
  for (Eigen::Index t = 0; t < m; ++t) {
    if (chart[t] < 0) continue;
    const Eigen::Vector3d p0 = point(t, 0), p1 = point(t, 1), p2 = point(t, 2);
    a3[t] = triangle_area(p0, p1, p2);
    const Box& b = box2[chart[t]];
    const double h2 = b.half_size();
    const Eigen::Vector3d c2 = b.centre();
    std::array<double, 6>& q = q2[t];
    for (int k = 0; k < 6; ++k) q[k] = h2 > 0.0 ? (0.5 * uv(t, k) - 0.5 * c2[k % 2]) / h2 : 0.0;
    det2[t] = signed_area(q.data(), q.data() + 2, q.data() + 4);
    if (!std::isfinite(det2[t])) det2[t] = 0.0;
    area3[chart[t]] += a3[t];
    area2[chart[t]] += std::abs(det2[t]);
  }
  std::vector<double> scale(static_cast<size_t>(charts), 1.0);
  for (int c = 0; c < charts; ++c) scale[c] = area2[c] > 0.0 ? std::sqrt(area3[c] / area2[c]) : 1.0;

  // A 3D triangle of (numerically) zero area (kZeroAreaShare, as the refinement's energy counts it) has no shape to
  // keep: it is left out of the distortion and counted flipped only if its image is reversed.
  double total3 = 0.0;
  Eigen::Index measured = 0;
  for (Eigen::Index t = 0; t < m; ++t)
    if (chart[t] >= 0) total3 += a3[t], ++measured;
  const double tiny = kZeroAreaShare * total3 / static_cast<double>(std::max<Eigen::Index>(measured, 1));
  double weight = 0.0, qc = 0.0, sd = 0.0, l2 = 0.0, area = 0.0;
  out.flipped_per_chart.assign(static_cast<size_t>(charts), 0);
  auto flip = [&](Eigen::Index t) {
    ++out.flipped;
    ++out.flipped_per_chart[chart[t]];
  };
  for (Eigen::Index t = 0; t < m; ++t) {
    if (chart[t] < 0) continue;
    if (!(a3[t] > tiny)) {
      if (det2[t] < 0.0) flip(t);
      area += a3[t];
      continue;
    }
    ++out.triangles;
    area += a3[t];
    const double s = scale[chart[t]];
    const double uv_area = det2[t] * s * s;
    // Collapsed to (numerically) zero UV area, relative to the triangle's 3D area: no finite distortion. Such a
    // triangle is degenerate, counted as flipped too (det J <= 0), and makes the distortion infinite.
    const bool collapsed = !(std::abs(uv_area) > 1e-14 * a3[t]);
    if (collapsed || !(uv_area > 0.0)) flip(t);
    if (collapsed) {
      ++out.degenerate;
      continue;
    }
    // The Jacobian from the 3D triangle's own frame to its (scaled) UV triangle, and its singular values.
    const TriangleFrame frame = triangle_frame(point(t, 0), point(t, 1), point(t, 2), a3[t]);
    const std::array<double, 6>& q = q2[t];
    const double u1 = s * (q[2] - q[0]), v1 = s * (q[3] - q[1]), u2 = s * (q[4] - q[0]), v2 = s * (q[5] - q[1]);
    const SignedSvd2 sv = singular_values(jacobian(frame, u1, v1, u2, v2));
    const double s1 = sv.sigma1, s2 = std::abs(sv.sigma2);  // |sigma2|: a flipped triangle is measured as its mirror
    if (!(s2 > 0.0)) {
      ++out.degenerate;
      if (uv_area > 0.0) flip(t);
      continue;
    }
    const double A = a3[t];
    weight += A;
    const double ratio = s1 / s2;
    qc += A * ratio;
    out.quasi_conformal_max = std::max(out.quasi_conformal_max, ratio);
    sd += A * (s1 * s1 + s2 * s2 + 1.0 / (s1 * s1) + 1.0 / (s2 * s2));
    l2 += A * 0.5 * (1.0 / (s1 * s1) + 1.0 / (s2 * s2));
  }
  if (out.degenerate > 0) {  // a collapsed triangle is infinitely distorted, and so is the map
    const double inf = std::numeric_limits<double>::infinity();
    out.quasi_conformal_mean = out.quasi_conformal_max = out.symmetric_dirichlet = out.l2_stretch = inf;
  } else if (weight > 0.0) {
    out.quasi_conformal_mean = qc / weight;
    out.symmetric_dirichlet = sd / weight;
    out.l2_stretch = std::sqrt(l2 / weight);
  }
  // back to V's units: the unit frame's areas times (2 h)^2
  out.area = area * h3 * h3 * 4.0;
  if (overlaps) {
    CornerUV unit(m, 6);  // the charts in their unit frames: overlaps within a chart do not depend on its scale
    for (Eigen::Index t = 0; t < m; ++t)
      for (int k = 0; k < 6; ++k) unit(t, k) = chart[t] < 0 ? uv(t, k) : q2[t][k];
    const OverlapCount o = count_uv_overlaps(unit, chart);
    out.overlaps = o.pairs;
    out.overlaps_capped = o.capped;
  }
  return out;
}

}  // namespace genusmap
