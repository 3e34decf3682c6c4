#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "bindings.h"
#include "genusmap/common/stopwatch.h"
#include "genusmap/mesh/build_mesh.h"
#include "genusmap/topology/analyze_topology.h"
#include "genusmap/topology/polygon_numbering.h"

namespace py = pybind11;

namespace genusmap::python {
namespace {

py::list finding_list(const std::vector<Finding>& items) {
  py::list out;
  for (const Finding& f : items) {
    py::dict d;
    d["kind"] = f.kind;
    d["count"] = f.count;
    d["example"] = f.example;
    d["message"] = f.message;
    out.append(d);
  }
  return out;
}

py::object optional_int(int value) { return value < 0 ? py::object(py::none()) : py::object(py::int_(value)); }

py::dict component_dict(const ComponentTopology& c) {
  py::dict d;
  d["index"] = c.index;
  d["vertices"] = c.vertices;
  d["edges"] = c.edges;
  d["faces"] = c.faces;
  if (c.polygons >= 0) d["polygons"] = c.polygons;
  if (c.polygon_edges >= 0) d["polygon_edges"] = c.polygon_edges;
  d["euler_characteristic"] = c.euler_characteristic;
  d["boundary_loops"] = c.boundary_loops();
  d["boundary_loop_vertices"] = c.boundary_loop_vertices;
  d["orientable"] = c.orientable;
  d["closed"] = c.closed;
  d["genus"] = optional_int(c.genus);
  d["crosscaps"] = optional_int(c.crosscaps);
  return d;
}

}  // namespace

void put_findings(const Findings& findings, py::dict& out) {
  out["repairs"] = finding_list(findings.repairs);
  out["warnings"] = finding_list(findings.warnings);
  py::dict timings;
  for (const StageTime& t : findings.timings) {  // a stage met in several steps (mesh build and cut) adds up
    const py::str key(t.stage);
    timings[key] = (timings.contains(key) ? timings[key].cast<double>() : 0.0) + t.seconds;
  }
  out["timings"] = timings;
}

void put_findings(const Findings& build, const Findings& computation, py::dict& out) {
  Findings findings = build;
  findings.repairs.insert(findings.repairs.end(), computation.repairs.begin(), computation.repairs.end());
  findings.warnings.insert(findings.warnings.end(), computation.warnings.begin(), computation.warnings.end());
  findings.timings.insert(findings.timings.end(), computation.timings.begin(), computation.timings.end());
  put_findings(findings, out);
}

// The native progress callback calling a Python one. The native side copies the std::function freely without the
// GIL, so it holds a plain pointer to the Python callable, which the caller keeps alive for the whole call.
Progress python_progress(const py::function* callback) {
  return [callback](double fraction, const std::string& stage) {
    py::gil_scoped_acquire gil;
    py::object answer = (*callback)(fraction, stage);
    return answer.is_none() || answer.cast<bool>();
  };
}

PairArray pair_array(const std::vector<std::array<int, 2>>& pairs) {
  PairArray out(static_cast<Eigen::Index>(pairs.size()), 2);
  for (size_t i = 0; i < pairs.size(); ++i) out.row(static_cast<Eigen::Index>(i)) << pairs[i][0], pairs[i][1];
  return out;
}

std::vector<std::array<int, 2>> pair_vector(const Eigen::Ref<const PairArray>& pairs) {
  std::vector<std::array<int, 2>> out(static_cast<size_t>(pairs.rows()));
  for (Eigen::Index k = 0; k < pairs.rows(); ++k) out[static_cast<size_t>(k)] = {pairs(k, 0), pairs(k, 1)};
  return out;
}

void bind_topology(py::module_& m) {
  m.def(
      "analyze",
      [](const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F, bool weld,
         double weld_distance, bool strict, double zero_area_tolerance, std::optional<VectorXi> tri_polygon) {
        MeshBuildOptions options;
        options.weld = weld;
        options.weld_distance = weld_distance;
        options.validation.strict = strict;
        options.validation.zero_area_tolerance = zero_area_tolerance;
        Mesh mesh;
        TopologyReport report;
        {
          py::gil_scoped_release release;
          try {
            mesh = build_mesh(V, F, options);
            Stopwatch clock(mesh.findings.timings);
            report = analyze_topology(mesh, tri_polygon ? &*tri_polygon : nullptr);
            clock.lap("topology");
          } catch (const std::invalid_argument& error) {  // name the user's polygon, not a triangle of it
            if (!tri_polygon) throw;
            throw std::invalid_argument(polygon_wording(error.what(), *tri_polygon));
          }
          if (tri_polygon) number_findings_by_polygon(mesh.findings, *tri_polygon);
        }
        py::dict d;
        d["vertices"] = report.vertices;
        d["edges"] = report.edges;
        d["faces"] = report.faces;
        if (report.polygons >= 0) d["polygons"] = report.polygons;
        if (report.polygon_edges >= 0) d["polygon_edges"] = report.polygon_edges;
        d["euler_characteristic"] = report.euler_characteristic;
        d["genus"] = report.genus;
        d["boundary_loops"] = report.boundary_loops;
        d["orientable"] = report.orientable;
        d["closed"] = report.closed;
        py::list components;
        for (const ComponentTopology& c : report.components) components.append(component_dict(c));
        d["components"] = components;
        put_findings(mesh.findings, d);
        return d;
      },
      py::arg("V"), py::arg("F"), py::arg("weld") = false, py::arg("weld_distance") = -1.0, py::arg("strict") = false,
      py::arg("zero_area_tolerance") = 1e-14, py::arg("tri_polygon") = py::none(),
      "analyze(V float64 (n,3), F int32 (m,3), ...) -> dict; see genusmap.analyze");
  m.def(
      "polygon_wording",
      [](const std::string& message, const VectorXi& tri_polygon) { return polygon_wording(message, tri_polygon); },
      py::arg("message"), py::arg("tri_polygon"),
      "polygon_wording(message, tri_polygon int32 (m,)) -> str: 'face <t>' (an input triangle) read as "
      "'polygon <tri_polygon[t]>'");
  m.def(
      "findings_by_polygon",
      [](const py::list& items, const VectorXi& tri_polygon) {
        Findings findings;
        for (const py::handle& item : items) {
          const py::dict d = py::reinterpret_borrow<py::dict>(item);
          findings.warnings.push_back({d["kind"].cast<std::string>(), d["count"].cast<std::int64_t>(),
                                       d["example"].cast<std::int64_t>(), d["message"].cast<std::string>()});
        }
        number_findings_by_polygon(findings, tri_polygon);
        return finding_list(findings.warnings);
      },
      py::arg("findings"), py::arg("tri_polygon"),
      "findings_by_polygon(list of {kind, count, example, message}, tri_polygon int32 (m,)) -> the same findings "
      "naming the user's polygons (example and message) instead of input triangles");
}

}  // namespace genusmap::python
