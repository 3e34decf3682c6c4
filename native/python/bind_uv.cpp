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

// The keyword options of unwrap, each set into its UnwrapOptions field.
const OptionFields<UnwrapOptions>& unwrap_fields() {
  static const OptionFields<UnwrapOptions> fields = {
      {"method", field(&UnwrapOptions::method)},
      {"boundary", field(&UnwrapOptions::boundary)},
      {"spacing", field(&UnwrapOptions::spacing)},
      {"iterations", field(&UnwrapOptions::iterations)},
      {"pack", field(&UnwrapOptions::pack)},
      {"margin", field(&UnwrapOptions::margin)},
      {"prevent_overlap", field(&UnwrapOptions::prevent_overlap)},
      {"tolerance", field(&UnwrapOptions::tolerance)},
      {"conformal_weight", field(&UnwrapOptions::conformal_weight)},
      {"fill_holes", field(&UnwrapOptions::fill_holes)},
      {"max_cones", field(&UnwrapOptions::cones, &ConeOptions::max_cones)},
      {"max_scale", field(&UnwrapOptions::cones, &ConeOptions::max_scale)},
      {"target_energy", field(&UnwrapOptions::target_energy)},
      {"balance_steps", field(&UnwrapOptions::balance_steps)},
      {"mode", field(&UnwrapOptions::cut, &CutOptions::loop_style)},
      {"join", field(&UnwrapOptions::cut, &CutOptions::join)},
  };
  return fields;
}

py::dict chart_dict(const ChartReport& c) {
  py::dict d = metrics_dict(c.metrics);
  d["index"] = c.index;
  d["faces"] = c.faces;
  d["method"] = c.method;
  d["iterations"] = c.iterations;
  d["cones"] = c.cones;
  d["initial_energy"] = c.initial_energy;
  d["disk"] = c.disk;
  d["note"] = c.note.empty() ? py::object(py::none()) : py::object(py::str(c.note));
  return d;
}

// An unwrap result (input numbering) as the dict genusmap.unwrap returns.
py::dict unwrap_dict(const UnwrapResult& r, const Findings& build) {
  py::dict out;
  out["uv"] = r.uv;
  out["chart"] = r.chart;
  out["seams"] = pair_array(r.seams);
  out["added_seams"] = pair_array(r.added_seams);
  out["repair_seams"] = pair_array(r.repair_seams);
  out["cone_seams"] = pair_array(r.cone_seams);
  py::list charts, cut;
  for (const ChartReport& c : r.charts) charts.append(chart_dict(c));
  for (const ComponentCut& c : r.cut) cut.append(component_cut_dict(c));
  out["charts"] = charts;
  py::dict metrics = metrics_dict(r.metrics);
  metrics["seam_length"] = r.seam_length;
  metrics["packing_efficiency"] =
      r.packing_efficiency < 0 ? py::object(py::none()) : py::object(py::float_(r.packing_efficiency));
  out["metrics"] = metrics;
  out["cut"] = cut;
  put_findings(build, r.findings, out);
  return out;
}

}  // namespace

void bind_uv(py::module_& m) {
  py::register_exception<Cancelled>(m, "Cancelled");
  m.def(
      "unwrap",
      [](const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
         std::optional<PairArray> seams, std::optional<VectorXi> tri_polygon, bool weld,
         std::optional<py::function> progress, const py::kwargs& kwargs) {
        UnwrapOptions options = options_from(kwargs, unwrap_fields(), "unwrap");
        if (progress) options.progress = python_progress(&*progress);
        const std::vector<std::array<int, 2>> pairs = seams ? pair_vector(*seams) : std::vector<std::array<int, 2>>{};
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
        return unwrap_dict(r, mesh.findings);
      },
      py::arg("V"), py::arg("F"), py::arg("seams") = py::none(), py::arg("tri_polygon") = py::none(),
      py::arg("weld") = false, py::arg("progress") = py::none(),
      "unwrap(V, F, seams=None, tri_polygon=None, weld=False, progress=None, **options) -> dict; options method, "
      "boundary, spacing, iterations, pack, margin, prevent_overlap, tolerance, conformal_weight, fill_holes, "
      "max_cones, max_scale, target_energy, balance_steps, mode, join (defaults: UnwrapOptions); see genusmap.unwrap");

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
