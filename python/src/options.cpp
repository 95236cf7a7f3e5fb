// Python values as JSON and option dicts as the library's parameter aggregates.
#include <dembreak/errors.hpp>

#include <cmath>
#include <string>

#include "common.hpp"

namespace dembreak::python {

nlohmann::json to_json(const py::handle& value, const std::string& where) {
  if (value.is_none())
    return nullptr;
  if (py::isinstance<py::bool_>(value))
    return value.cast<bool>();
  if (py::isinstance<py::int_>(value))
    return value.cast<long long>();
  if (py::isinstance<py::float_>(value))
    return value.cast<double>();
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
  if (py::hasattr(value, "__float__")) // numpy scalars
    return value.attr("__float__")().cast<double>();
  throw parse_error("<dict>: key '" + where + "': " + py::repr(value).cast<std::string>() +
                    " is not a JSON value");
}

options_dict::options_dict(const py::handle& value, std::string prefix)
    : prefix_(std::move(prefix)) {
  if (value.is_none())
    return;
  if (!py::isinstance<py::dict>(value))
    throw invalid_parameter((prefix_.empty() ? std::string("options") : prefix_) +
                            " is invalid: must be a dict");
  dict_ = value.cast<py::dict>();
}

std::string options_dict::name(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
}

void options_dict::allow_only(std::initializer_list<std::string_view> known) const {
  for (const auto& item : dict_) {
    const auto key = py::str(item.first).cast<std::string>();
    bool found = false;
    std::string list;
    for (auto k : known) {
      found = found || key == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    if (!found)
      throw invalid_parameter("unknown option '" + name(key) + "' (valid: " + list + ")");
  }
}

bool options_dict::has(std::string_view key) const {
  return dict_.contains(py::str(std::string(key))) && !dict_[py::str(std::string(key))].is_none();
}

double options_dict::number(std::string_view key, double fallback) const {
  if (!has(key))
    return fallback;
  try {
    return dict_[py::str(std::string(key))].cast<double>();
  } catch (const py::cast_error&) {
    throw invalid_parameter(name(key) + " is invalid: must be a number");
  }
}

long long options_dict::integer(std::string_view key, long long fallback) const {
  if (!has(key))
    return fallback;
  const double v = number(key, 0.0);
  require(std::isfinite(v) && v == std::floor(v) && std::abs(v) < 9.0e15, name(key), v,
          "an integer");
  return static_cast<long long>(v);
}

bool options_dict::boolean(std::string_view key, bool fallback) const {
  if (!has(key))
    return fallback;
  const auto v = dict_[py::str(std::string(key))];
  if (!py::isinstance<py::bool_>(v))
    throw invalid_parameter(name(key) + " is invalid: must be True or False");
  return v.cast<bool>();
}

std::string options_dict::text(std::string_view key, const std::string& fallback) const {
  if (!has(key))
    return fallback;
  const auto v = dict_[py::str(std::string(key))];
  if (!py::isinstance<py::str>(v))
    throw invalid_parameter(name(key) + " is invalid: must be a string");
  return v.cast<std::string>();
}

options_dict options_dict::sub(std::string_view key) const {
  return {has(key) ? py::handle(dict_[py::str(std::string(key))]) : py::handle(py::none()),
          name(key)};
}

families::params families_params(const options_dict& o) {
  o.allow_only({"ratio", "classes", "min_relative_size", "batch_size", "batch_tolerance",
                "max_batches", "rule", "weight_tolerance", "weight_iterations", "max_families",
                "min_effective_fraction"});
  families::params p;
  p.ratio = o.number("ratio", p.ratio);
  p.classes = static_cast<int>(o.integer("classes", p.classes));
  p.min_relative_size = o.number("min_relative_size", p.min_relative_size);
  p.batch_size = static_cast<int>(o.integer("batch_size", p.batch_size));
  p.batch_tolerance = o.number("batch_tolerance", p.batch_tolerance);
  p.max_batches = static_cast<int>(o.integer("max_batches", p.max_batches));
  p.rule = families::rule_named(o.text("rule", families::rule_name(p.rule)));
  p.weight_tolerance = o.number("weight_tolerance", p.weight_tolerance);
  p.weight_iterations = static_cast<int>(o.integer("weight_iterations", p.weight_iterations));
  const auto max_families = o.integer("max_families", static_cast<long long>(p.max_families));
  require(max_families >= 1, o.name("max_families"), double(max_families), ">= 1");
  p.max_families = static_cast<std::size_t>(max_families);
  p.min_effective_fraction = o.number("min_effective_fraction", p.min_effective_fraction);
  p.validate();
  return p;
}

families::table_params table_params(const options_dict& o) {
  o.allow_only({"t10_step", "t10_max", "families", "selection"});
  families::table_params p;
  p.t10_step = o.number("t10_step", p.t10_step);
  p.t10_max = o.number("t10_max", p.t10_max);
  const auto count = o.integer("families", static_cast<long long>(p.families));
  require(count >= 1, o.name("families"), double(count), ">= 1");
  p.families = static_cast<std::size_t>(count);
  const auto selection = o.text("selection", "nearest");
  if (selection == "nearest")
    p.select = families::selection::nearest;
  else if (selection == "stochastic_rounding")
    p.select = families::selection::stochastic_rounding;
  else
    throw invalid_parameter(o.name("selection") + " = '" + selection +
                            "' is invalid: must be nearest or stochastic_rounding");
  p.validate();
  return p;
}

} // namespace dembreak::python
