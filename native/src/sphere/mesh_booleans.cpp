#include "genusmap/sphere/mesh_booleans.h"

#include <CGAL/Bbox_3.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <array>
#include <boost/iterator/function_output_iterator.hpp>
#include <cmath>
#include <cstdint>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "genusmap/geometry/degenerate_faces.h"

namespace genusmap {

namespace PMP = CGAL::Polygon_mesh_processing;

namespace {

using Inexact = CGAL::Exact_predicates_inexact_constructions_kernel;
using Exact = CGAL::Exact_predicates_exact_constructions_kernel;

template <class Kernel>
CGAL::Surface_mesh<typename Kernel::Point_3> to_cgal(const Eigen::Ref<const RowMatrixX3d>& V,
                                                     const Eigen::Ref<const RowMatrixX3i>& F) {
  using Mesh = CGAL::Surface_mesh<typename Kernel::Point_3>;
  Mesh mesh;
  std::vector<typename Mesh::Vertex_index> vertex(static_cast<size_t>(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    vertex[static_cast<size_t>(v)] = mesh.add_vertex(typename Kernel::Point_3(V(v, 0), V(v, 1), V(v, 2)));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const auto face = mesh.add_face(vertex[static_cast<size_t>(F(f, 0))], vertex[static_cast<size_t>(F(f, 1))],
                                    vertex[static_cast<size_t>(F(f, 2))]);
    if (face == Mesh::null_face())
      throw std::invalid_argument("mesh_booleans: face " + std::to_string(f) +
                                  " does not fit a manifold oriented surface");
  }
  return mesh;
}

// The faces as a surface mesh for distance queries, which need triangles, not a manifold: a face that does not fit
// the faces before it (a duplicate, or one over a non-manifold edge or vertex) gets corners of its own; a face with a
// repeated corner, a point or a segment on its other faces, is left out, and so is every vertex no face keeps (the
// distance samples vertices too).
CGAL::Surface_mesh<Inexact::Point_3> to_cgal_soup(const Eigen::Ref<const RowMatrixX3d>& V,
                                                  const Eigen::Ref<const RowMatrixX3i>& F) {
  using Mesh = CGAL::Surface_mesh<Inexact::Point_3>;
  Mesh mesh;
  const auto point = [&](int v) { return Inexact::Point_3(V(v, 0), V(v, 1), V(v, 2)); };
  std::vector<Mesh::Vertex_index> vertex(static_cast<size_t>(V.rows()), Mesh::null_vertex());
  const auto shared = [&](int v) {
    if (vertex[v] == Mesh::null_vertex()) vertex[v] = mesh.add_vertex(point(v));
    return vertex[v];
  };
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    if (a == b || b == c || c == a) continue;
    if (mesh.add_face(shared(a), shared(b), shared(c)) == Mesh::null_face())
      mesh.add_face(mesh.add_vertex(point(a)), mesh.add_vertex(point(b)), mesh.add_vertex(point(c)));
  }
  std::vector<Mesh::Vertex_index> isolated;  // made for a face that then took corners of its own
  for (const auto v : mesh.vertices())
    if (mesh.is_isolated(v)) isolated.push_back(v);
  for (const auto v : isolated) mesh.remove_vertex(v);
  return mesh;
}

template <class Point>
TriangleSurface from_cgal(const CGAL::Surface_mesh<Point>& mesh) {
  TriangleSurface out;
  out.positions.resize(static_cast<Eigen::Index>(mesh.number_of_vertices()), 3);
  std::vector<int> index(mesh.num_vertices(), -1);
  int next = 0;
  for (const auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    out.positions.row(next) << CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z());
    index[static_cast<size_t>(v.idx())] = next++;
  }
  out.faces.resize(static_cast<Eigen::Index>(mesh.number_of_faces()), 3);
  int row = 0;
  for (const auto f : mesh.faces()) {
    int corner = 0;
    for (const auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (corner < 3) out.faces(row, corner) = index[static_cast<size_t>(v.idx())];
      ++corner;
    }
    if (corner != 3) throw std::logic_error("mesh_booleans: corefinement returned a face that is not a triangle");
    ++row;
  }
  return out;
}

// Per face of a and of b: whether the other surface has a face with its three corners in the same cells of a grid far
// finer than the surfaces (positions scaled back from a normalised frame differ in the last bits; faces whose corners
// straddle a cell wall are not found, which only costs sampling them). Returns the largest distance between
// the corners of two faces found alike: every point of such a face lies that near to the other face.
double shared_faces(const TriangleSurface& a, const TriangleSurface& b, std::vector<char>& shared_a,
                    std::vector<char>& shared_b) {
  shared_a.assign(static_cast<size_t>(a.faces.rows()), 0);
  shared_b.assign(static_cast<size_t>(b.faces.rows()), 0);
  if (a.faces.rows() == 0 || b.faces.rows() == 0 || !a.positions.allFinite() || !b.positions.allFinite()) return 0.0;
  const Eigen::Vector3d lo = a.positions.colwise().minCoeff().cwiseMin(b.positions.colwise().minCoeff()).transpose();
  const Eigen::Vector3d hi = a.positions.colwise().maxCoeff().cwiseMax(b.positions.colwise().maxCoeff()).transpose();
  const double reach = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
  const double cell = 1e-9 * std::max((hi - lo).norm(), 1e-6 * reach);
  if (!(cell > 0.0) || !std::isfinite(cell)) return 0.0;  // a point, or far beyond any grid: none alike
  // Per face: its corners' cells in lexicographic order (the key) and the corners in that order; a face with two
  // corners in one cell (the grid too coarse for it) has no key and is sampled.
  using Cell = std::array<std::int64_t, 3>;
  struct Face {
    std::array<Cell, 3> key;
    std::array<Eigen::Vector3d, 3> corner;
    int index;
    bool operator<(const Face& o) const { return key < o.key; }
  };
  auto keyed = [&](const TriangleSurface& s) {
    std::vector<Face> out;
    out.reserve(static_cast<size_t>(s.faces.rows()));
    for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
      std::array<std::pair<Cell, int>, 3> corners;
      for (int k = 0; k < 3; ++k) {
        corners[k].second = s.faces(f, k);
        for (int c = 0; c < 3; ++c)
          corners[k].first[c] = static_cast<std::int64_t>(std::floor((s.positions(s.faces(f, k), c) - lo[c]) / cell));
      }
      std::sort(corners.begin(), corners.end());
      if (corners[0].first == corners[1].first || corners[1].first == corners[2].first) continue;
      Face face{{corners[0].first, corners[1].first, corners[2].first}, {}, static_cast<int>(f)};
      for (int k = 0; k < 3; ++k) face.corner[k] = s.positions.row(corners[k].second).transpose();
      out.push_back(face);
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  const std::vector<Face> ka = keyed(a), kb = keyed(b);
  double deviation = 0.0;
  for (size_t i = 0, j = 0; i < ka.size() && j < kb.size();) {
    if (ka[i] < kb[j]) {
      ++i;
    } else if (kb[j] < ka[i]) {
      ++j;
    } else {
      for (int k = 0; k < 3; ++k) deviation = std::max(deviation, (ka[i].corner[k] - kb[j].corner[k]).norm());
      shared_a[ka[i++].index] = 1;
      shared_b[kb[j++].index] = 1;
    }
  }
  return deviation;
}

// The surface's faces not flagged, with only the vertices they use.
TriangleSurface without_faces(const TriangleSurface& s, const std::vector<char>& flagged) {
  std::vector<int> index(static_cast<size_t>(s.positions.rows()), -1);
  TriangleSurface out;
  out.faces.resize(static_cast<Eigen::Index>(std::count(flagged.begin(), flagged.end(), 0)), 3);
  int vertices = 0;
  Eigen::Index row = 0;
  for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
    if (flagged[f]) continue;
    for (int k = 0; k < 3; ++k) {
      int& v = index[s.faces(f, k)];
      if (v < 0) v = vertices++;
      out.faces(row, k) = v;
    }
    ++row;
  }
  out.positions.resize(vertices, 3);
  for (Eigen::Index v = 0; v < s.positions.rows(); ++v)
    if (index[v] >= 0) out.positions.row(index[v]) = s.positions.row(v);
  return out;
}

// Axis-aligned bounding box of an operand.
struct Box {
  Eigen::RowVector3d lo, hi;
  explicit Box(const TriangleSurface& s)
      : lo(s.positions.rows() ? Eigen::RowVector3d(s.positions.colwise().minCoeff()) : Eigen::RowVector3d::Zero()),
        hi(s.positions.rows() ? Eigen::RowVector3d(s.positions.colwise().maxCoeff()) : Eigen::RowVector3d::Zero()) {}
  bool apart(const Box& o) const { return (hi.array() < o.lo.array()).any() || (o.hi.array() < lo.array()).any(); }
};

// The steps as groups applied by one corefinement each, in order. Two steps whose operands' bounding boxes are apart
// commute whatever their kinds (the operands do not meet, so (S u A) - B = (S - B) u A), and steps of one kind
// commute always; so each step joins the first group of its kind after the last group with an operand whose box
// meets its own (the step it must follow), or starts a group at the end. A group's operands have boxes pairwise
// apart: joined into one mesh they still bound a volume without self-intersections, and one corefinement of the
// solid with them costs about what one with a single operand does. Steps whose boxes meet keep their order.
std::vector<std::vector<size_t>> operand_groups(const std::vector<SolidStep>& steps) {
  std::vector<std::vector<size_t>> groups;
  std::vector<Box> boxes;
  for (const SolidStep& step : steps) boxes.emplace_back(step.operand);
  for (size_t i = 0; i < steps.size(); ++i) {
    size_t g = groups.size();
    while (g > 0 &&
           std::all_of(groups[g - 1].begin(), groups[g - 1].end(), [&](size_t j) { return boxes[i].apart(boxes[j]); }))
      --g;
    while (g < groups.size() && steps[groups[g][0]].add != steps[i].add) ++g;
    if (g == groups.size()) groups.emplace_back();
    groups[g].push_back(i);
  }
  return groups;
}

// The operands of `group` as one mesh of several components.
template <class Kernel>
CGAL::Surface_mesh<typename Kernel::Point_3> to_cgal_joined(const std::vector<SolidStep>& steps,
                                                            const std::vector<size_t>& group) {
  Eigen::Index vertices = 0, faces = 0;
  for (size_t i : group) {
    vertices += steps[i].operand.positions.rows();
    faces += steps[i].operand.faces.rows();
  }
  RowMatrixX3d V(vertices, 3);
  RowMatrixX3i F(faces, 3);
  vertices = faces = 0;
  for (size_t i : group) {
    const TriangleSurface& s = steps[i].operand;
    V.middleRows(vertices, s.positions.rows()) = s.positions;
    F.middleRows(faces, s.faces.rows()) = s.faces.array() + static_cast<int>(vertices);
    vertices += s.positions.rows();
    faces += s.faces.rows();
  }
  return to_cgal<Kernel>(V, F);
}

// The first pair of faces of `range` that CGAL finds intersecting (as self_intersects() defines it, over the whole
// mesh's connectivity), as rows of the faces the mesh was made from; {-1, -1} if none. The search stops at the first
// pair: the output iterator throws it.
template <class FaceRange>
std::array<int, 2> first_intersecting_pair(const CGAL::Surface_mesh<Inexact::Point_3>& mesh, const FaceRange& range) {
  using Face = CGAL::Surface_mesh<Inexact::Point_3>::Face_index;
  struct Found {
    std::array<int, 2> faces;
  };
  auto stop = boost::make_function_output_iterator([](const std::pair<Face, Face>& pair) {
    throw Found{{static_cast<int>(pair.first.idx()), static_cast<int>(pair.second.idx())}};
  });
  try {
    PMP::self_intersections(range, mesh, stop);
  } catch (const Found& found) {
    return found.faces;
  }
  return {-1, -1};
}

}  // namespace

