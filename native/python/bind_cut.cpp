#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>

#include "bindings.h"
#include "genusmap/cut/cut_handles.h"
#include "genusmap/cut/cut_open.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/mesh/build_mesh.h"
#include "genusmap/topology/polygon_numbering.h"

namespace py = pybind11;

namespace genusmap::python {

pybind11::dict component_cut_dict(const ComponentCut& c) {
  pybind11::dict d;
  d["index"] = c.index;
  d["genus"] = c.genus < 0 ? pybind11::object(pybind11::none()) : pybind11::object(pybind11::int_(c.genus));
  d["boundary_loops"] = c.boundary_loops;
  d["method"] = to_string(c.method);
  d["loops"] = c.loops;
  d["cotree_loops"] = c.cotree_loops;
  d["reeb_loops"] =
      c.reeb_loops < 0 ? pybind11::object(pybind11::none()) : pybind11::object(pybind11::int_(c.reeb_loops));
  d["critical_points"] =
      c.critical_points < 0 ? pybind11::object(pybind11::none()) : pybind11::object(pybind11::int_(c.critical_points));
  d["disk"] = c.disk;
  d["reason"] = c.reason.empty() ? pybind11::object(pybind11::none()) : pybind11::object(pybind11::str(c.reason));
  return d;
}

namespace {

// The keyword options of cut_handles, each set into its CutOptions field.
const OptionFields<CutOptions>& cut_fields() {
  static const OptionFields<CutOptions> fields = {
      {"mode", field(&CutOptions::loop_style)},
      {"join", field(&CutOptions::join)},
      {"handles_only", field(&CutOptions::handles_only)},
      {"smoothing", field(&CutOptions::smoothing)},
      {"tree_cotree", field(&CutOptions::force_tree_cotree)},
      {"prefer_tunnels", field(&CutOptions::prefer_tunnels)},
  };
  return fields;
}

// Per Mesh face, the user's polygon of the input triangle it was built from.
VectorXi mesh_face_polygon(const Mesh& mesh, const VectorXi& tri_polygon, Eigen::Index input_faces) {
  check_tri_polygon(tri_polygon, input_faces);
  VectorXi face_polygon(mesh.face_count());
  for (int f = 0; f < mesh.face_count(); ++f) face_polygon[f] = tri_polygon[mesh.surface.face_origin[f]];
  return face_polygon;
}

py::dict loop_dict(const CutLoop& l) {
  py::dict d;
  d["vertices"] = l.vertices;
  d["kind"] = to_string(l.kind);
  d["length"] = l.length;
  d["component"] = l.component;
  d["smoothed"] = l.smoothed;
  return d;
}

// A cut in the input's numbering as the dict genusmap.cut_handles returns.
py::dict cut_dict(const CutResult& cut, const Findings& build) {
  py::list loops, components;
  for (const CutLoop& l : cut.loops) loops.append(loop_dict(l));
  for (const ComponentCut& c : cut.components) components.append(component_cut_dict(c));
  py::dict out;
  out["seams"] = pair_array(cut.seams);
  out["loops"] = loops;
  out["components"] = components;
  out["seam_length"] = cut.seam_length;
  put_findings(build, cut.findings, out);
  return out;
}

}  // namespace

void bind_cut(py::module_& m) {
  m.def(
      "cut_open",
      [](const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
         const Eigen::Ref<const PairArray>& seams, bool weld) {
        MeshBuildOptions build;
        build.weld = weld;
        Mesh mesh;
        CutMesh cut;
        {
          py::gil_scoped_release release;
          mesh = build_mesh(V, F, build);
          const SurfaceGraph graph = build_surface_graph(mesh.positions, mesh.surface.faces);
          const std::vector<char> seam = seam_flags(graph, mesh.surface.vertex_origin, pair_vector(seams));
          cut = cut_open(mesh.positions, mesh.surface.faces, graph, seam);
        }
        VectorXi vertex_origin(cut.vertex_origin.size());
        for (Eigen::Index v = 0; v < vertex_origin.size(); ++v)
          vertex_origin[v] = mesh.surface.vertex_origin[cut.vertex_origin[v]];
        py::list components;
        for (const ComponentTopology& c : cut.topology.components) {
          py::dict d;
          d["euler_characteristic"] = c.euler_characteristic;
          d["boundary_loops"] = c.boundary_loops();
          d["disk"] = c.euler_characteristic == 1 && c.boundary_loops() == 1;
          components.append(d);
        }
        py::dict out;
        // the input's own positions (the library works in a normalised frame): each cut vertex copies its origin's
        RowMatrixX3d positions(vertex_origin.size(), 3);
        for (Eigen::Index v = 0; v < vertex_origin.size(); ++v) positions.row(v) = V.row(vertex_origin[v]);
        out["V"] = positions;
        out["F"] = cut.faces;
        out["vertex_origin"] = vertex_origin;
        out["face_origin"] = mesh.surface.face_origin;
        out["face_flipped"] = Eigen::VectorXi(mesh.surface.face_flipped.cast<int>());
        out["components"] = components;
        return out;
      },
      py::arg("V"), py::arg("F"), py::arg("seams"), py::arg("weld") = false,
      "cut_open(V, F, seams (k,2) input vertex pairs) -> dict; see genusmap.cut_open");

  m.def(
      "cut_handles",
      [](const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
         std::optional<VectorXi> tri_polygon, bool weld, const py::kwargs& kwargs) {
        const CutOptions options = options_from(kwargs, cut_fields(), "cut_handles");
        MeshBuildOptions build;
        build.weld = weld;
        build.halfedge = false;  // the cut works on its own edge graph
        Mesh mesh;
        CutResult cut;
        {
          py::gil_scoped_release release;
          mesh = build_mesh(V, F, build);
          VectorXi face_polygon;
          if (tri_polygon) face_polygon = mesh_face_polygon(mesh, *tri_polygon, F.rows());
          cut = to_input_numbering(cut_handles(mesh, options, tri_polygon ? &face_polygon : nullptr), mesh);
        }
        return cut_dict(cut, mesh.findings);
      },
      py::arg("V"), py::arg("F"), py::arg("tri_polygon") = py::none(), py::arg("weld") = false,
      "cut_handles(V, F, tri_polygon=None, weld=False, **options) -> dict; options mode, join, handles_only, "
      "smoothing, tree_cotree, prefer_tunnels (defaults: CutOptions); see genusmap.cut_handles");
}

}  // namespace genusmap::python
