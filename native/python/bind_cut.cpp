#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <optional>
#include <stdexcept>

#include "bindings.h"
#include "genusmap/common/stopwatch.h"
#include "genusmap/cut/cut_handles.h"
#include "genusmap/cut/cut_open.h"
#include "genusmap/geometry/cotan_laplacian.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/mesh/build_mesh.h"
#include "genusmap/solve/sparse_solver.h"

namespace py = pybind11;

namespace genusmap::python {

LoopStyle loop_style_from(const std::string& mode) {
  if (mode == "lee") return LoopStyle::lee;
  if (mode == "paragraph") return LoopStyle::paragraph;
  throw std::invalid_argument("mode must be 'lee' or 'paragraph', got '" + mode + "'");
}

JoinMethod join_from(const std::string& join) {
  if (join == "geodesic") return JoinMethod::geodesic;
  if (join == "parameter") return JoinMethod::parameter;
  throw std::invalid_argument("join must be 'geodesic' or 'parameter', got '" + join + "'");
}

pybind11::dict component_cut_dict(const ComponentCut& c) {
  pybind11::dict d;
  d["index"] = c.index;
  d["genus"] = c.genus < 0 ? pybind11::object(pybind11::none()) : pybind11::object(pybind11::int_(c.genus));
  d["boundary_loops"] = c.boundary_loops;
  d["method"] = to_string(c.method);
  d["loops"] = c.loops;
  d["reeb_loops"] =
      c.reeb_loops < 0 ? pybind11::object(pybind11::none()) : pybind11::object(pybind11::int_(c.reeb_loops));
  d["critical_points"] =
      c.critical_points < 0 ? pybind11::object(pybind11::none()) : pybind11::object(pybind11::int_(c.critical_points));
  d["disk"] = c.disk;
  d["reason"] = c.reason.empty() ? pybind11::object(pybind11::none()) : pybind11::object(pybind11::str(c.reason));
  return d;
}

void bind_cut(py::module_& m) {
  m.def(
      "cut_open",
      [](const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
         const Eigen::Ref<const Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>>& seams, bool weld) {
        MeshBuildOptions build;
        build.weld = weld;
        Mesh mesh;
        CutMesh cut;
        {
          py::gil_scoped_release release;
          mesh = build_mesh(V, F, build);
          const SurfaceGraph graph = build_surface_graph(mesh.positions, mesh.surface.faces);
          std::vector<std::array<int, 2>> pairs(static_cast<size_t>(seams.rows()));
          for (Eigen::Index k = 0; k < seams.rows(); ++k) pairs[k] = {seams(k, 0), seams(k, 1)};
          const std::vector<char> seam = seam_flags(graph, mesh.surface.vertex_origin, pairs);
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
      "time_laplacian_solve",
      [](const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F) {
        py::gil_scoped_release release;
        Eigen::SparseMatrix<double> L = cotan_laplacian(V, F);
        Eigen::SparseMatrix<double> I(L.rows(), L.cols());
        I.setIdentity();
        L += 1e-8 * I;  // the Laplacian is singular; a tiny shift makes it definite without changing the work
        const Eigen::MatrixXd b = Eigen::MatrixXd::Ones(L.rows(), 1);
        const auto start = std::chrono::steady_clock::now();
        SparseSolver solver;
        solver.factor(L);
        const Eigen::MatrixXd x = solver.solve(b);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (!x.allFinite()) throw std::runtime_error("the floor's solve produced non-finite values");
        return std::make_pair(seconds, SparseSolver::backend());
      },
      py::arg("V"), py::arg("F"),
      "Benchmarks' floor: seconds for one Cholesky solve of the cotangent Laplacian of (V, F) (symbolic analysis, "
      "numeric factorization and one solve), and the solver backend.");

  m.def(
      "cut_handles",
      [](const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
         std::optional<VectorXi> tri_polygon, const std::string& mode, const std::string& join, bool handles_only,
         bool smoothing, bool weld, bool tree_cotree) {
        CutOptions options;
        options.loop_style = loop_style_from(mode);
        options.join = join_from(join);
        options.handles_only = handles_only;
        options.smoothing = smoothing;
        options.force_tree_cotree = tree_cotree;
        MeshBuildOptions build;
        build.weld = weld;
        build.halfedge = false;  // the cut works on its own edge graph
        Mesh mesh;
        CutResult cut;
        {
          py::gil_scoped_release release;
          mesh = build_mesh(V, F, build);
          VectorXi face_polygon;
          if (tri_polygon) {
            if (tri_polygon->size() != F.rows())
              throw std::invalid_argument("tri_polygon needs one entry per triangle");
            face_polygon.resize(mesh.face_count());
            for (int f = 0; f < mesh.face_count(); ++f) face_polygon[f] = (*tri_polygon)[mesh.surface.face_origin[f]];
          }
          cut = cut_handles(mesh, options, tri_polygon ? &face_polygon : nullptr);
        }
        const VectorXi& origin = mesh.surface.vertex_origin;
        Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor> seams(static_cast<Eigen::Index>(cut.seams.size()), 2);
        for (size_t i = 0; i < cut.seams.size(); ++i) {
          seams(static_cast<Eigen::Index>(i), 0) = origin[cut.seams[i][0]];
          seams(static_cast<Eigen::Index>(i), 1) = origin[cut.seams[i][1]];
        }
        py::list loops;
        for (const CutLoop& l : cut.loops) {
          py::dict d;
          std::vector<int> vertices;
          for (int v : l.vertices) vertices.push_back(origin[v]);
          d["vertices"] = vertices;
          d["kind"] = to_string(l.kind);
          d["length"] = l.length;
          d["component"] = l.component;
          d["smoothed"] = l.smoothed;
          loops.append(d);
        }
        py::list components;
        for (const ComponentCut& c : cut.components) components.append(component_cut_dict(c));
        py::dict out;
        out["seams"] = seams;
        out["loops"] = loops;
        out["components"] = components;
        out["seam_length"] = cut.seam_length;
        Findings findings = mesh.findings;
        findings.warnings.insert(findings.warnings.end(), cut.findings.warnings.begin(), cut.findings.warnings.end());
        findings.timings.insert(findings.timings.end(), cut.findings.timings.begin(), cut.findings.timings.end());
        put_findings(findings, out);
        return out;
      },
      py::arg("V"), py::arg("F"), py::arg("tri_polygon") = py::none(), py::arg("mode") = "lee",
      py::arg("join") = "geodesic", py::arg("handles_only") = false, py::arg("smoothing") = true,
      py::arg("weld") = false, py::arg("tree_cotree") = false,
      "cut_handles(V, F, ...) -> dict; see genusmap.cut_handles");
}

}  // namespace genusmap::python