std::array<int, 2> intersecting_faces(const Eigen::Ref<const RowMatrixX3d>& V,
                                      const Eigen::Ref<const RowMatrixX3i>& F) {
  const auto mesh = to_cgal<Inexact>(V, F);  // faces in the rows' order
  return first_intersecting_pair(mesh, faces(mesh));
}

std::array<int, 2> intersecting_faces(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                      Eigen::Index first_new) {
  using Mesh = CGAL::Surface_mesh<Inexact::Point_3>;
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, int>;
  const Eigen::Index m = F.rows();
  if (first_new >= m) return {-1, -1};
  // Finding the surroundings takes about one pass of box intersections over the whole surface: worth it while the new
  // faces are few (a round's caps on a fine mesh: a twentieth of the faces, a range a tenth), not when they are a good
  // part of it (a knot's long caps: nearly a third, a range of a third).
  if (4 * (m - first_new) > m) return intersecting_faces(V, F);
  std::vector<Box> fresh, all;
  all.reserve(static_cast<size_t>(m));
  for (Eigen::Index f = 0; f < m; ++f) {
    CGAL::Bbox_3 box;
    for (int k = 0; k < 3; ++k) {
      const auto p = V.row(F(f, k));
      box += CGAL::Bbox_3(p[0], p[1], p[2], p[0], p[1], p[2]);
    }
    all.emplace_back(box, static_cast<int>(f));
    if (f >= first_new) fresh.emplace_back(box, static_cast<int>(f));
  }
  // the new faces and every face whose box meets one of theirs (closed boxes: touching counts)
  std::vector<char> near(static_cast<size_t>(m), 0);
  CGAL::box_intersection_d(fresh.begin(), fresh.end(), all.begin(), all.end(),
                           [&](const Box& a, const Box& b) { near[a.info()] = near[b.info()] = 1; });
  std::vector<Mesh::Face_index> range;
  for (Eigen::Index f = 0; f < m; ++f)
    if (near[f] || f >= first_new) range.push_back(Mesh::Face_index(static_cast<Mesh::size_type>(f)));
  return first_intersecting_pair(to_cgal<Inexact>(V, F), range);
}

