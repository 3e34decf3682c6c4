#pragma once
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include <array>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "genusmap/common/enum_names.h"
#include "genusmap/common/findings.h"
#include "genusmap/common/progress.h"
#include "genusmap/cut/cut_handles.h"

namespace genusmap {
struct SphereCertificate;
}

namespace genusmap::python {

void bind_io(pybind11::module_& m);
void bind_topology(pybind11::module_& m);
void bind_cut(pybind11::module_& m);
void bind_uv(pybind11::module_& m);
void bind_names(pybind11::module_& m);
void bind_sphere(pybind11::module_& m);
void bind_morph(pybind11::module_& m);

/// One component of a handle cut as a plain dict (index, genus, method, loops, disk, reason, ...).
pybind11::dict component_cut_dict(const ComponentCut& c);

/// The native progress callback calling the Python callable `callback` (fraction, stage) -> bool or None; it takes
/// the GIL for each call. The caller keeps the callable alive for the whole computation.
Progress python_progress(const pybind11::function* callback);

/// Repairs, warnings and timings as plain Python values (lists of dicts; dict stage -> seconds).
void put_findings(const Findings& findings, pybind11::dict& out);
/// put_findings of the mesh build's findings followed by the warnings and timings of the computation on it.
void put_findings(const Findings& build, const Findings& computation, pybind11::dict& out);

/// A sphere triangulation's certificate (sphere_metrics.h) as the keys bijective, area_sum and min_det of `out`.
void put_certificate(const SphereCertificate& certificate, pybind11::dict& out);

using PairArray = Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>;
/// Vertex pairs between a numpy (k,2) int32 array and the library's vector of pairs.
PairArray pair_array(const std::vector<std::array<int, 2>>& pairs);
std::vector<std::array<int, 2>> pair_vector(const Eigen::Ref<const PairArray>& pairs);

// ---- keyword options: one converter per field of an options struct ----

/// The value of option `name` as a T: an enum from its name (enum_names.h), anything else by pybind11's cast.
/// Throws std::invalid_argument naming the option for a value of the wrong type or an unknown name.
template <class T>
T option_value(const pybind11::handle& value, const std::string& name) {
  try {
    if constexpr (has_enum_names_v<T>)
      return from_string<T>(value.cast<std::string>());
    else
      return value.cast<T>();
  } catch (const pybind11::cast_error&) {
    throw std::invalid_argument(name + " cannot be " + std::string(pybind11::str(pybind11::repr(value))));
  }
}

/// Sets one field of an Options struct from the Python value of the option named by the key it is stored under.
template <class Options>
using OptionField = std::function<void(Options&, const pybind11::handle&, const std::string&)>;
template <class Options>
using OptionFields = std::map<std::string, OptionField<Options>>;

/// The converter of the field `member` of Options.
template <class Options, class T>
OptionField<Options> field(T Options::*member) {
  return [member](Options& o, const pybind11::handle& v, const std::string& name) {
    o.*member = option_value<T>(v, name);
  };
}

/// The converter of the field `member` of the struct `part` inside Options (e.g. UnwrapOptions::cut.join).
template <class Options, class Part, class T>
OptionField<Options> field(Part Options::*part, T Part::*member) {
  return [part, member](Options& o, const pybind11::handle& v, const std::string& name) {
    (o.*part).*member = option_value<T>(v, name);
  };
}

/// Options with their defaults, then every keyword of `kwargs` set by its converter in `fields`. Throws
/// std::invalid_argument for a keyword `function` does not have, listing the ones it has.
template <class Options>
Options options_from(const pybind11::kwargs& kwargs, const OptionFields<Options>& fields, const std::string& function) {
  Options options;
  for (const auto& [key, value] : kwargs) {
    const std::string name = pybind11::str(key);
    const auto it = fields.find(name);
    if (it == fields.end()) {
      std::string known;
      for (const auto& entry : fields) known += (known.empty() ? "" : ", ") + entry.first;
      throw std::invalid_argument(function + "() has no option '" + name + "' (options: " + known + ")");
    }
    it->second(options, value, name);
  }
  return options;
}

}  // namespace genusmap::python
