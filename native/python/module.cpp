// The pybind11 module genusmap._genusmap: conversions and exceptions only; the algorithms live in native/src.
#include <pybind11/pybind11.h>

#include "bindings.h"

PYBIND11_MODULE(_genusmap, m) {
  m.doc() = "genusmap native library (arrays in, arrays and dicts out). Use the genusmap package, not this module.";
  genusmap::python::bind_io(m);
  genusmap::python::bind_topology(m);
  genusmap::python::bind_cut(m);
  genusmap::python::bind_uv(m);
  genusmap::python::bind_sphere(m);
  genusmap::python::bind_morph(m);
  genusmap::python::bind_names(m);
}