bool self_intersects(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F) {
  return intersecting_faces(V, F)[0] >= 0;
}

BooleanResult solid_combination(const TriangleSurface& positive, const std::vector<SolidStep>& steps) {
  using Mesh = CGAL::Surface_mesh<Exact::Point_3>;
  BooleanResult result;
  const auto part = [&](size_t i) { return std::to_string(steps[i].part >= 0 ? steps[i].part : static_cast<int>(i)); };
  // A degenerate face can keep the corefinement from terminating: refused up front, named.
  const auto degenerate = [&](const TriangleSurface& s, const std::string& name) {
    const int f = first_degenerate_face(s.positions, s.faces);
    if (f >= 0)
      result.error = "face " + std::to_string(f) + " of " + name +
                     " is degenerate (its corners are collinear): the Booleans need every face to span a triangle";
    return f >= 0;
  };
  if (degenerate(positive, "the positive")) return result;
  for (size_t i = 0; i < steps.size(); ++i)
    if (degenerate(steps[i].operand, "part " + part(i))) return result;
  try {
    Mesh solid = to_cgal<Exact>(positive.positions, positive.faces);
    for (const std::vector<size_t>& group : operand_groups(steps)) {
      const SolidStep& first = steps[group[0]];
      Mesh operand = group.size() == 1 ? to_cgal<Exact>(first.operand.positions, first.operand.faces)
                                       : to_cgal_joined<Exact>(steps, group);
      Mesh out;
      const bool ok = first.add ? PMP::corefine_and_compute_union(solid, operand, out)
                                : PMP::corefine_and_compute_difference(solid, operand, out);
      if (!ok) {
        std::string names;
        for (size_t i : group) names += (names.empty() ? "" : ", ") + part(i);
        result.error = std::string(first.add ? "the union with" : "the difference with") +
                       (group.size() == 1 ? " part " : " parts ") + names + " does not bound a volume";
        return result;
      }
      solid = std::move(out);
    }
    result.surface = from_cgal(solid);
    result.ok = true;
  } catch (const std::exception& e) {
    result.error = std::string("corefinement failed: ") + e.what();
  }
  return result;
}

