#include "genusmap/cut/fill_holes.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "genusmap/geometry/graph_primitives.h"

namespace genusmap {

FilledSurface cap_holes(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                        const std::vector<std::vector<int>>& loops) {
  const Eigen::Index n = V.rows();
  Eigen::Index cone_faces = 0;
  for (size_t h = 0; h < loops.size(); ++h) {
    if (loops[h].size() < 3)
      throw std::invalid_argument("cap_holes: loop " + std::to_string(h) + " has " + std::to_string(loops[h].size()) +
                                  " vertices (a hole needs at least 3)");
    for (int v : loops[h])
      if (v < 0 || v >= n)
        throw std::invalid_argument("cap_holes: loop " + std::to_string(h) + " has vertex " + std::to_string(v) +
                                    ", not one of the surface's " + std::to_string(n));
    cone_faces += static_cast<Eigen::Index>(loops[h].size());
  }
  FilledSurface out;
  out.original_vertices = static_cast<int>(n);
  out.cones = static_cast<int>(loops.size());
  out.positions.resize(n + out.cones, 3);
  out.positions.topRows(n) = V;
  out.faces.resize(F.rows() + cone_faces, 3);
  out.faces.topRows(F.rows()) = F;
  Eigen::Index row = F.rows();
  for (size_t h = 0; h < loops.size(); ++h) {
    const std::vector<int>& loop = loops[h];
    const int apex = static_cast<int>(n + static_cast<Eigen::Index>(h));
    Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
    for (int v : loop) centre += V.row(v);
    out.positions.row(apex) = centre / static_cast<double>(loop.size());
    for (size_t i = 0; i < loop.size(); ++i)  // the loop runs with its faces: the cone runs against it
      out.faces.row(row++) << loop[(i + 1) % loop.size()], loop[i], apex;
  }
  return out;
}

FilledSurface fill_holes(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                         const SurfaceGraph& graph) {
  return cap_holes(V, F, boundary_loops(graph));
}

namespace {

// Triangles between an outer ring and an inner ring of vertex ids with their angles, both counter-clockwise: walks
// both rings by angle, each step closing a triangle with the next vertex of the ring whose next angle comes first.
void zip_rings(const std::vector<int>& outer, const std::vector<double>& outer_angle, const std::vector<int>& inner,
               const std::vector<double>& inner_angle, std::vector<std::array<int, 3>>& faces) {
  const int p = static_cast<int>(outer.size()), q = static_cast<int>(inner.size());
  // the inner vertex nearest in angle to outer[0] starts the inner walk; angles unwrapped from there
  int j0 = 0;
  double best = 1e9;
  for (int j = 0; j < q; ++j) {
    const double d = std::abs(std::remainder(inner_angle[j] - outer_angle[0], 2.0 * M_PI));
    if (d < best) best = d, j0 = j;
  }
  std::vector<double> A(static_cast<size_t>(p) + 1), B(static_cast<size_t>(q) + 1);
  for (int i = 0; i < p; ++i) A[i] = outer_angle[i];
  A[p] = A[0] + 2.0 * M_PI;
  B[0] = A[0] + std::remainder(inner_angle[j0] - A[0], 2.0 * M_PI);
  for (int j = 1; j <= q; ++j) {
    double delta = inner_angle[(j0 + j) % q] - inner_angle[(j0 + j - 1) % q];
    if (delta <= 0.0) delta += 2.0 * M_PI;
    B[j] = B[j - 1] + delta;
  }
  int i = 0, j = 0;
  while (i < p || j < q) {
    const bool advance_outer = j == q || (i < p && A[i + 1] <= B[j + 1]);
    const int a = outer[i % p], b = inner[(j0 + j) % q];
    if (advance_outer) {
      faces.push_back({a, outer[(i + 1) % p], b});
      ++i;
    } else {
      faces.push_back({a, inner[(j0 + j + 1) % q], b});
      ++j;
    }
  }
}

}  // namespace

DiskCap disk_cap(const std::vector<double>& angles) {
  const int m = static_cast<int>(angles.size());
  if (m < 3)
    throw std::invalid_argument("disk_cap: a cap needs at least 3 boundary vertices, not " + std::to_string(m));
  for (int k = 0; k < m; ++k)
    if (!(angles[k] >= 0.0 && angles[k] < 2.0 * M_PI) || (k > 0 && !(angles[k] > angles[k - 1])))
      throw std::invalid_argument("disk_cap: boundary angles must increase within [0, 2 pi)");
  std::vector<Eigen::RowVector2d> points;
  for (double a : angles) points.emplace_back(std::cos(a), std::sin(a));
  std::vector<std::array<int, 3>> faces;
  std::vector<int> ring(static_cast<size_t>(m));
  for (int k = 0; k < m; ++k) ring[k] = k;
  std::vector<double> ring_angle(angles);
  const double spacing = 2.0 * M_PI / m, step = spacing * std::sqrt(3.0) / 2.0;
  double radius = 1.0 - step;
  int rings = 0;
  while (m >= 7 && radius > 0.6 * spacing) {
    const int count = std::max(3, static_cast<int>(std::lround(2.0 * M_PI * radius / spacing)));
    std::vector<int> inner(static_cast<size_t>(count));
    std::vector<double> inner_angle(static_cast<size_t>(count));
    const double offset = (rings % 2 == 0 ? 0.5 : 0.0) * 2.0 * M_PI / count + angles[0];
    for (int k = 0; k < count; ++k) {
      inner_angle[k] = std::fmod(offset + 2.0 * M_PI * k / count, 2.0 * M_PI);
      inner[k] = static_cast<int>(points.size());
      points.emplace_back(radius * std::cos(inner_angle[k]), radius * std::sin(inner_angle[k]));
    }
    // zip_rings wants each ring's angles increasing from its first vertex: rotate the inner ring to its smallest angle
    const int first = static_cast<int>(std::min_element(inner_angle.begin(), inner_angle.end()) - inner_angle.begin());
    std::rotate(inner.begin(), inner.begin() + first, inner.end());
    std::rotate(inner_angle.begin(), inner_angle.begin() + first, inner_angle.end());
    zip_rings(ring, ring_angle, inner, inner_angle, faces);
    ring = std::move(inner);
    ring_angle = std::move(inner_angle);
    radius -= step * (2.0 * M_PI * radius / count) / spacing;
    ++rings;
    if (count == 3) break;
  }
  const int centre = static_cast<int>(points.size());
  points.emplace_back(0.0, 0.0);
  for (size_t k = 0; k < ring.size(); ++k) faces.push_back({ring[k], ring[(k + 1) % ring.size()], centre});
  DiskCap cap;
  cap.boundary = m;
  cap.disk.resize(static_cast<Eigen::Index>(points.size()), 2);
  for (size_t k = 0; k < points.size(); ++k) cap.disk.row(static_cast<Eigen::Index>(k)) = points[k];
  cap.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t k = 0; k < faces.size(); ++k)
    cap.faces.row(static_cast<Eigen::Index>(k)) << faces[k][0], faces[k][1], faces[k][2];
  return cap;
}

}  // namespace genusmap
