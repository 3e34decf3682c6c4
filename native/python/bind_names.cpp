#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "genusmap/common/enum_names.h"
#include "genusmap/cut/cut_handles.h"
#include "genusmap/sphere/spherical_embedding.h"
#include "genusmap/uv/boundary_map.h"
#include "genusmap/uv/unwrap.h"

namespace py = pybind11;

namespace genusmap::python {
namespace {

// Adds the name table of E to `out` under its option's name: option -> tuple of names in the enum's order.
template <class E>
void add_names(py::dict& out) {
  py::tuple names = py::cast(enum_names<E>());
  out[py::str(EnumNames<E>::option)] = names;
}

}  // namespace

void bind_names(py::module_& m) {
  m.def(
      "option_names",
      [] {
        py::dict out;
        add_names<UnwrapMethod>(out);
        add_names<LoopStyle>(out);
        add_names<JoinMethod>(out);
        add_names<BoundaryShape>(out);
        add_names<BoundarySpacing>(out);
        add_names<SphereMode>(out);
        add_names<SphereHoles>(out);
        return out;
      },
      "option_names() -> dict option -> tuple of the names it accepts (method, mode, join, boundary, spacing, "
      "sphere_mode, holes), in "
      "the library's order; the first is not necessarily the default");
  m.def(
      "result_names",
      [] {
        py::dict out;
        add_names<CutMethod>(out);
        add_names<LoopKind>(out);
        return out;
      },
      "result_names() -> dict field -> tuple of the names a result field takes ('cut method': a component's "
      "method, 'loop kind': a loop's kind)");
}

}  // namespace genusmap::python
