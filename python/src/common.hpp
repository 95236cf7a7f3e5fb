// Shared pieces of the Python bindings: the bind_* entry points of each area and the helpers that
// read Python option dicts into the library's parameter aggregates.
#pragma once

#include <pybind11/pybind11.h>

#include <dembreak/families.hpp>

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>
#include <string_view>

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

/// A dict of options being read: rejects keys it was not asked for, names `prefix.key` in errors.
class options_dict {
public:
  options_dict(const py::handle& value, std::string prefix);

  /// Throws invalid_parameter unless every key is one of `known`.
  void allow_only(std::initializer_list<std::string_view> known) const;
  [[nodiscard]] bool has(std::string_view key) const;
  [[nodiscard]] double number(std::string_view key, double fallback) const;
  [[nodiscard]] long long integer(std::string_view key, long long fallback) const;
  [[nodiscard]] bool boolean(std::string_view key, bool fallback) const;
  [[nodiscard]] std::string text(std::string_view key, const std::string& fallback) const;
  [[nodiscard]] options_dict sub(std::string_view key) const;
  [[nodiscard]] std::string name(std::string_view key) const;

private:
  py::dict dict_;
  std::string prefix_;
};

/// families::params from a dict (keys: the field names; "rule": "capped", "batch" or "weighted").
[[nodiscard]] families::params families_params(const options_dict& o);
/// families::table_params from a dict ("selection": "nearest" or "stochastic_rounding").
[[nodiscard]] families::table_params table_params(const options_dict& o);

} // namespace dembreak::python
