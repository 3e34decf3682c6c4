#include "genusmap/geometry/polygon_triangulation.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <vector>

namespace genusmap {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using Point = Kernel::Point_2;

// Rounds of splitting chords; each round splits every chord left, so one or two suffice in practice.
constexpr int kChordPasses = 8;

double cross(const Eigen::RowVector2d& a, const Eigen::RowVector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Exact orientation of (a, b, c): CGAL's filtered predicate.
CGAL::Orientation orientation(const Eigen::RowVector2d& a, const Eigen::RowVector2d& b, const Eigen::RowVector2d& c) {
  return CGAL::orientation(Point(a.x(), a.y()), Point(b.x(), b.y()), Point(c.x(), c.y()));
}

bool segments_meet(const Eigen::RowVector2d& a, const Eigen::RowVector2d& b, const Eigen::RowVector2d& c,
                   const Eigen::RowVector2d& d) {
  return CGAL::do_intersect(Kernel::Segment_2(Point(a.x(), a.y()), Point(b.x(), b.y())),
                            Kernel::Segment_2(Point(c.x(), c.y()), Point(d.x(), d.y())));
}

double distance_to_segment(const Eigen::RowVector2d& p, const Eigen::RowVector2d& a, const Eigen::RowVector2d& b) {
  const Eigen::RowVector2d d = b - a;
  const double t = d.squaredNorm() > 0.0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

// Even-odd test of p against the polygon.
bool inside(const Eigen::Ref<const RowMatrixX2d>& polygon, const Eigen::RowVector2d& p) {
  bool in = false;
  for (Eigen::Index k = 0, m = polygon.rows(); k < m; ++k) {
    const Eigen::RowVector2d a = polygon.row(k), b = polygon.row((k + 1) % m);
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      in = !in;
  }
  return in;
}

// Lattice points inside the polygon at `spacing`, none nearer than half of it to an edge.
std::vector<Eigen::RowVector2d> interior_points(const Eigen::Ref<const RowMatrixX2d>& polygon, double spacing) {
  const Eigen::RowVector2d low = polygon.colwise().minCoeff(), high = polygon.colwise().maxCoeff();
  const double row_step = spacing * std::sqrt(3.0) / 2.0;
  std::vector<Eigen::RowVector2d> points;
  int row = 0;
  for (double y = low.y() + 0.5 * row_step; y < high.y(); y += row_step, ++row)
    for (double x = low.x() + (row % 2 == 0 ? 0.5 : 1.0) * spacing; x < high.x(); x += spacing) {
      const Eigen::RowVector2d p(x, y);
      if (!inside(polygon, p)) continue;
      double nearest = std::numeric_limits<double>::infinity();
      for (Eigen::Index k = 0, m = polygon.rows(); k < m && nearest >= 0.5 * spacing; ++k)
        nearest = std::min(nearest, distance_to_segment(p, polygon.row(k), polygon.row((k + 1) % m)));
      if (nearest >= 0.5 * spacing) points.push_back(p);
    }
  return points;
}

// The faces reached from the infinite face without crossing a constrained edge, the infinite faces included.
std::set<Cdt::Face_handle> outside_faces(const Cdt& cdt) {
  std::set<Cdt::Face_handle> outside;
  std::vector<Cdt::Face_handle> stack{cdt.infinite_face()};
  outside.insert(cdt.infinite_face());
  while (!stack.empty()) {
    const Cdt::Face_handle f = stack.back();
    stack.pop_back();
    for (int i = 0; i < 3; ++i) {
      const Cdt::Face_handle g = f->neighbor(i);
      if (cdt.is_constrained(Cdt::Edge(f, i)) || outside.count(g)) continue;
      outside.insert(g);
      stack.push_back(g);
    }
  }
  return outside;
}

// The faces inside the constraints: those not reached from the infinite faces without crossing a constrained edge
// (exact, unlike a point-in-polygon test of a sliver's centroid).
std::vector<Cdt::Face_handle> inside_faces(const Cdt& cdt) {
  const std::set<Cdt::Face_handle> outside = outside_faces(cdt);
  std::vector<Cdt::Face_handle> in;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (!outside.count(f)) in.push_back(f);
  return in;
}

}  // namespace

double polygon_signed_area(const Eigen::Ref<const RowMatrixX2d>& polygon) {
  double area = 0.0;
  for (Eigen::Index k = 0; k < polygon.rows(); ++k)
    area += 0.5 * cross(polygon.row(k), polygon.row((k + 1) % polygon.rows()));
  return area;
}

bool is_simple_polygon(const Eigen::Ref<const RowMatrixX2d>& polygon) {
  const Eigen::Index m = polygon.rows();
  if (m < 3 || !polygon.allFinite()) return false;
  for (Eigen::Index k = 0; k < m; ++k) {
    const Eigen::RowVector2d a = polygon.row(k), b = polygon.row((k + 1) % m);
    if (a == b) return false;
    // consecutive edges meet only at their shared vertex: not folded back onto each other
    const Eigen::RowVector2d c = polygon.row((k + 2) % m);
    if (orientation(a, b, c) == CGAL::COLLINEAR && (c - b).dot(a - b) > 0.0) return false;
    for (Eigen::Index j = k + 2; j < m; ++j) {
      if (k == 0 && j == m - 1) continue;  // the closing edge shares vertex 0
      if (segments_meet(a, b, polygon.row(j), polygon.row((j + 1) % m))) return false;
    }
  }
  return true;
}

DiskCap triangulate_polygon(const Eigen::Ref<const RowMatrixX2d>& polygon, double spacing) {
  const Eigen::Index m = polygon.rows();
  if (!(spacing > 0.0)) throw std::invalid_argument("triangulate_polygon: the spacing must be positive");
  if (!is_simple_polygon(polygon)) throw std::invalid_argument("triangulate_polygon: the polygon is not simple");
  if (!(polygon_signed_area(polygon) > 0.0))
    throw std::invalid_argument("triangulate_polygon: the polygon is not counter-clockwise");
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> rim(static_cast<size_t>(m));
  for (Eigen::Index k = 0; k < m; ++k) {
    rim[k] = cdt.insert(Point(polygon(k, 0), polygon(k, 1)));
    rim[k]->info() = static_cast<int>(k);
  }
  for (Eigen::Index k = 0; k < m; ++k) cdt.insert_constraint(rim[k], rim[(k + 1) % m]);
  std::vector<Eigen::RowVector2d> points = interior_points(polygon, spacing);
  for (size_t i = 0; i < points.size(); ++i) {
    const Cdt::Vertex_handle v = cdt.insert(Point(points[i].x(), points[i].y()));
    v->info() = static_cast<int>(m + i);
  }
  // Chords (edges between two inside faces joining two polygon vertices) are split at their midpoints.
  for (int pass = 0; pass < kChordPasses; ++pass) {
    const std::vector<Cdt::Face_handle> in = inside_faces(cdt);
    const std::set<Cdt::Face_handle> in_set(in.begin(), in.end());
    std::vector<Eigen::RowVector2d> midpoints;
    for (const Cdt::Face_handle f : in)
      for (int i = 0; i < 3; ++i) {
        const Cdt::Vertex_handle a = f->vertex(Cdt::cw(i)), b = f->vertex(Cdt::ccw(i));
        if (a->info() >= m || b->info() >= m || a->info() > b->info() || cdt.is_constrained(Cdt::Edge(f, i)) ||
            !in_set.count(f->neighbor(i)))
          continue;
        midpoints.emplace_back(0.5 * (a->point().x() + b->point().x()), 0.5 * (a->point().y() + b->point().y()));
      }
    if (midpoints.empty()) break;
    for (const Eigen::RowVector2d& p : midpoints) {
      const Cdt::Vertex_handle v = cdt.insert(Point(p.x(), p.y()));
      v->info() = static_cast<int>(m + points.size());
      points.push_back(p);
    }
  }
  if (static_cast<Eigen::Index>(cdt.number_of_vertices()) != m + static_cast<Eigen::Index>(points.size()))
    throw std::invalid_argument("triangulate_polygon: two of the polygon's vertices coincide");
  // The inside faces, over the polygon's vertices and the points they use (renumbered in order).
  std::vector<std::array<int, 3>> faces;
  for (const Cdt::Face_handle f : inside_faces(cdt))
    faces.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  std::vector<int> index(static_cast<size_t>(m) + points.size(), -1);
  for (Eigen::Index k = 0; k < m; ++k) index[k] = static_cast<int>(k);
  int used = static_cast<int>(m);
  for (const auto& face : faces)
    for (int c : face)
      if (index[c] < 0) index[c] = used++;
  DiskCap cap;
  cap.boundary = static_cast<int>(m);
  cap.disk.resize(used, 2);
  cap.disk.topRows(m) = polygon;
  for (size_t i = 0; i < points.size(); ++i)
    if (index[m + i] >= 0) cap.disk.row(index[m + i]) = points[i];
  cap.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    cap.faces.row(static_cast<Eigen::Index>(f)) << index[faces[f][0]], index[faces[f][1]], index[faces[f][2]];
  return cap;
}

PolygonSurround triangulate_surround(const Eigen::Ref<const RowMatrixX2d>& polygon, double margin, int points) {
  const Eigen::Index m = polygon.rows();
  if (m < 3 || !polygon.allFinite()) throw std::invalid_argument("triangulate_surround: the polygon is degenerate");
  if (!(margin > 0.0) || points < 3)
    throw std::invalid_argument(
        "triangulate_surround: the margin must be positive and the circle have 3 points or more");
  const Eigen::RowVector2d low = polygon.colwise().minCoeff(), high = polygon.colwise().maxCoeff();
  const Eigen::RowVector2d centre = 0.5 * (low + high);
  const double radius = (1.0 + margin) * std::max(0.5 * (high - low).norm(), std::numeric_limits<double>::min());
  PolygonSurround out;
  out.circle.resize(points, 2);
  for (int k = 0; k < points; ++k) {
    const double angle = 2.0 * M_PI * k / points;
    out.circle.row(k) = centre + radius * Eigen::RowVector2d(std::cos(angle), std::sin(angle));
  }
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> rim(static_cast<size_t>(m));
  for (Eigen::Index k = 0; k < m; ++k) {
    rim[k] = cdt.insert(Point(polygon(k, 0), polygon(k, 1)));
    rim[k]->info() = static_cast<int>(k);
  }
  for (Eigen::Index k = 0; k < out.circle.rows(); ++k)
    cdt.insert(Point(out.circle(k, 0), out.circle(k, 1)))->info() = static_cast<int>(m + k);
  for (Eigen::Index k = 0; k < m; ++k) cdt.insert_constraint(rim[k], rim[(k + 1) % m]);
  // A polygon that crosses or touches itself makes CGAL add intersection points or merge vertices.
  if (static_cast<Eigen::Index>(cdt.number_of_vertices()) != m + out.circle.rows())
    throw std::invalid_argument("triangulate_surround: the polygon is not simple");
  // in the triangulation's own order (the set's order is the faces' addresses, which differ from run to run)
  const std::set<Cdt::Face_handle> ring = outside_faces(cdt);
  std::vector<std::array<int, 3>> faces;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (ring.count(f)) faces.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  // Each polygon edge a -> b (counter-clockwise) must have the ring on its right: a face running b -> a.
  std::set<std::pair<int, int>> runs;
  for (const auto& f : faces)
    for (int k = 0; k < 3; ++k) runs.insert({f[k], f[(k + 1) % 3]});
  for (Eigen::Index k = 0; k < m; ++k)
    if (!runs.count({static_cast<int>((k + 1) % m), static_cast<int>(k)}))
      throw std::invalid_argument("triangulate_surround: the polygon is not simple and counter-clockwise");
  out.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    out.faces.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  return out;
}

}  // namespace genusmap
