// Materials from JSON files (optional: needs nlohmann/json). Format: README "Material files".
//
// Units are SI (m, J/kg, Pa, kg/m³). Unknown keys, missing keys and values of the wrong type are
// parse_errors naming the file and the key; out-of-range values are invalid_parameter naming the
// parameter (material::validate).
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "../errors.hpp"
#include "../material.hpp"

namespace dembreak::io {

/// A JSON object being read: knows its file and key path, and rejects keys it was not asked for.
class json_object {
public:
  json_object(const nlohmann::json& j, std::string source, std::string path)
      : j_(j), source_(std::move(source)), path_(std::move(path)) {
    if (!j_.is_object())
      fail_at(path_.empty() ? "top level" : path_, "an object");
  }

  /// Throws unless every key of the object is one of `known`.
  void allow_only(std::initializer_list<std::string_view> known) const {
    for (const auto& item : j_.items()) {
      bool found = false;
      for (auto k : known)
        found = found || item.key() == k;
      if (!found)
        throw parse_error(source_ + ": unknown key '" + key_path(item.key()) +
                          "' (allowed: " + list(known) + ")");
    }
  }

  [[nodiscard]] bool has(std::string_view key) const {
    return j_.contains(key) && !j_.at(std::string(key)).is_null();
  }

  [[nodiscard]] double number(std::string_view key) const {
    if (!j_.contains(key))
      fail(key, "a number (the key is missing)");
    const auto& v = j_.at(std::string(key));
    if (!v.is_number())
      fail(key, "a number");
    return v.get<double>();
  }
  [[nodiscard]] double number(std::string_view key, double fallback) const {
    return has(key) ? number(key) : fallback;
  }
  [[nodiscard]] std::optional<double> optional_number(std::string_view key) const {
    return has(key) ? std::optional<double>(number(key)) : std::nullopt;
  }
  [[nodiscard]] std::string string(std::string_view key) const {
    if (!j_.contains(key) || !j_.at(std::string(key)).is_string())
      fail(key, "a string");
    return j_.at(std::string(key)).get<std::string>();
  }
  [[nodiscard]] json_object object(std::string_view key) const {
    if (!j_.contains(key))
      fail(key, "an object (the key is missing)");
    return {j_.at(std::string(key)), source_, key_path(key)};
  }
  /// A [a, b] pair of numbers.
  [[nodiscard]] std::pair<double, double> pair(std::string_view key) const {
    const auto& v = j_.contains(key) ? j_.at(std::string(key)) : nlohmann::json();
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
      fail(key, "an array of two numbers");
    return {v[0].get<double>(), v[1].get<double>()};
  }

  /// The member `key`, or null when it is absent.
  [[nodiscard]] const nlohmann::json& member(std::string_view key) const {
    static const nlohmann::json absent;
    return j_.contains(key) ? j_.at(std::string(key)) : absent;
  }

  /// Member `key` as an array of T.
  template <class T> [[nodiscard]] std::vector<T> array(std::string_view key) const {
    return array_of<T>(member(key), key);
  }
  /// `value` (found under `key`) as an array of T.
  template <class T>
  [[nodiscard]] std::vector<T> array_of(const nlohmann::json& value, std::string_view key) const {
    if (!value.is_array())
      fail(key, "an array");
    try {
      return value.get<std::vector<T>>();
    } catch (const nlohmann::json::exception&) {
      fail(key, "an array of numbers");
    }
  }

  /// Throws parse_error naming the file and the key path of `key` in this object.
  [[noreturn]] void fail(std::string_view key, std::string_view expected) const {
    fail_at(key_path(key), expected);
  }

private:
  [[noreturn]] void fail_at(const std::string& path, std::string_view expected) const {
    throw parse_error(source_ + ": key '" + path + "': expected " + std::string(expected));
  }
  [[nodiscard]] std::string key_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  static std::string list(std::initializer_list<std::string_view> keys) {
    std::string s;
    for (auto k : keys)
      s += (s.empty() ? "" : ", ") + std::string(k);
    return s;
  }

  const nlohmann::json& j_;
  std::string source_;
  std::string path_;
};

/// Parses a whole file as JSON; syntax errors name the file.
[[nodiscard]] inline nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in)
    throw parse_error(file.string() + ": cannot open the file");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw parse_error(file.string() + ": not valid JSON: " + e.what());
  }
}

/// A material from its JSON object; `source` names the file in messages.
[[nodiscard]] inline material material_from_json(const nlohmann::json& j,
                                                 const std::string& source) {
  const json_object top(j, source, "");
  top.allow_only({"name", "fracture_energy", "damage", "t10", "appearance", "elastic", "density"});
  material m{.name = top.string("name"), .fracture_energy = {}, .damage = {}, .t10 = {}};

  const auto fe = top.object("fracture_energy");
  fe.allow_only({"e_inf", "d0", "phi", "sigma_inf", "d_star", "theta", "truncation"});
  m.fracture_energy = {.e_inf = fe.number("e_inf"),
                       .d0 = fe.number("d0"),
                       .phi = fe.number("phi"),
                       .sigma_inf = fe.number("sigma_inf"),
                       .d_star = fe.optional_number("d_star"),
                       .theta = fe.optional_number("theta"),
                       .truncation = fe.number("truncation", 4.0)};

  const auto damage = top.object("damage");
  damage.allow_only({"gamma"});
  m.damage.gamma = damage.number("gamma");

  const auto t10 = top.object("t10");
  t10.allow_only({"A", "b_prime"});
  m.t10 = {.A = t10.number("A"), .b_prime = t10.number("b_prime")};

  if (top.has("appearance")) {
    const auto app = top.object("appearance");
    app.allow_only({"t2", "t4", "t25", "t50", "t75"});
    for (std::size_t k = 0; k < appearance_params::n.size(); ++k) {
      const auto [z, w] = app.pair("t" + std::to_string(appearance_params::n[k]));
      m.appearance.t_n[k] = {z, w};
    }
  }
  if (top.has("elastic")) {
    const auto el = top.object("elastic");
    el.allow_only({"youngs_modulus", "poisson_ratio"});
    m.elastic = elastic_params{el.number("youngs_modulus"), el.number("poisson_ratio")};
  }
  m.density = top.optional_number("density");
  try {
    m.validate();
  } catch (const invalid_parameter& e) {
    throw invalid_parameter(source + ": " + e.what());
  }
  return m;
}

/// Reads and validates a material file.
[[nodiscard]] inline material read_material(const std::filesystem::path& file) {
  return material_from_json(read_json(file), file.string());
}

} // namespace dembreak::io
