#include "genusmap/mesh/build_mesh.h"

#include <sstream>
#include <stdexcept>

#include "common/openmesh_log.h"
#include "genusmap/common/stopwatch.h"
#include "genusmap/mesh/make_manifold.h"
#include "genusmap/mesh/validate_mesh.h"
#include "genusmap/mesh/weld_vertices.h"
#include "mesh/halfedge_mesh.h"

namespace genusmap {

std::shared_ptr<const HalfedgeMesh> make_halfedge_mesh(const RowMatrixX3d& positions, const RowMatrixX3i& faces) {
  auto result = std::make_shared<HalfedgeMesh>();
  OpenMeshTriMesh& om = result->mesh;
  om.reserve(static_cast<size_t>(positions.rows()), static_cast<size_t>(faces.rows()) * 3 / 2 + 3,
             static_cast<size_t>(faces.rows()));
  for (Eigen::Index v = 0; v < positions.rows(); ++v)
    om.add_vertex(OpenMeshTriMesh::Point(positions(v, 0), positions(v, 1), positions(v, 2)));
  OpenMeshLogCapture log;
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const auto fh = om.add_face(OpenMesh::VertexHandle(faces(f, 0)), OpenMesh::VertexHandle(faces(f, 1)),
                                OpenMesh::VertexHandle(faces(f, 2)));
    if (!fh.is_valid()) {
      std::ostringstream s;
      s << "internal error: the half-edge mesh refused repaired face " << f << " (" << log.text() << ")";
      throw std::logic_error(s.str());
    }
  }
  return result;
}

Frame bounding_box_frame(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F) {
  const auto [lo, hi] = face_vertex_bounds(V, F);
  // Halves first: hi - lo and hi + lo can overflow, their halves cannot.
  const Eigen::RowVector3d half = 0.5 * hi - 0.5 * lo;
  const double largest = half.maxCoeff();
  if (!(largest > 0.0)) {
    std::ostringstream s;
    s << "the mesh has no extent: every vertex its faces use is at the same point (" << lo[0] << ", " << lo[1] << ", "
      << lo[2] << ")";
    throw std::invalid_argument(s.str());
  }
  Frame frame;
  frame.centre = 0.5 * lo + 0.5 * hi;
  frame.half_diagonal = largest * (half / largest).norm();
  return frame;
}

RowMatrixX3d to_frame(const Eigen::Ref<const RowMatrixX3d>& V, const Frame& frame) {
  // (V - centre) / (2 h) = (V/2 - centre/2) / h: every intermediate stays finite.
  return ((0.5 * V).rowwise() - 0.5 * frame.centre) / frame.half_diagonal;
}

Mesh build_mesh(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                const MeshBuildOptions& options) {
  Mesh mesh;
  Stopwatch clock(mesh.findings.timings);
  check_mesh_arrays(V, F, /*used_only=*/true);  // a vertex no face uses is left out (reported as unreferenced)
  mesh.input_vertex_count = static_cast<int>(V.rows());
  mesh.input_face_count = static_cast<int>(F.rows());

  RowMatrixX3i faces = F;
  mesh.welded_to = VectorXi::LinSpaced(V.rows(), 0, static_cast<int>(V.rows()) - 1);
  if (options.weld) {
    double distance = options.weld_distance;
    if (!(distance > 0.0)) distance = 1e-6 * bounding_box_diagonal(V, F);
    if (!(distance > 0.0)) distance = 1e-12;  // all vertices coincide: merge exact copies only
    std::int64_t merged = 0;
    const VectorXi remap = weld_vertices(V, distance, merged, used_vertices(V.rows(), F));
    mesh.welded_to = remap;
    for (Eigen::Index f = 0; f < faces.rows(); ++f)
      for (int k = 0; k < 3; ++k) faces(f, k) = remap[faces(f, k)];
    if (merged > 0) {
      std::int64_t example = -1;
      for (Eigen::Index v = 0; v < remap.size() && example < 0; ++v)
        if (remap[v] != v) example = v;
      std::ostringstream s;
      s << "welded " << merged << " vertex/vertices lying within " << distance << " of another; first: vertex "
        << example << " into vertex " << remap[example];
      mesh.findings.repairs.push_back({"welded_vertex", merged, example, s.str()});
    }
    clock.lap("weld");
  }

  // Validation and everything after it work in the normalised frame.
  mesh.frame = bounding_box_frame(V, F);
  const RowMatrixX3d normalised = to_frame(V, mesh.frame);
  const VectorXi kept = select_valid_faces(normalised, faces, F, options.validation, mesh.findings);
  for (const Finding& w : mesh.findings.warnings) {
    if (w.kind == "zero_area_face" && w.count == kept.size()) {
      std::ostringstream s;
      s << "the mesh has no surface: all " << w.count
        << " face(s) have zero area (their vertices are collinear or coincide); first: face " << w.example;
      throw std::invalid_argument(s.str());
    }
  }
  RowMatrixX3i valid(kept.size(), 3);
  for (Eigen::Index i = 0; i < kept.size(); ++i) valid.row(i) = faces.row(kept[i]);
  clock.lap("validate");

  mesh.surface = make_manifold(valid, kept, mesh.findings);
  mesh.positions.resize(mesh.surface.vertex_origin.size(), 3);
  for (Eigen::Index v = 0; v < mesh.surface.vertex_origin.size(); ++v)
    mesh.positions.row(v) = normalised.row(mesh.surface.vertex_origin[v]);
  clock.lap("manifold");

  if (options.halfedge) {
    mesh.halfedge = make_halfedge_mesh(mesh.positions, mesh.surface.faces);
    clock.lap("halfedge");
  }
  return mesh;
}

}  // namespace genusmap