double hausdorff_distance(const TriangleSurface& a, const TriangleSurface& b, double sample_spacing) {
  std::vector<char> shared_a, shared_b;
  const double shared = shared_faces(a, b, shared_a, shared_b);
  auto all = [](const std::vector<char>& flags) { return std::find(flags.begin(), flags.end(), 0) == flags.end(); };
  if (all(shared_a) && all(shared_b)) return shared;
  const auto A = to_cgal_soup(a.positions, a.faces);
  const auto B = to_cgal_soup(b.positions, b.faces);
  const auto sampling = PMP::parameters::use_grid_sampling(true).grid_spacing(sample_spacing);
  // Sampled from each side: the faces the other surface does not also have (a shared face is within `shared`).
  auto one_way = [&](const TriangleSurface& from, const std::vector<char>& alike, const auto& from_mesh,
                     const auto& to_mesh) {
    if (all(alike)) return 0.0;
    if (std::find(alike.begin(), alike.end(), 1) == alike.end())
      return PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(from_mesh, to_mesh, sampling);
    const TriangleSurface rest = without_faces(from, alike);
    return PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(to_cgal_soup(rest.positions, rest.faces), to_mesh,
                                                                     sampling);
  };
  return std::max({shared, one_way(a, shared_a, A, B), one_way(b, shared_b, B, A)});
}

}  // namespace genusmap
