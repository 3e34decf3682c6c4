#include "genusmap/sphere/mesh_booleans.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <exception>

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

}  // namespace

bool self_intersects(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F) {
  return PMP::does_self_intersect(to_cgal<Inexact>(V, F));
}

BooleanResult solid_combination(const TriangleSurface& positive, const std::vector<SolidStep>& steps) {
  using Mesh = CGAL::Surface_mesh<Exact::Point_3>;
  BooleanResult result;
  try {
    Mesh solid = to_cgal<Exact>(positive.positions, positive.faces);
    for (size_t i = 0; i < steps.size(); ++i) {
      Mesh operand = to_cgal<Exact>(steps[i].operand.positions, steps[i].operand.faces);
      Mesh out;
      const bool ok = steps[i].add ? PMP::corefine_and_compute_union(solid, operand, out)
                                   : PMP::corefine_and_compute_difference(solid, operand, out);
      if (!ok) {
        result.error = std::string(steps[i].add ? "the union with" : "the difference with") + " part " +
                       std::to_string(i) + " does not bound a volume";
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
  const auto A = to_cgal<Inexact>(a.positions, a.faces);
  const auto B = to_cgal<Inexact>(b.positions, b.faces);
  const auto sampling = PMP::parameters::use_grid_sampling(true).grid_spacing(sample_spacing);
  return std::max(PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(A, B, sampling),
                  PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(B, A, sampling));
}

}  // namespace genusmap
