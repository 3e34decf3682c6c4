#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "genusmap/geometry/triangle_distances.h"
#include "genusmap/mesh/validate_mesh.h"
#include "genusmap/morph/common_mesh.h"
#include "genusmap/morph/landmark_warp.h"
#include "genusmap/morph/part_pairing.h"
#include "genusmap/morph/sphere_alignment.h"
#include "genusmap/sphere/mesh_booleans.h"

namespace py = pybind11;

namespace genusmap::python {
namespace {

MappedSurface mapped(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                     const Eigen::Ref<const RowMatrixX3d>& P) {
  check_mesh_arrays(V, F);
  if (P.rows() != V.rows()) throw std::invalid_argument("the sphere positions need one row per vertex");
  return {V, F, P};
}

TriangleSurface surface(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F) {
  check_mesh_arrays(V, F);
  return {V, F};
}

py::dict alignment_dict(const SphereAlignment& alignment) {
  py::dict out;
  out["rotation"] = Eigen::Matrix3d(alignment.rotation);
  out["shape_turn"] = Eigen::Matrix3d(alignment.shape_turn);
  out["residual"] = alignment.residual;
  out["start"] = alignment.start;
  return out;
}

py::dict common_mesh_dict(const CommonMesh& common, const LandmarkWarp& warp,
                          const std::vector<std::string>& rims_skipped) {
  py::dict out;
  py::dict landmark_warp;
  landmark_warp["steps"] = static_cast<int>(warp.warp.steps.size());
  landmark_warp["rims_skipped"] = rims_skipped;
  landmark_warp["largest_move"] = warp.largest_move;
  landmark_warp["worst_inverse"] = warp.worst_inverse;
  landmark_warp["turn"] = Eigen::Matrix3d(warp.warp.turn);
  out["landmark_warp"] = landmark_warp;
  out["faces"] = common.faces;
  out["sphere"] = common.sphere;
  out["source"] = common.source;
  out["target"] = common.target;
  out["source_vertex"] = common.source_vertex;
  out["target_vertex"] = common.target_vertex;
  out["source_face"] = common.source_face;
  out["inserted"] = common.inserted;
  out["merged"] = common.merged;
  out["edge_splits"] = common.edge_splits;
  out["skipped"] = common.skipped;
  out["flips"] = common.flips;
  out["refined"] = common.refined;
  put_certificate(common.certificate, out);
  return out;
}

std::vector<RimRows> rim_pairs(const py::list& rims) {
  std::vector<RimRows> out;
  for (const py::handle rim : rims) {
    const auto t = rim.cast<py::tuple>();
    if (t.size() != 3) throw std::invalid_argument("a rim pair is (rows of A, rows of B, centre row of B)");
    RimRows r;
    r.a = t[0].cast<std::vector<int>>();
    r.b = t[1].cast<std::vector<int>>();
    r.b_centre = t[2].cast<int>();
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<SolidStep> solid_steps(const py::list& steps) {
  std::vector<SolidStep> ops;
  for (const py::handle step : steps) {
    const auto t = step.cast<py::tuple>();
    if (t.size() != 3) throw std::invalid_argument("a solid step is (V, F, add)");
    ops.push_back({surface(t[0].cast<RowMatrixX3d>(), t[1].cast<RowMatrixX3i>()), t[2].cast<bool>()});
  }
  return ops;
}

py::dict boolean_dict(const BooleanResult& r) {
  py::dict out;
  out["ok"] = r.ok;
  out["error"] = r.error;
  out["V"] = r.surface.positions;
  out["F"] = r.surface.faces;
  return out;
}

}  // namespace

void bind_morph(py::module_& m) {
  m.def(
      "sphere_alignment",
      [](const Eigen::Ref<const RowMatrixX3d>& VA, const Eigen::Ref<const RowMatrixX3i>& FA,
         const Eigen::Ref<const RowMatrixX3d>& PA, const Eigen::Ref<const RowMatrixX3d>& VB,
         const Eigen::Ref<const RowMatrixX3i>& FB, const Eigen::Ref<const RowMatrixX3d>& PB, int samples,
         int iterations) {
        const MappedSurface a = mapped(VA, FA, PA), b = mapped(VB, FB, PB);
        SphereAlignmentOptions options;
        options.samples = samples;
        options.iterations = iterations;
        SphereAlignment alignment;
        {
          py::gil_scoped_release release;
          alignment = align_spheres(a, b, options);
        }
        return alignment_dict(alignment);
      },
      py::arg("VA"), py::arg("FA"), py::arg("PA"), py::arg("VB"), py::arg("FB"), py::arg("PB"), py::arg("samples"),
      py::arg("iterations"),
      "sphere_alignment(VA, FA, PA, VB, FB, PB, samples, iterations) -> dict(rotation, shape_turn, residual, start): "
      "the sphere rotation that best pairs two certified sphere maps (align_spheres)");

  m.def(
      "morph_correspondence",
      [](const Eigen::Ref<const RowMatrixX3d>& VA, const Eigen::Ref<const RowMatrixX3i>& FA,
         const Eigen::Ref<const RowMatrixX3d>& PA, const Eigen::Ref<const RowMatrixX3d>& VB,
         const Eigen::Ref<const RowMatrixX3i>& FB, const Eigen::Ref<const RowMatrixX3d>& PB,
         const Eigen::Matrix3d& rotation, double tolerance, int max_vertices,
         const Eigen::Ref<const RowMatrixX2i>& landmarks, const py::list& rims) {
        const MappedSurface a = mapped(VA, FA, PA), b = mapped(VB, FB, PB);
        const std::vector<std::array<int, 2>> pairs = pair_vector(landmarks);
        const std::vector<RimRows> rim_rows = rim_pairs(rims);
        CommonMeshOptions resampling;
        resampling.tolerance = tolerance;
        resampling.max_vertices = max_vertices;
        LandmarkWarp warp;
        std::vector<std::string> skipped;
        CommonMesh common;
        {
          py::gil_scoped_release release;
          if (!pairs.empty()) warp = warp_to_landmarks(a, b, rotation, pairs);
          if (!rim_rows.empty()) skipped = warp_rims(a, b, rotation, rim_rows, pairs, warp.warp);
          common = common_mesh(a, b, rotation, resampling, warp.warp);
        }
        return common_mesh_dict(common, warp, skipped);
      },
      py::arg("VA"), py::arg("FA"), py::arg("PA"), py::arg("VB"), py::arg("FB"), py::arg("PB"), py::arg("rotation"),
      py::arg("tolerance"), py::arg("max_vertices"), py::arg("landmarks"), py::arg("rims") = py::list(),
      "morph_correspondence(VA, FA, PA, VB, FB, PB, rotation, tolerance, max_vertices, landmarks, rims=[]) -> dict: "
      "the common triangulation (common_mesh) of two certified sphere maps paired by the rotation "
      "(sphere_alignment), the first warped to meet the landmarks ((k,2) rows of A and B; warp_to_landmarks) and to "
      "carry each rim (rows of A, rows of B, row of B at the caps' centre or -1) onto its partner (warp_rims)");

  m.def(
      "solid_combination",
      [](const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F, const py::list& steps) {
        const TriangleSurface positive = surface(V, F);
        const std::vector<SolidStep> ops = solid_steps(steps);
        BooleanResult r;
        {
          py::gil_scoped_release release;
          r = solid_combination(positive, ops);
        }
        return boolean_dict(r);
      },
      py::arg("V"), py::arg("F"), py::arg("steps"),
      "solid_combination(V, F, steps) -> dict(ok, error, V, F): the closed solid (V, F) with each step (V, F, add) "
      "united (add) or subtracted in order (CGAL corefinement, exact constructions)");

  m.def(
      "hausdorff_distance",
      [](const Eigen::Ref<const RowMatrixX3d>& VA, const Eigen::Ref<const RowMatrixX3i>& FA,
         const Eigen::Ref<const RowMatrixX3d>& VB, const Eigen::Ref<const RowMatrixX3i>& FB, double spacing) {
        // the distance is between the faces: a vertex no face uses takes no part, whatever its coordinates
        check_mesh_arrays(VA, FA, /*used_only=*/true);
        check_mesh_arrays(VB, FB, /*used_only=*/true);
        const TriangleSurface a{VA, FA}, b{VB, FB};
        if (!(spacing > 0.0)) throw std::invalid_argument("the sample spacing must be positive");
        py::gil_scoped_release release;
        return hausdorff_distance(a, b, spacing);
      },
      py::arg("VA"), py::arg("FA"), py::arg("VB"), py::arg("FB"), py::arg("spacing"),
      "hausdorff_distance(VA, FA, VB, FB, spacing) -> float: symmetric Hausdorff distance sampled on a grid of the "
      "given spacing (CGAL)");

  m.def(
      "distances_to_triangles",
      [](const Eigen::Ref<const RowMatrixX3d>& X, const Eigen::Ref<const RowMatrixX3d>& V,
         const Eigen::Ref<const RowMatrixX3i>& F) {
        py::gil_scoped_release release;
        return Eigen::VectorXd(distances_to_triangles(X, V, F));
      },
      py::arg("X"), py::arg("V"), py::arg("F"),
      "distances_to_triangles(X, V, F) -> (m,) float64: per point of X its distance to the nearest triangle of (V, F) "
      "(a soup; zero-area triangles left out; inf if none is left), through an AABB tree (CGAL)");

  m.def(
      "pair_by_cost",
      [](const Eigen::MatrixXd& cost, double max_cost) { return pair_array(pair_by_cost(cost, max_cost)); },
      py::arg("cost"), py::arg("max_cost"),
      "pair_by_cost(cost, max_cost) -> (k,2) int32 (row, column): each row and column in at most one pair, pairs "
      "cheaper than max_cost only, as many as it allows and the cheapest of those (maximum weighted matching)");
}

}  // namespace genusmap::python
