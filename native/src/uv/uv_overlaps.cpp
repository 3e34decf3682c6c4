#include "genusmap/uv/uv_overlaps.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "genusmap/geometry/triangle_kernels.h"

namespace genusmap {
namespace {

struct Box {
  double x0, y0, x1, y1;
};

// Every pair of items of the same group whose boxes intersect, once: `visit(i, j)`. Items are hashed into a grid of
// cells of side `cell` and a pair is visited in the cell holding the lower-left corner of the boxes' intersection;
// items covering more than 4096 cells are tested against all items of their group instead. Returns false if
// `budget` visits ran out.
template <class Visit>
bool for_each_candidate_pair(const std::vector<Box>& boxes, const std::vector<int>& group, double cell,
                             std::int64_t budget, Visit&& visit) {
  struct Key {
    int group;
    std::int64_t ix, iy;
    int item;
  };
  std::vector<Key> keys;
  std::vector<int> big;
  double ox = std::numeric_limits<double>::infinity(), oy = ox;
  for (size_t i = 0; i < boxes.size(); ++i)
    if (group[i] >= 0) ox = std::min(ox, boxes[i].x0), oy = std::min(oy, boxes[i].y0);
  auto cell_of = [&](double x, double o) { return static_cast<std::int64_t>(std::floor((x - o) / cell)); };
  auto meets = [](const Box& a, const Box& b) { return !(a.x1 < b.x0 || b.x1 < a.x0 || a.y1 < b.y0 || b.y1 < a.y0); };
  for (size_t i = 0; i < boxes.size(); ++i) {
    if (group[i] < 0) continue;
    const Box& b = boxes[i];
    const double nx = (b.x1 - b.x0) / cell + 1.0, ny = (b.y1 - b.y0) / cell + 1.0;
    if (!(nx * ny <= 4096.0)) {
      big.push_back(static_cast<int>(i));
      continue;
    }
    const std::int64_t x0 = cell_of(b.x0, ox), x1 = cell_of(b.x1, ox), y0 = cell_of(b.y0, oy), y1 = cell_of(b.y1, oy);
    for (std::int64_t ix = x0; ix <= x1; ++ix)
      for (std::int64_t iy = y0; iy <= y1; ++iy) keys.push_back({group[i], ix, iy, static_cast<int>(i)});
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    if (a.group != b.group) return a.group < b.group;
    if (a.ix != b.ix) return a.ix < b.ix;
    if (a.iy != b.iy) return a.iy < b.iy;
    return a.item < b.item;
  });
  for (size_t s = 0; s < keys.size();) {
    size_t e = s;
    while (e < keys.size() && keys[e].group == keys[s].group && keys[e].ix == keys[s].ix && keys[e].iy == keys[s].iy)
      ++e;
    for (size_t p = s; p < e; ++p)
      for (size_t q = p + 1; q < e; ++q) {
        const Box& a = boxes[keys[p].item];
        const Box& b = boxes[keys[q].item];
        if (!meets(a, b)) continue;
        if (cell_of(std::max(a.x0, b.x0), ox) != keys[s].ix || cell_of(std::max(a.y0, b.y0), oy) != keys[s].iy)
          continue;
        if (--budget < 0) return false;
        visit(keys[p].item, keys[q].item);
      }
    s = e;
  }
  for (size_t p = 0; p < big.size(); ++p) {
    const int a = big[p];
    for (size_t i = 0; i < boxes.size(); ++i) {
      const int b = static_cast<int>(i);
      if (b == a || group[i] != group[a] || !meets(boxes[a], boxes[b])) continue;
      // a pair of two big items is visited once, from the lower index
      const bool b_big = std::binary_search(big.begin(), big.end(), b);
      if (b_big && b < a) continue;
      if (--budget < 0) return false;
      visit(a, b);
    }
  }
  return true;
}

// Interiors of two triangles (counter-clockwise or not) intersect: no edge normal separates them by more than `tol`.
bool triangles_overlap(const double* p, const double* q, double tol) {
  const double* tri[2] = {p, q};
  for (int t = 0; t < 2; ++t)
    for (int k = 0; k < 3; ++k) {
      const double* a = tri[t] + 2 * k;
      const double* b = tri[t] + 2 * ((k + 1) % 3);
      const double nx = a[1] - b[1], ny = b[0] - a[0];  // normal of edge a->b
      const double len = std::hypot(nx, ny);
      if (len == 0.0) continue;
      double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
      double hi[2] = {-lo[0], -lo[1]};
      for (int s = 0; s < 2; ++s)
        for (int c = 0; c < 3; ++c) {
          const double d = (nx * tri[s][2 * c] + ny * tri[s][2 * c + 1]) / len;
          lo[s] = std::min(lo[s], d);
          hi[s] = std::max(hi[s], d);
        }
      if (hi[0] <= lo[1] + tol || hi[1] <= lo[0] + tol) return false;
    }
  return true;
}

// Segments ab and cd cross (proper crossing, or touching when they share no endpoint).
bool segments_intersect(const double* a, const double* b, const double* c, const double* d, bool share_vertex) {
  // orientation of c and d against a -> b, and of a and b against c -> d
  const double d1 = doubled_signed_area(a, b, c), d2 = doubled_signed_area(a, b, d);
  const double d3 = doubled_signed_area(c, d, a), d4 = doubled_signed_area(c, d, b);
  if (share_vertex) {
    // adjacent edges a-b and b-d (b == c): they overlap only if collinear and pointing the same way
    return d2 == 0.0 && ((d[0] - b[0]) * (a[0] - b[0]) + (d[1] - b[1]) * (a[1] - b[1])) > 0.0;
  }
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto on_segment = [](const double* p, const double* q, const double* r) {  // r on segment pq, given collinear
    return std::min(p[0], q[0]) <= r[0] && r[0] <= std::max(p[0], q[0]) && std::min(p[1], q[1]) <= r[1] &&
           r[1] <= std::max(p[1], q[1]);
  };
  return (d1 == 0 && on_segment(a, b, c)) || (d2 == 0 && on_segment(a, b, d)) || (d3 == 0 && on_segment(c, d, a)) ||
         (d4 == 0 && on_segment(c, d, b));
}

}  // namespace

