#pragma once
#include <pybind11/pybind11.h>

#include "genusmap/common/findings.h"

namespace genusmap::python {

void bind_io(pybind11::module_& m);
void bind_topology(pybind11::module_& m);
void bind_cut(pybind11::module_& m);
void bind_uv(pybind11::module_& m);

/// Repairs, warnings and timings as plain Python values (lists of dicts; dict stage -> seconds).
void put_findings(const Findings& findings, pybind11::dict& out);

}  // namespace genusmap::python
