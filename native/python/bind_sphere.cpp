#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>

#include "bindings.h"
#include "genusmap/mesh/build_mesh.h"
#include "genusmap/sphere/remove_handles.h"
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
  d["start"] = to_string(c.start);
  d["puncture"] = c.puncture >= 0 ? mesh.surface.vertex_origin[c.puncture] : -1;
  d["mobius_iterations"] = c.mobius_iterations;
  d["steps"] = c.steps;
  d["sweeps"] = c.sweeps;
  d["initial_energy"] = c.initial_energy;
  d["energy"] = c.energy;
  put_certificate(c.certificate, d);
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

const OptionFields<HandleRemovalOptions>& removal_fields() {
  static const OptionFields<HandleRemovalOptions> fields = {
      {"mode", field(&HandleRemovalOptions::loops, &HandleLoopOptions::style)},
      {"smoothing", field(&HandleRemovalOptions::loops, &HandleLoopOptions::smoothing)},
      {"prefer_tunnels", field(&HandleRemovalOptions::loops, &HandleLoopOptions::prefer_tunnels)},
      {"growth_steps", field(&HandleRemovalOptions::strip, &StripOptions::growth_steps)},
      {"poisson", field(&HandleRemovalOptions::poisson)},
      {"reconstruction", field(&HandleRemovalOptions::reconstruction)},
      {"fill_holes", field(&HandleRemovalOptions::fill_holes)},
  };
  return fields;
}

py::dict handle_dict(const RemovedHandle& h) {
  py::dict d;
  d["component"] = h.component;
  d["round"] = h.round;
  d["loop"] = h.loop;
  d["loop_kind"] = to_string(h.loop_kind);
  d["kind"] = to_string(h.kind);
  d["strip_faces"] = h.strip_faces;
  d["growth_distance"] = h.growth_distance;
  d["smoothed_faces"] = h.smoothed_faces;
  d["rim_vertices"] = h.rim_vertices;
  d["cap_vertices"] = h.cap_vertices;
  d["bulge"] = h.bulge;
  d["rim_dihedral"] = h.rim_dihedral;
  d["fan_rim_dihedral"] = h.fan_rim_dihedral;
  d["fan_caps"] = h.fan_caps;
  return d;
}

// Mesh vertices as input vertices (-1 stays -1: cap vertices).
VectorXi input_vertices(const VectorXi& mesh_vertex, const Mesh& mesh) {
  VectorXi out(mesh_vertex.size());
  for (Eigen::Index i = 0; i < mesh_vertex.size(); ++i)
    out[i] = mesh_vertex[i] >= 0 ? mesh.surface.vertex_origin[mesh_vertex[i]] : -1;
  return out;
}

py::dict removal_dict(const HandleRemovalResult& r, const Mesh& mesh) {
  py::dict out;
  out["positive"] = py::make_tuple(r.positive.positions, r.positive.faces);
  py::list negatives, kinds, handles, origins;
  for (size_t i = 0; i < r.negatives.size(); ++i) {
    negatives.append(py::make_tuple(r.negatives[i].positions, r.negatives[i].faces));
    kinds.append(to_string(r.kinds[i]));
    handles.append(handle_dict(r.handles[i]));
    origins.append(input_vertices(r.negative_origin[i], mesh));
  }
  out["negatives"] = negatives;
  out["kinds"] = kinds;
  out["handles"] = handles;
  out["positive_origin"] = input_vertices(r.positive_origin, mesh);
  out["negative_origin"] = origins;
  out["genus"] = r.genus;
  out["overlapping"] = r.overlapping;
  out["boolean_order"] = r.boolean_order;
  out["welded_to"] = mesh.welded_to;
  py::dict rec;
  rec["computed"] = r.reconstruction.computed;
  rec["ok"] = r.reconstruction.ok;
  rec["error"] = r.reconstruction.error;
  rec["genus"] = r.reconstruction.genus;
  rec["hausdorff"] = r.reconstruction.hausdorff;
  rec["hausdorff_ratio"] = r.reconstruction.hausdorff_ratio;
  out["reconstruction"] = rec;
  return out;
}

}  // namespace

void put_certificate(const SphereCertificate& certificate, py::dict& out) {
  out["bijective"] = certificate.bijective();
  out["area_sum"] = certificate.area_sum;
  out["min_det"] = certificate.min_det;
}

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

  m.def(
      "remove_handles",
      [](const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F, bool weld,
         std::optional<py::function> progress, const py::kwargs& kwargs) {
        HandleRemovalOptions options = options_from(kwargs, removal_fields(), "remove_handles");
        if (progress) options.progress = python_progress(&*progress);
        MeshBuildOptions build;
        build.weld = weld;
        build.halfedge = false;
        Mesh mesh;
        HandleRemovalResult r;
        {
          py::gil_scoped_release release;
          mesh = build_mesh(V, F, build);
          r = remove_handles(mesh, options);
        }
        py::dict out = removal_dict(r, mesh);
        put_findings(mesh.findings, r.findings, out);
        return out;
      },
      py::arg("V"), py::arg("F"), py::arg("weld") = false, py::arg("progress") = py::none(),
      "remove_handles(V, F, weld=False, progress=None, **options) -> dict; options mode, smoothing, prefer_tunnels, "
      "growth_steps, poisson, reconstruction, fill_holes; see genusmap.remove_handles");
  m.def(
      "self_intersects",
      [](const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F) {
        check_mesh_arrays(V, F);
        py::gil_scoped_release release;
        return self_intersects(V, F);
      },
      py::arg("V"), py::arg("F"),
      "self_intersects(V, F) -> bool: two triangles of an oriented manifold surface meet other than along their shared "
      "vertices and edges (CGAL)");
}

}  // namespace genusmap::python
