// Python values as JSON, and option dicts read by io/options.hpp.
#include <dembreak/errors.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "common.hpp"

namespace dembreak::python {

namespace {

/// A Python or numpy integer as JSON: signed, unsigned above 2^63, else a number (out of range).
nlohmann::json integer_json(const py::handle& value) {
  const py::int_ i = value.attr("__index__")();
  try {
    return i.cast<long long>();
  } catch (const py::cast_error&) {
  }
  try {
    return i.cast<unsigned long long>();
  } catch (const py::cast_error&) {
  }
  return i.attr("__float__")().cast<double>();
}

} // namespace

nlohmann::json to_json(const py::handle& value, const std::string& where) {
  if (value.is_none())
    return nullptr;
  if (py::isinstance<py::bool_>(value))
    return value.cast<bool>();
  if (py::isinstance<py::str>(value))
    return value.cast<std::string>();
  if (py::isinstance<py::dict>(value)) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [k, v] : value.cast<py::dict>()) {
      const auto key = py::str(k).cast<std::string>();
      out[key] = to_json(v, where.empty() ? key : where + "." + key);
    }
    return out;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    nlohmann::json out = nlohmann::json::array();
    std::size_t k = 0;
    for (const auto& v : value)
      out.push_back(to_json(v, where + "[" + std::to_string(k++) + "]"));
    return out;
  }
  if (py::hasattr(value, "__index__")) // int, numpy integers
    return integer_json(value);
  if (py::hasattr(value, "__float__")) // float, numpy floats
    return value.attr("__float__")().cast<double>();
  throw parse_error("<dict>: key '" + where + "': " + py::repr(value).cast<std::string>() +
                    " is not a JSON value");
}

io::model_settings settings_from(const py::handle& options,
                                 const std::vector<std::string_view>& names) {
  if (options.is_none())
    return {};
  if (!py::isinstance<py::dict>(options))
    throw invalid_parameter("options = " + py::repr(options).cast<std::string>() +
                            " is invalid: must be a dict {name: value}");
  auto j = to_json(options, ""); // NaN and infinities as text, which JSON can hold
  for (auto& item : j.items()) {
    if (const auto& v = item.value(); v.is_number_float() && !std::isfinite(v.get<double>()))
      item.value() = std::isnan(v.get<double>()) ? "nan" : v.get<double>() > 0 ? "inf" : "-inf";
    if (std::find(names.begin(), names.end(), item.key()) == names.end()) {
      std::string valid;
      for (const auto n : names)
        valid += (valid.empty() ? "" : ", ") + std::string(n);
      throw parse_error("options: " + item.key() + " is not an option (valid: " + valid + ")");
    }
  }
  return io::options_from_json(j, "options", "");
}

std::vector<std::string_view> option_names_except(std::initializer_list<std::string_view> except) {
  std::vector<std::string_view> out;
  for (const auto& o : io::option_table())
    if (std::find(except.begin(), except.end(), o.name) == except.end())
      out.push_back(o.name);
  return out;
}

} // namespace dembreak::python
