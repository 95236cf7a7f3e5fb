// Shared pieces of the Python bindings: the bind_* entry points of each area and the helpers that
// read Python option dicts through io/options.hpp.
#pragma once

#include <pybind11/pybind11.h>

#include <dembreak/io/options.hpp>

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace dembreak::python {

namespace py = pybind11;

void bind_materials(py::module_& m);
void bind_fracture_energy(py::module_& m);
void bind_role_functions(py::module_& m);
void bind_families(py::module_& m);
void bind_breakage_model(py::module_& m);

/// A Python object (dict, list, str, number, bool, None) as JSON; NaN and infinities are kept as
/// numbers so that validation names the parameter. `where` names the key path in errors.
[[nodiscard]] nlohmann::json to_json(const py::handle& value, const std::string& where);

/// The settings of io/options.hpp from a flat dict {name: value} of the options `names` (None:
/// the defaults), read by the reader of scenario files, LAMMPS keywords and dembreak-calc: the same
/// names, valid values and messages ("options: family_rule = 'magic' is invalid: ...").
[[nodiscard]] io::model_settings settings_from(const py::handle& options,
                                               const std::vector<std::string_view>& names);

/// The names of every option but those in `except`.
[[nodiscard]] std::vector<std::string_view>
option_names_except(std::initializer_list<std::string_view> except);

} // namespace dembreak::python
