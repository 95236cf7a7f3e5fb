// Materials from JSON files (optional: needs nlohmann/json). Format: README "Material files".
//
// Units are SI (m, J/kg, Pa, kg/m³). Unknown keys, missing keys and values of the wrong type are
// parse_errors naming the file and the key; out-of-range values are invalid_parameter naming the
// parameter (material::validate). Each role's section is read by its model's reader
// (read_params, found from the parameter type), so a new model brings its own section.
#pragma once

#include <nlohmann/json.hpp>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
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

namespace json_detail {

/// The shortest text that reads back as `v` (std::to_chars), for messages.
inline std::string shown(double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return {buf, end};
}

/// The key path ("a.b[2].c") of the value being parsed, kept by nlohmann's parser callback, so
/// that an error the parser throws (a number overflow such as 1e400) can name the key.
class key_tracker {
public:
  bool operator()(int, nlohmann::json::parse_event_t event, const nlohmann::json& parsed) {
    using e = nlohmann::json::parse_event_t;
    switch (event) {
    case e::object_start:
    case e::array_start:
      stack_.push_back({event == e::array_start, 0, ""});
      break;
    case e::key:
      stack_.back().key = parsed.get<std::string>();
      break;
    case e::object_end:
    case e::array_end:
      stack_.pop_back();
      next();
      break;
    case e::value:
      next();
      break;
    }
    return true;
  }

  /// The path of the value now being read ("" at the top level).
  [[nodiscard]] std::string path() const {
    std::string s;
    for (const auto& level : stack_)
      if (level.array) {
        s += '[';
        s += std::to_string(level.index);
        s += ']';
      } else if (!level.key.empty()) {
        if (!s.empty())
          s += '.';
        s += level.key;
      }
    return s;
  }

private:
  struct level {
    bool array;
    std::size_t index;
    std::string key;
  };
  void next() {
    if (!stack_.empty() && stack_.back().array)
      ++stack_.back().index;
  }
  std::vector<level> stack_;
};

/// Parses `input` (a stream or text); every parser error names `source`, and the key if the
/// parser had reached one.
template <class Input>
[[nodiscard]] nlohmann::json parse(Input&& input, const std::string& source) {
  key_tracker keys;
  try {
    return nlohmann::json::parse(std::forward<Input>(input), std::ref(keys));
  } catch (const nlohmann::json::out_of_range& e) { // 406: a number beyond the range of double
    const std::string at = keys.path();
    throw parse_error(source + ": " + (at.empty() ? "" : "key '" + at + "': ") + e.what() +
                      " (numbers must be finite doubles, |x| < 1.8e308)");
  } catch (const nlohmann::json::exception& e) {
    const std::string at = keys.path();
    throw parse_error(source + ": not valid JSON" + (at.empty() ? "" : " (at key '" + at + "')") +
                      ": " + e.what());
  } catch (const std::bad_alloc&) {
    throw parse_error(source + ": out of memory reading the file");
  }
}

} // namespace json_detail

/// Parses a whole file as JSON; errors name the file (and the key where the parser was).
[[nodiscard]] inline nlohmann::json read_json(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw parse_error(file.string() + ": is a directory, expected a JSON file");
  std::ifstream in(file);
  if (!in)
    throw parse_error(file.string() + ": cannot open the file");
  return json_detail::parse(in, file.string());
}

/// Whether a material file may omit the section of a role's parameters P (then P{} is used).
template <class P> inline constexpr bool optional_section = requires {
  requires P::optional_section;
};

/// The parameters P of one role from their section `key` of a material file, by the reader that
/// P's model brings: read_params(section, std::type_identity<P>{}), found by argument-dependent
/// lookup in P's namespace.
template <class P> [[nodiscard]] P read_section(const json_object& top, std::string_view key) {
  if (optional_section<P> && !top.has(key))
    return P{};
  return read_params(top.object(key), std::type_identity<P>{});
}

/// A material of Config's roles from its JSON object; `source` names the file in messages.
template <class Config = default_config>
[[nodiscard]] basic_material<Config> basic_material_from_json(const nlohmann::json& j,
                                                              const std::string& source) {
  using M = basic_material<Config>;
  const json_object top(j, source, "");
  top.allow_only({"name", "fracture_energy", "damage", "t10", "appearance", "elastic", "density"});
  M m{.name = top.string("name"),
      .fracture_energy = read_section<decltype(M::fracture_energy)>(top, "fracture_energy"),
      .damage = read_section<decltype(M::damage)>(top, "damage"),
      .t10 = read_section<decltype(M::t10)>(top, "t10"),
      .appearance = read_section<decltype(M::appearance)>(top, "appearance")};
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

/// A material (default models) from its JSON object; `source` names the file in messages.
[[nodiscard]] inline material material_from_json(const nlohmann::json& j,
                                                 const std::string& source) {
  return basic_material_from_json<default_config>(j, source);
}

/// A material of Config's roles from JSON text; `source` names it in messages.
template <class Config = default_config>
[[nodiscard]] basic_material<Config> material_from_string(std::string_view text,
                                                          const std::string& source = "string") {
  return basic_material_from_json<Config>(json_detail::parse(text, source), source);
}

/// Reads and validates a material file of Config's roles.
template <class Config = default_config>
[[nodiscard]] basic_material<Config> read_material(const std::filesystem::path& file) {
  return basic_material_from_json<Config>(read_json(file), file.string());
}

} // namespace dembreak::io
