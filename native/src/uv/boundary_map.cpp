#include "genusmap/uv/boundary_map.h"

#include <cmath>
#include <stdexcept>

namespace genusmap {

namespace {

// A point at fraction t in [0, 1) of the perimeter of the square [-1, 1]^2, counter-clockwise from (-1, -1).
Eigen::RowVector2d on_square(double t) {
  const double s = 4.0 * t;
  const int side = std::min(3, static_cast<int>(s));
  const double f = 2.0 * (s - side) - 1.0;
  switch (side) {
    case 0:
      return {f, -1.0};
    case 1:
      return {1.0, f};
    case 2:
      return {-f, 1.0};
    default:
      return {-1.0, -f};
  }
}

}  // namespace

RowMatrixX2d map_boundary(const Eigen::Ref<const RowMatrixX3d>& V, const std::vector<int>& loop, BoundaryShape shape,
                          BoundarySpacing spacing) {
  const int n = static_cast<int>(loop.size());
  if (n < 3) throw std::invalid_argument("a boundary loop needs at least 3 vertices, got " + std::to_string(n));
  // t[i]: the fraction of the loop's length (or of its vertex count) before vertex i
  std::vector<double> t(static_cast<size_t>(n), 0.0);
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    t[static_cast<size_t>(i)] = total;
    const double step = spacing == BoundarySpacing::uniform ? 1.0 : (V.row(loop[(i + 1) % n]) - V.row(loop[i])).norm();
    total += step;
  }
  if (!(total > 0.0) || !std::isfinite(total)) {  // every edge of zero length: fall back to uniform spacing
    for (int i = 0; i < n; ++i) t[static_cast<size_t>(i)] = i;
    total = n;
  }
  RowMatrixX2d uv(n, 2);
  if (shape == BoundaryShape::circle) {
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * t[static_cast<size_t>(i)] / total;
      uv.row(i) << std::cos(a), std::sin(a);
    }
    return uv;
  }
  // Square: the vertices nearest each quarter of the length become the corners, so no edge cuts across a corner
  // (which would make the boundary non-convex at that edge and a triangle there degenerate).
  int corner[4] = {0, 0, 0, 0};
  for (int c = 1; c < 4; ++c) {
    const double target = total * c / 4.0;
    int best = corner[c - 1];
    for (int i = corner[c - 1]; i < n; ++i)
      if (std::abs(t[static_cast<size_t>(i)] - target) < std::abs(t[static_cast<size_t>(best)] - target)) best = i;
    corner[c] = std::max(best, corner[c - 1] + 1);
  }
  if (corner[3] >= n) throw std::invalid_argument("a boundary loop needs at least 4 vertices for the square");
  for (int c = 0; c < 4; ++c) {
    const int a = corner[c], b = c == 3 ? n : corner[c + 1];
    const double ta = t[static_cast<size_t>(a)], tb = b == n ? total : t[static_cast<size_t>(b)];
    for (int i = a; i < b; ++i) {
      const double f = tb > ta ? (t[static_cast<size_t>(i)] - ta) / (tb - ta) : double(i - a) / (b - a);
      uv.row(i) = on_square((c + f) / 4.0);
    }
  }
  return uv;
}

}  // namespace genusmap
