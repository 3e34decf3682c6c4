#include "genusmap/uv/pack_charts.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "genusmap/geometry/triangle_kernels.h"

namespace genusmap {

namespace {

// Per chart: its vertices' bounding box after turning the chart onto its principal axes (the major axis along +x).
struct ChartBoxes {
  std::vector<Eigen::Vector2d> lo, hi;
  std::vector<char> packed;  // the chart has a vertex (a chart left unmapped is numbered but takes no place)
};

// Centres each chart, turns it onto its principal axes (a rotation: orientation is kept) and returns the boxes.
ChartBoxes align_charts(RowMatrixX2d& uv, const VectorXi& vertex_chart, int charts) {
  std::vector<Eigen::Vector2d> mean(static_cast<size_t>(charts), Eigen::Vector2d::Zero());
  std::vector<Eigen::Matrix2d> cov(static_cast<size_t>(charts), Eigen::Matrix2d::Zero());
  std::vector<int> count(static_cast<size_t>(charts), 0);
  for (Eigen::Index v = 0; v < uv.rows(); ++v) {
    const int c = vertex_chart[v];
    if (c < 0) continue;
    mean[c] += uv.row(v).transpose();
    ++count[c];
  }
  for (int c = 0; c < charts; ++c) mean[c] /= std::max(count[c], 1);
  for (Eigen::Index v = 0; v < uv.rows(); ++v) {
    const int c = vertex_chart[v];
    if (c < 0) continue;
    const Eigen::Vector2d p = uv.row(v).transpose() - mean[c];
    cov[c] += p * p.transpose();
  }
  ChartBoxes boxes;
  boxes.packed.resize(static_cast<size_t>(charts));
  std::vector<Eigen::Matrix2d> turn(static_cast<size_t>(charts));
  for (int c = 0; c < charts; ++c) {
    boxes.packed[c] = count[c] > 0;  // an empty box would have infinite bounds and turn every offset into NaN
    if (!boxes.packed[c]) continue;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov[c]);
    const Eigen::Vector2d major = eig.eigenvectors().col(1);  // largest eigenvalue last
    turn[c] << major[0], major[1], -major[1], major[0];       // rotates `major` onto +x
  }
  const double big = std::numeric_limits<double>::infinity();
  boxes.lo.assign(static_cast<size_t>(charts), Eigen::Vector2d(big, big));
  boxes.hi.assign(static_cast<size_t>(charts), Eigen::Vector2d(-big, -big));
  for (Eigen::Index v = 0; v < uv.rows(); ++v) {
    const int c = vertex_chart[v];
    if (c < 0) continue;
    const Eigen::Vector2d p = turn[c] * (uv.row(v).transpose() - mean[c]);
    uv.row(v) = p.transpose();
    boxes.lo[c] = boxes.lo[c].cwiseMin(p);
    boxes.hi[c] = boxes.hi[c].cwiseMax(p);
  }
  return boxes;
}

// Shelf packing, tallest box first, on shelves about as wide as the square the padded boxes would fill: per chart
// the offset of its box, and the side of the square that holds them all. `margin` is a fraction of that square.
std::vector<Eigen::Vector2d> shelve(const ChartBoxes& b, double margin, double& side) {
  const int charts = static_cast<int>(b.lo.size());
  double box_area = 0.0, max_width = 0.0;
  std::vector<int> order;
  for (int c = 0; c < charts; ++c) {
    if (!b.packed[c]) continue;
    const Eigen::Vector2d size = b.hi[c] - b.lo[c];
    box_area += size[0] * size[1];
    max_width = std::max(max_width, size[0]);
    order.push_back(c);
  }
  const double pad = margin * std::sqrt(std::max(box_area, 1e-300)) / std::max(1.0 - 2.0 * margin, 0.5);
  std::sort(order.begin(), order.end(),
            [&](int x, int y) { return b.hi[x][1] - b.lo[x][1] > b.hi[y][1] - b.lo[y][1]; });
  double padded_area = 0.0;
  for (int c : order) padded_area += (b.hi[c][0] - b.lo[c][0] + 2 * pad) * (b.hi[c][1] - b.lo[c][1] + 2 * pad);
  const double shelf_width = std::max(max_width + 2 * pad, std::sqrt(padded_area));
  std::vector<Eigen::Vector2d> offset(static_cast<size_t>(charts));
  double x = 0.0, y = 0.0, shelf_height = 0.0, width = 0.0;
  for (int c : order) {
    const double w = b.hi[c][0] - b.lo[c][0] + 2 * pad, h = b.hi[c][1] - b.lo[c][1] + 2 * pad;
    if (x > 0.0 && x + w > shelf_width) {
      y += shelf_height;
      x = 0.0;
      shelf_height = 0.0;
    }
    offset[c] = Eigen::Vector2d(x + pad, y + pad) - b.lo[c];
    x += w;
    width = std::max(width, x);
    shelf_height = std::max(shelf_height, h);
  }
  side = std::max(width, y + shelf_height);
  return offset;
}

}  // namespace

double pack_charts(RowMatrixX2d& uv, const Eigen::Ref<const RowMatrixX3i>& F, const VectorXi& vertex_chart,
                   double margin) {
  if (!(margin >= 0.0 && margin < 0.25)) throw std::invalid_argument("margin must be in [0, 0.25)");
  int charts = 0;
  for (Eigen::Index v = 0; v < vertex_chart.size(); ++v) charts = std::max(charts, vertex_chart[v] + 1);
  if (charts == 0) return 0.0;
  const ChartBoxes boxes = align_charts(uv, vertex_chart, charts);
  double side = 0.0;
  const std::vector<Eigen::Vector2d> offset = shelve(boxes, margin, side);
  const double scale = side > 0.0 ? 1.0 / side : 1.0;
  for (Eigen::Index v = 0; v < uv.rows(); ++v) {
    const int c = vertex_chart[v];
    if (c < 0) continue;
    uv.row(v) = ((uv.row(v).transpose() + offset[c]) * scale).transpose();
  }
  double area = 0.0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    if (vertex_chart[F(t, 0)] < 0) continue;
    area += 0.5 * std::abs(doubled_signed_area(uv.row(F(t, 0)), uv.row(F(t, 1)), uv.row(F(t, 2))));
  }
  return area;
}

}  // namespace genusmap
