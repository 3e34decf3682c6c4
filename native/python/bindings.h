#pragma once
#include <pybind11/pybind11.h>

#include <string>

#include "genusmap/common/findings.h"
#include "genusmap/cut/cut_handles.h"

namespace genusmap::python {

void bind_io(pybind11::module_& m);
void bind_topology(pybind11::module_& m);
void bind_cut(pybind11::module_& m);
void bind_uv(pybind11::module_& m);

/// Option strings shared by the cut and unwrap bindings; throw std::invalid_argument for an unknown value.
LoopStyle loop_style_from(const std::string& mode);
JoinMethod join_from(const std::string& join);
/// One component of a handle cut as a plain dict (index, genus, method, loops, disk, reason, ...).
pybind11::dict component_cut_dict(const ComponentCut& c);

/// Repairs, warnings and timings as plain Python values (lists of dicts; dict stage -> seconds).
void put_findings(const Findings& findings, pybind11::dict& out);

}  // namespace genusmap::python
