#include "genusmap/uv/uv_metrics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "common/union_find.h"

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
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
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

UVMetrics uv_metrics(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                     const Eigen::Ref<const CornerUV>& uv, const VectorXi& chart, bool overlaps) {
  const Eigen::Index m = F.rows();
  UVMetrics out;
  int charts = 0;
  for (Eigen::Index t = 0; t < m; ++t) charts = std::max(charts, chart[t] + 1);
  out.charts = charts;
  // per chart: 3D area and unsigned UV area, for the scale that makes them equal
  std::vector<double> area3(static_cast<size_t>(charts), 0.0), area2(static_cast<size_t>(charts), 0.0);
  std::vector<double> a3(static_cast<size_t>(m), 0.0), det2(static_cast<size_t>(m), 0.0);
  for (Eigen::Index t = 0; t < m; ++t) {
    if (chart[t] < 0) continue;
    const Eigen::Vector3d p0 = V.row(F(t, 0)), p1 = V.row(F(t, 1)), p2 = V.row(F(t, 2));
    a3[t] = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    const double* q = uv.row(t).data();
    det2[t] = 0.5 * ((q[2] - q[0]) * (q[5] - q[1]) - (q[3] - q[1]) * (q[4] - q[0]));
    if (!std::isfinite(det2[t])) det2[t] = 0.0;
    area3[chart[t]] += a3[t];
    area2[chart[t]] += std::abs(det2[t]);
  }
  std::vector<double> scale(static_cast<size_t>(charts), 1.0);
  for (int c = 0; c < charts; ++c) scale[c] = area2[c] > 0.0 ? std::sqrt(area3[c] / area2[c]) : 1.0;

  double weight = 0.0, qc = 0.0, sd = 0.0, l2 = 0.0;
  for (Eigen::Index t = 0; t < m; ++t) {
    if (chart[t] < 0 || !(a3[t] > 0.0)) continue;
    ++out.triangles;
    out.area += a3[t];
    const double s = scale[chart[t]];
    const double uv_area = det2[t] * s * s;
    if (!(uv_area > 1e-14 * a3[t])) ++out.flipped;  // flipped, or collapsed to zero area
    if (!(std::abs(uv_area) > 1e-14 * a3[t])) continue;  // collapsed: no finite distortion
    // Local frame of the 3D triangle: p1 - p0 along x.
    const Eigen::Vector3d p0 = V.row(F(t, 0)), e1 = Eigen::Vector3d(V.row(F(t, 1))) - p0,
                          e2 = Eigen::Vector3d(V.row(F(t, 2))) - p0;
    const double l1 = e1.norm();
    const double x2 = e2.dot(e1) / l1, y2 = 2.0 * a3[t] / l1;
    // X = [[l1, x2], [0, y2]]; J = Ue X^-1 with Ue the UV edge vectors as columns
    const double* q = uv.row(t).data();
    const double u1 = s * (q[2] - q[0]), v1 = s * (q[3] - q[1]), u2 = s * (q[4] - q[0]), v2 = s * (q[5] - q[1]);
    const double a = u1 / l1, c = v1 / l1;
    const double b = (u2 - a * x2) / y2, d = (v2 - c * x2) / y2;
    const double E = 0.5 * (a + d), Fh = 0.5 * (a - d), G = 0.5 * (c + b), H = 0.5 * (c - b);
    const double Q = std::hypot(E, H), R = std::hypot(Fh, G);
    const double s1 = Q + R, s2 = std::abs(Q - R);  // |Q - R|: a flipped triangle is measured as its mirror image
    if (!(s2 > 0.0)) continue;
    const double A = a3[t];
    weight += A;
    const double ratio = s1 / s2;
    qc += A * ratio;
    out.quasi_conformal_max = std::max(out.quasi_conformal_max, ratio);
    sd += A * (s1 * s1 + s2 * s2 + 1.0 / (s1 * s1) + 1.0 / (s2 * s2));
    l2 += A * 0.5 * (1.0 / (s1 * s1) + 1.0 / (s2 * s2));
  }
  if (weight > 0.0) {
    out.quasi_conformal_mean = qc / weight;
    out.symmetric_dirichlet = sd / weight;
    out.l2_stretch = std::sqrt(l2 / weight);
  }
  if (overlaps) {
    const OverlapCount o = count_uv_overlaps(uv, chart);
    out.overlaps = o.pairs;
    out.overlaps_capped = o.capped;
  }
  return out;
}

}  // namespace genusmap