OverlapCount count_uv_overlaps(const Eigen::Ref<const CornerUV>& uv, const VectorXi& chart,
                               std::int64_t max_pair_tests) {
  const Eigen::Index m = uv.rows();
  std::vector<Box> boxes(static_cast<size_t>(m));
  std::vector<int> group(static_cast<size_t>(m), -1);
  double total_area = 0.0, extent = 0.0;
  int used = 0;
  for (Eigen::Index t = 0; t < m; ++t) {
    const double* p = uv.row(t).data();
    Box b{std::min({p[0], p[2], p[4]}), std::min({p[1], p[3], p[5]}), std::max({p[0], p[2], p[4]}),
          std::max({p[1], p[3], p[5]})};
    boxes[t] = b;
    const double area = 0.5 * std::abs(doubled_signed_area(p, p + 2, p + 4));
    const double size = std::max(b.x1 - b.x0, b.y1 - b.y0);
    if (!std::isfinite(area) || !(area > 1e-14 * size * size) || chart[t] < 0) continue;
    group[t] = chart[t];
    total_area += area;
    extent = std::max(extent, size);
    ++used;
  }
  OverlapCount out;
  if (used < 2) return out;
  const double cell = std::max(2.0 * std::sqrt(total_area / used), 1e-300);
  out.capped = !for_each_candidate_pair(boxes, group, cell, max_pair_tests, [&](int a, int b) {
    const double size = std::max(
        {boxes[a].x1 - boxes[a].x0, boxes[a].y1 - boxes[a].y0, boxes[b].x1 - boxes[b].x0, boxes[b].y1 - boxes[b].y0});
    if (triangles_overlap(uv.row(a).data(), uv.row(b).data(), 1e-9 * size)) ++out.pairs;
  });
  return out;
}

bool boundary_self_intersects(const Eigen::Ref<const RowMatrixX2d>& uv, const std::vector<int>& loop) {
  const int k = static_cast<int>(loop.size());
  if (k < 3) return false;
  std::vector<Box> boxes(static_cast<size_t>(k));
  std::vector<int> group(static_cast<size_t>(k), 0);
  double length = 0.0;
  for (int s = 0; s < k; ++s) {
    const auto a = uv.row(loop[s]), b = uv.row(loop[(s + 1) % k]);
    boxes[s] = {std::min(a[0], b[0]), std::min(a[1], b[1]), std::max(a[0], b[0]), std::max(a[1], b[1])};
    length += (b - a).norm();
  }
  const double cell = std::max(2.0 * length / k, 1e-300);
  bool hit = false;
  for_each_candidate_pair(boxes, group, cell, std::numeric_limits<std::int64_t>::max(), [&](int s, int t) {
    if (hit) return;
    const int s1 = (s + 1) % k, t1 = (t + 1) % k;
    const double* a = uv.row(loop[s]).data();
    const double* b = uv.row(loop[s1]).data();
    const double* c = uv.row(loop[t]).data();
    const double* d = uv.row(loop[t1]).data();
    if (s1 == t) {
      hit = segments_intersect(a, b, b, d, true);
    } else if (t1 == s) {
      hit = segments_intersect(c, d, d, b, true);
    } else {
      hit = segments_intersect(a, b, c, d, false);
    }
  });
  return hit;
}

bool is_bijective_disk_map(const Eigen::Ref<const RowMatrixX3i>& F, const Eigen::Ref<const RowMatrixX2d>& uv,
                           const std::vector<int>& loop) {
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    if (!(doubled_signed_area(uv.row(F(t, 0)), uv.row(F(t, 1)), uv.row(F(t, 2))) > 0.0)) return false;
  }
  return !boundary_self_intersects(uv, loop);
}

}  // namespace genusmap
