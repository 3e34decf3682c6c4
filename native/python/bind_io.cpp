#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "genusmap/io/read_polygons.h"
#include "genusmap/mesh/triangulate_polygons.h"

namespace py = pybind11;

namespace genusmap::python {

void bind_io(py::module_& m) {
  m.def(
      "read_polygons",
      [](const std::string& path) {
        PolygonSoup soup;
        {
          py::gil_scoped_release release;
          soup = read_polygons(path);
        }
        return py::make_tuple(soup.positions, soup.loop_vertices, soup.polygon_sizes);
      },
      py::arg("path"),
      "read_polygons(path) -> (V float64 (n,3), loop_vertices int32 (L,), polygon_sizes int32 (P,)); positions "
      "exactly as stored in the file; ValueError naming the file and the line or element if it cannot be read.");

  m.def(
      "triangulate_polygons",
      [](const Eigen::Ref<const VectorXi>& loop_vertices, const Eigen::Ref<const VectorXi>& polygon_sizes) {
        Triangulation t = triangulate_polygons(loop_vertices, polygon_sizes);
        return py::make_tuple(t.faces, t.tri_polygon, t.skipped, t.first_skipped);
      },
      py::arg("loop_vertices"), py::arg("polygon_sizes"),
      "triangulate_polygons(loop_vertices int32 (L,), polygon_sizes int32 (P,)) -> "
      "(F int32 (m,3), tri_polygon int32 (m,), skipped, first_skipped)");
}

}  // namespace genusmap::python
