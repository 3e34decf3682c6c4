#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>

#include "bindings.h"
#include "genusmap/mesh/build_mesh.h"
#include "genusmap/sphere/spherical_embedding.h"

namespace py = pybind11;

namespace genusmap::python {
namespace {

void put_distortion(const SphereDistortion& d, py::dict& out) {
  out["triangles"] = d.triangles;
  out["flipped"] = d.flipped;
  out["quasi_conformal_mean"] = d.quasi_conformal_mean;
  out["quasi_conformal_max"] = d.quasi_conformal_max;
  out["symmetric_dirichlet"] = d.symmetric_dirichlet;
  out["l2_stretch"] = d.l2_stretch;
  out["area_distortion"] = d.area_distortion;
}

py::dict component_dict(const SphereComponent& c, const Mesh& mesh) {
  py::dict d;
  d["index"] = c.index;
  d["vertices"] = c.vertices;
  d["faces"] = c.faces;
  d["capped_holes"] = c.capped_holes;
  d["puncture"] = c.puncture >= 0 ? mesh.surface.vertex_origin[c.puncture] : -1;
  d["mobius_iterations"] = c.mobius_iterations;
  d["sweeps"] = c.sweeps;
  d["initial_energy"] = c.initial_energy;
  d["energy"] = c.energy;
  d["bijective"] = c.certificate.bijective();
  d["area_sum"] = c.certificate.area_sum;
  d["min_det"] = c.certificate.min_det;
  d["radius_error"] = c.certificate.max_radius_error;
  py::dict metrics;
  put_distortion(c.distortion, metrics);
  d["metrics"] = metrics;
  return d;
}

const OptionFields<SphereOptions>& sphere_fields() {
  static const OptionFields<SphereOptions> fields = {
      {"mode", field(&SphereOptions::mode)},
      {"holes", field(&SphereOptions::holes)},
      {"iterations", field(&SphereOptions::iterations)},
      {"tolerance", field(&SphereOptions::tolerance)},
  };
  return fields;
}

}  // namespace

void bind_sphere(py::module_& m) {
  m.def(
      "spherical_embedding",
      [](const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F, bool weld,
         std::optional<py::function> progress, const py::kwargs& kwargs) {
        SphereOptions options = options_from(kwargs, sphere_fields(), "spherical_embedding");
        if (progress) options.progress = python_progress(&*progress);
        MeshBuildOptions build;
        build.weld = weld;
        build.halfedge = false;
        Mesh mesh;
        SphereResult r;
        {
          py::gil_scoped_release release;
          mesh = build_mesh(V, F, build);
          r = spherical_embedding(mesh, options);
        }
        py::dict out;
        out["positions"] = r.positions;
        out["faces"] = r.faces;
        out["vertex_origin"] = r.vertex_origin;
        out["vertex_component"] = r.vertex_component;
        out["face_origin"] = r.face_origin;
        out["input_numbering"] = r.input_numbering;
        out["bijective"] = r.bijective;
        py::dict metrics;
        put_distortion(r.distortion, metrics);
        out["metrics"] = metrics;
        py::list components;
        for (const SphereComponent& c : r.components) components.append(component_dict(c, mesh));
        out["components"] = components;
        put_findings(mesh.findings, r.findings, out);
        return out;
      },
      py::arg("V"), py::arg("F"), py::arg("weld") = false, py::arg("progress") = py::none(),
      "spherical_embedding(V, F, weld=False, progress=None, **options) -> dict; options mode, holes, iterations, "
      "tolerance (defaults: SphereOptions); see genusmap.spherical_embedding");
}

}  // namespace genusmap::python
