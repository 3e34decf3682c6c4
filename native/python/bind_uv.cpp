#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>

#include "bindings.h"
#include "genusmap/mesh/build_mesh.h"
#include "genusmap/uv/unwrap.h"
#include "genusmap/uv/uv_metrics.h"

namespace py = pybind11;

namespace genusmap::python {
namespace {

using PairArray = Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>;

UnwrapMethod method_from(const std::string& method) {
  if (method == "auto") return UnwrapMethod::automatic;
  if (method == "tutte") return UnwrapMethod::tutte;
  if (method == "mvc") return UnwrapMethod::mean_value;
  if (method == "harmonic") return UnwrapMethod::harmonic;
  if (method == "conformal") return UnwrapMethod::conformal;
  if (method == "bff") return UnwrapMethod::boundary_first;
  throw std::invalid_argument("method must be 'auto', 'tutte', 'mvc', 'harmonic', 'conformal' or 'bff', got '" +
                              method + "'");
}

BoundaryShape boundary_from(const std::string& boundary) {
  if (boundary == "circle") return BoundaryShape::circle;
  if (boundary == "square") return BoundaryShape::square;
  throw std::invalid_argument("boundary must be 'circle' or 'square', got '" + boundary + "'");
}

BoundarySpacing spacing_from(const std::string& spacing) {
  if (spacing == "arc_length") return BoundarySpacing::arc_length;
  if (spacing == "uniform") return BoundarySpacing::uniform;
  throw std::invalid_argument("spacing must be 'arc_length' or 'uniform', got '" + spacing + "'");
}

py::dict metrics_dict(const UVMetrics& m) {
  py::dict d;
  d["triangles"] = m.triangles;
  d["flipped"] = m.flipped;
  d["degenerate"] = m.degenerate;
  d["overlaps"] = m.overlaps;
  d["overlaps_capped"] = m.overlaps_capped;
  d["quasi_conformal_mean"] = m.quasi_conformal_mean;
  d["quasi_conformal_max"] = m.quasi_conformal_max;
  d["symmetric_dirichlet"] = m.symmetric_dirichlet;
  d["l2_stretch"] = m.l2_stretch;
  d["area"] = m.area;
  d["charts"] = m.charts;
  return d;
}

PairArray pair_array(const std::vector<std::array<int, 2>>& pairs) {
  PairArray out(static_cast<Eigen::Index>(pairs.size()), 2);
  for (size_t i = 0; i < pairs.size(); ++i) out.row(static_cast<Eigen::Index>(i)) << pairs[i][0], pairs[i][1];
  return out;
}

}  // namespace

void bind_uv(py::module_& m) {
  py::register_exception<Cancelled>(m, "Cancelled");
  m.def(
      "unwrap",
      [](const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
         std::optional<PairArray> seams, const std::string& method, std::optional<VectorXi> tri_polygon,
         const std::string& boundary, const std::string& spacing, int iterations, bool pack, double margin, bool weld,
         const std::string& mode, const std::string& join, bool prevent_overlap, double tolerance,
         double conformal_weight, bool fill_holes, int max_cones, double max_scale, double target_energy,
         int balance_steps, std::optional<py::function> progress) {
        UnwrapOptions options;
        options.method = method_from(method);
        options.boundary = boundary_from(boundary);
        options.spacing = spacing_from(spacing);
        options.iterations = iterations;
        options.pack = pack;
        options.margin = margin;
        options.prevent_overlap = prevent_overlap;
        options.tolerance = tolerance;
        options.conformal_weight = conformal_weight;
        options.fill_holes = fill_holes;
        options.cones.max_cones = max_cones;
        options.cones.max_scale = max_scale;
        options.target_energy = target_energy;
        options.balance_steps = balance_steps;
        options.cut.loop_style = loop_style_from(mode);
        options.cut.join = join_from(join);
        if (progress) {
          // The native side copies the std::function freely without the GIL, so it holds a plain pointer to the
          // Python callable, which `progress` keeps alive for the whole call.
          const py::function* callback = &*progress;
          options.progress = [callback](double fraction, const std::string& stage) {
            py::gil_scoped_acquire gil;
            py::object answer = (*callback)(fraction, stage);
            return answer.is_none() || answer.cast<bool>();
          };
        }
        std::vector<std::array<int, 2>> pairs;
        if (seams) {
          pairs.resize(static_cast<size_t>(seams->rows()));
          for (Eigen::Index k = 0; k < seams->rows(); ++k) pairs[k] = {(*seams)(k, 0), (*seams)(k, 1)};
        }
        MeshBuildOptions build;
        build.weld = weld;
        build.halfedge = false;
        Mesh mesh;
        UnwrapResult r;
        {
          py::gil_scoped_release release;
          mesh = build_mesh(V, F, build);
          r = unwrap(mesh, F, options, seams ? &pairs : nullptr, tri_polygon ? &*tri_polygon : nullptr);
        }
        py::dict out;
        out["uv"] = r.uv;
        out["chart"] = r.chart;
        out["seams"] = pair_array(r.seams);
        out["added_seams"] = pair_array(r.added_seams);
        out["repair_seams"] = pair_array(r.repair_seams);
        out["cone_seams"] = pair_array(r.cone_seams);
        py::list charts;
        for (const ChartReport& c : r.charts) {
          py::dict d = metrics_dict(c.metrics);
          d["index"] = c.index;
          d["faces"] = c.faces;
          d["method"] = c.method;
          d["iterations"] = c.iterations;
          d["cones"] = c.cones;
          d["initial_energy"] = c.initial_energy;
          d["disk"] = c.disk;
          d["note"] = c.note.empty() ? py::object(py::none()) : py::object(py::str(c.note));
          charts.append(d);
        }
        out["charts"] = charts;
        py::dict metrics = metrics_dict(r.metrics);
        metrics["seam_length"] = r.seam_length;
        metrics["packing_efficiency"] =
            r.packing_efficiency < 0 ? py::object(py::none()) : py::object(py::float_(r.packing_efficiency));
        out["metrics"] = metrics;
        py::list cut;
        for (const ComponentCut& c : r.cut) cut.append(component_cut_dict(c));
        out["cut"] = cut;
        Findings findings = mesh.findings;
        findings.warnings.insert(findings.warnings.end(), r.findings.warnings.begin(), r.findings.warnings.end());
        findings.timings.insert(findings.timings.end(), r.findings.timings.begin(), r.findings.timings.end());
        put_findings(findings, out);
        return out;
      },
      py::arg("V"), py::arg("F"), py::arg("seams") = py::none(), py::arg("method") = "auto",
      py::arg("tri_polygon") = py::none(), py::arg("boundary") = "circle", py::arg("spacing") = "arc_length",
      py::arg("iterations") = 30, py::arg("pack") = true, py::arg("margin") = 0.01, py::arg("weld") = false,
      py::arg("mode") = "lee", py::arg("join") = "geodesic", py::arg("prevent_overlap") = true,
      py::arg("tolerance") = 1e-3, py::arg("conformal_weight") = 0.0, py::arg("fill_holes") = true,
      py::arg("max_cones") = 12, py::arg("max_scale") = 4.0, py::arg("target_energy") = 4.4,
      py::arg("balance_steps") = 3, py::arg("progress") = py::none(), "unwrap(V, F, ...) -> dict; see genusmap.unwrap");

  m.def(
      "uv_metrics",
      [](const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
         const Eigen::Ref<const CornerUV>& uv, bool overlaps) {
        if (uv.rows() != F.rows()) throw std::invalid_argument("uv needs one row of 3 corners per triangle");
        for (Eigen::Index t = 0; t < uv.rows(); ++t)
          if (!uv.row(t).allFinite())
            throw std::invalid_argument("uv of triangle " + std::to_string(t) + " is not finite");
        for (Eigen::Index v = 0; v < V.rows(); ++v)
          if (!V.row(v).allFinite())
            throw std::invalid_argument("vertex " + std::to_string(v) + " has a non-finite coordinate");
        for (Eigen::Index t = 0; t < F.rows(); ++t)
          for (int k = 0; k < 3; ++k)
            if (F(t, k) < 0 || F(t, k) >= V.rows())
              throw std::invalid_argument("face " + std::to_string(t) + " uses vertex " + std::to_string(F(t, k)) +
                                          " but the mesh has " + std::to_string(V.rows()) + " vertices");
        UVMetrics metrics;
        {
          py::gil_scoped_release release;
          int count = 0;
          const VectorXi chart = uv_charts(F, uv, count);
          metrics = uv_metrics(V, F, uv, chart, overlaps);
        }
        return metrics_dict(metrics);
      },
      py::arg("V"), py::arg("F"), py::arg("uv"), py::arg("overlaps") = true,
      "uv_metrics(V, F, uv (m,6) per-corner UVs) -> dict; see genusmap.uv_metrics");
}

}  // namespace genusmap::python
