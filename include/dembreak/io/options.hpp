// The model's options by name (README "Options by name"): one table, read from a JSON object
// (minidem's "breakage" section) or from key/value strings (LAMMPS `fix dembreak` keywords,
// dembreak-calc flags --some-name for some_name). Needs nlohmann/json, as io/json.hpp does.
//
// Each row of option_table() names a field of model_options (or of the mass-balance choice), its
// kind and its valid range; adding an option is one row. Bad values throw invalid_parameter
// "<key> = <value> is invalid: must be <valid values>"; an unknown key throws parse_error listing
// the valid keys.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "../breakage_model.hpp"
#include "../errors.hpp"
#include "../mass_balance.hpp"

namespace dembreak::io {

/// What the options set: the model's options and the run-time mass-balance choice (SPEC §8).
struct model_settings {
  model_options model{};
  mass_balance::selectable mass_balance{};
};

namespace options_detail {

/// The shortest text that reads back as `v` (std::to_chars).
inline std::string shown(double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return {buf, end};
}

} // namespace options_detail

/// One named option: how its value is read and checked, and which field it sets.
struct option {
  enum class kind { real, whole, flag, choice };

  std::string_view name;
  kind type = kind::real;
  std::string_view help; // what the value is, with its unit and SPEC section
  double lo = 0.0, hi = 0.0;
  bool open_lo = false, open_hi = false; // real: (lo, … and …, hi)
  std::vector<std::string_view> names;   // choice: the valid names, in order
  std::function<void(model_settings&, double)> set_real;
  std::function<void(model_settings&, std::uint64_t)> set_whole;
  std::function<void(model_settings&, bool)> set_flag;
  std::function<void(model_settings&, std::size_t)> set_choice; // index into names

  /// The valid values, as messages and help texts print them.
  [[nodiscard]] std::string valid() const {
    using options_detail::shown;
    switch (type) {
    case kind::real:
      return std::string(open_lo ? "a number in (" : "a number in [") + shown(lo) + ", " +
             (std::isinf(hi) ? "inf)" : shown(hi) + (open_hi ? ")" : "]"));
    case kind::whole:
      return "a whole number in [" + std::to_string(static_cast<std::uint64_t>(lo)) + ", " +
             std::to_string(hi >= 0x1p64 ? std::numeric_limits<std::uint64_t>::max()
                                         : static_cast<std::uint64_t>(hi)) +
             "]";
    case kind::flag:
      return "true or false";
    case kind::choice:
      break;
    }
    std::string s = "one of";
    for (std::size_t k = 0; k < names.size(); ++k)
      s += (k == 0 ? " " : ", ") + std::string(names[k]);
    return s;
  }
};

namespace options_detail {

inline constexpr double unbounded = std::numeric_limits<double>::infinity();
inline constexpr double any_uint64 = 0x1p64; // whole: every std::uint64_t

inline option row(std::string_view name, option::kind type, std::string_view help, double lo = 0.0,
                  double hi = 0.0) {
  option o;
  o.name = name;
  o.type = type;
  o.help = help;
  o.lo = lo;
  o.hi = hi;
  return o;
}

template <class Field>
option real(std::string_view name, Field field, double lo, double hi, bool open_lo, bool open_hi,
            std::string_view help) {
  option o = row(name, option::kind::real, help, lo, hi);
  o.open_lo = open_lo;
  o.open_hi = open_hi;
  o.set_real = [field](model_settings& s, double v) { field(s) = v; };
  return o;
}

template <class Field>
option whole(std::string_view name, Field field, double lo, double hi, std::string_view help) {
  option o = row(name, option::kind::whole, help, lo, hi);
  o.set_whole = [field](model_settings& s, std::uint64_t v) {
    using T = std::remove_reference_t<decltype(field(s))>;
    field(s) = static_cast<T>(v);
  };
  return o;
}

template <class Field> option flag(std::string_view name, Field field, std::string_view help) {
  option o = row(name, option::kind::flag, help);
  o.set_flag = [field](model_settings& s, bool v) { field(s) = v; };
  return o;
}

template <class Enum, class Field>
option choice(std::string_view name, Field field,
              const std::vector<std::pair<std::string_view, Enum>>& values, std::string_view help) {
  option o = row(name, option::kind::choice, help);
  std::vector<Enum> by_index;
  for (const auto& [n, e] : values) {
    o.names.push_back(n);
    by_index.push_back(e);
  }
  o.set_choice = [field, by_index](model_settings& s, std::size_t k) { field(s) = by_index[k]; };
  return o;
}

} // namespace options_detail

/// Every option, by name (README "Options by name"). Names are the same in every front end.
[[nodiscard]] inline const std::vector<option>& option_table() {
  using options_detail::any_uint64, options_detail::unbounded;
  using s = model_settings;
  namespace f = families;
  using mb = mass_balance::selectable::policy;
  using options_detail::choice, options_detail::flag, options_detail::real, options_detail::whole;
  static const std::vector<option> table = {
      whole(
          "seed", [](s & x) -> auto& { return x.model.seed; }, 0, any_uint64,
          "seed of every random stream (SPEC §11)"),
      real(
          "c_n", [](s & x) -> auto& { return x.model.energy_split.c_n; }, 0, unbounded, false, true,
          "weight of the normal dissipated energy (SPEC §3)"),
      real(
          "c_t", [](s & x) -> auto& { return x.model.energy_split.c_t; }, 0, unbounded, false, true,
          "weight of the tangential dissipated energy (SPEC §3)"),
      real(
          "e_min", [](s & x) -> auto& { return x.model.energy_split.e_min; }, 0, unbounded, false,
          true, "J, contact ends dissipating less are ignored (SPEC §3)"),
      real(
          "k_steel", [](s & x) -> auto& { return x.model.energy_split.k_steel; }, 0, unbounded,
          true, true, "Pa, stiffness Y/(1 - nu^2) of the reference steel (SPEC §3)"),
      real(
          "ratio", [](s & x) -> auto& { return x.model.families.ratio; }, 0, 1, true, true,
          "size ratio r of the classes D_i = r^i (SPEC §7)"),
      whole(
          "classes", [](s & x) -> auto& { return x.model.families.classes; }, 1, 200,
          "number of size classes n_c (SPEC §7)"),
      real(
          "min_relative_size", [](s & x) -> auto& { return x.model.families.min_relative_size; }, 0,
          1, false, true, "classes below this fraction of the parent size are fines (SPEC §8)"),
      choice<f::rule>(
          "family_rule", [](s & x) -> auto& { return x.model.families.rule; },
          {{"batch", f::rule::batch}, {"weighted", f::rule::weighted}, {"capped", f::rule::capped}},
          "batch (SPEC §7), weighted (single families, weights that keep the class means) or "
          "capped (weighted, no family heavier than its parent)"),
      whole(
          "family_batch_size", [](s & x) -> auto& { return x.model.families.batch_size; }, 1, 1000,
          "families per accepted batch (family_rule batch; SPEC §7)"),
      real(
          "family_batch_tolerance", [](s & x) -> auto& { return x.model.families.batch_tolerance; },
          0, 1, true, false,
          "a batch (weighted: a family) is kept within +-this of its mass (SPEC §7)"),
      whole(
          "family_max_batches", [](s & x) -> auto& { return x.model.families.max_batches; }, 1, 1e9,
          "rejected batches per t10 before an error (SPEC §7)"),
      real(
          "family_weight_tolerance",
          [](s & x) -> auto& { return x.model.families.weight_tolerance; }, 0, 1, true, true,
          "family_rule weighted: relative tolerance of the class means"),
      whole(
          "family_weight_iterations",
          [](s & x) -> auto& { return x.model.families.weight_iterations; }, 1, 1e6,
          "family_rule weighted: Newton iterations per solve"),
      whole(
          "family_max_families", [](s & x) -> auto& { return x.model.families.max_families; }, 1,
          1e9, "family_rule weighted: most families a set grows to"),
      real(
          "family_min_effective_fraction",
          [](s & x) -> auto& { return x.model.families.min_effective_fraction; }, 0, 1, false,
          false, "family_rule weighted: least effective fraction of the families asked for"),
      real(
          "t10_step", [](s & x) -> auto& { return x.model.family_table.t10_step; }, 0, 100, true,
          false, "%, t10 grid spacing of the family tables (SPEC §7)"),
      real(
          "t10_max", [](s & x) -> auto& { return x.model.family_table.t10_max; }, 0, 100, false,
          false, "%, largest t10 of the grid (0: the material's A, rounded down)"),
      whole(
          "families_per_t10", [](s & x) -> auto& { return x.model.family_table.families; }, 1, 1e7,
          "families per t10 grid value (SPEC §7)"),
      choice<f::selection>(
          "selection", [](s & x) -> auto& { return x.model.family_table.select; },
          {{"nearest", f::selection::nearest},
           {"stochastic_rounding", f::selection::stochastic_rounding}},
          "family set of a t10 between grid values: the nearest, or one of the two at random"),
      real(
          "bank_top_size", [](s & x) -> auto& { return x.model.bank.top_size; }, 0, unbounded, true,
          true, "m, upper edge of the fines bank's class 0 (SPEC §8)"),
      whole(
          "bank_classes", [](s & x) -> auto& { return x.model.bank.classes; }, 1, 100000,
          "size classes of the fines bank above the pan (SPEC §8)"),
      whole(
          "packing_candidates", [](s & x) -> auto& { return x.model.packing.candidates; }, 1, 1000,
          "candidate positions tried per further fragment (SPEC §9)"),
      whole(
          "packing_in_plane", [](s & x) -> auto& { return x.model.packing.in_plane; }, 2, 3,
          "largest fragments placed in the plane normal to the contact (SPEC §9)"),
      real(
          "min_size", [](s & x) -> auto& { return x.model.min_size; }, 0, unbounded, false, true,
          "m, absolute minimum fragment size (SPEC §8)"),
      real(
          "sibling_coefficient", [](s & x) -> auto& { return x.model.sibling_coefficient; }, 0, 1,
          true, false, "sibling repulsion factor (SPEC §9)"),
      flag(
          "damage_under_compression",
          [](s & x) -> auto& { return x.model.damage_under_compression; },
          "a contact's end damages a particle that stays under compression (SPEC §10)"),
      flag(
          "sibling_energy_breaks", [](s & x) -> auto& { return x.model.sibling_energy_breaks; },
          "a sibling overlap's release breaks, damages and compresses (SPEC §9)"),
      choice<compression::trigger>(
          "compression_trigger", [](s & x) -> auto& { return x.model.compression_trigger; },
          {{"stressing_event", compression::trigger::stressing_event},
           {"threshold", compression::trigger::threshold},
           {"end_of_loading", compression::trigger::end_of_loading}},
          "at Ef·m_p with the stressing event's energy, at Ef·m_p with E_comp (SPEC §10), or when "
          "the loading stroke is over (compression.hpp)"),
      choice<compression::stroke_end>(
          "stroke_end", [](s & x) -> auto& { return x.model.stroke_end; },
          {{"contacts", compression::stroke_end::contacts},
           {"unloading", compression::stroke_end::unloading}},
          "a loading stroke ends at <= 1 contact, or also when its net strain energy falls below "
          "stroke_unload_fraction of its peak, damaging an unbroken particle (SPEC §10)"),
      real(
          "stroke_unload_fraction", [](s & x) -> auto& { return x.model.stroke_unload_fraction; },
          0, 1, true, true,
          "stroke_end unloading: the stroke is over below this fraction of its peak U"),
      flag(
          "log_events", [](s & x) -> auto& { return x.model.log_events; },
          "keep the event log of breakages and damage"),
      choice<mb>(
          "mass_balance", [](s & x) -> auto& { return x.mass_balance.choice; },
          {{"fines_bank", mb::fines_bank}, {"to_finest", mb::to_finest}, {"discard", mb::discard}},
          "what becomes of the mass below the minimum size (SPEC §8)"),
      flag(
          "keep_surplus", [](s & x) -> auto& { return x.mass_balance.keep_surplus; },
          "a family heavier than its parent is kept (SPEC §8)"),
  };
  return table;
}

/// The options of the family rule (model_options::families, SPEC §7), in table order.
[[nodiscard]] inline const std::vector<std::string_view>& family_option_names() {
  static const std::vector<std::string_view> names = {"ratio",
                                                      "classes",
                                                      "min_relative_size",
                                                      "family_rule",
                                                      "family_batch_size",
                                                      "family_batch_tolerance",
                                                      "family_max_batches",
                                                      "family_weight_tolerance",
                                                      "family_weight_iterations",
                                                      "family_max_families",
                                                      "family_min_effective_fraction"};
  return names;
}

/// The options of the family table's t10 grid (model_options::family_table, SPEC §7).
[[nodiscard]] inline const std::vector<std::string_view>& family_table_option_names() {
  static const std::vector<std::string_view> names = {"t10_step", "t10_max", "families_per_t10",
                                                      "selection"};
  return names;
}

/// The row named `key`; parse_error listing the valid keys otherwise.
[[nodiscard]] inline const option& find_option(std::string_view key) {
  for (const auto& o : option_table())
    if (o.name == key)
      return o;
  std::string valid;
  for (const auto& o : option_table())
    valid += (valid.empty() ? "" : ", ") + std::string(o.name);
  throw parse_error(std::string(key) + " is not an option (valid: " + valid + ")");
}

namespace options_detail {

[[noreturn]] inline void bad_value(const option& o, std::string_view shown) {
  throw invalid_parameter(std::string(o.name) + " = " + std::string(shown) +
                          " is invalid: must be " + o.valid());
}

/// 'text', as messages show a word.
inline std::string quoted(std::string_view text) {
  std::string s(1, '\'');
  s.append(text);
  s.push_back('\'');
  return s;
}

inline void set_real(const option& o, model_settings& s, double v, std::string_view text) {
  const bool ok =
      std::isfinite(v) && (o.open_lo ? v > o.lo : v >= o.lo) && (o.open_hi ? v < o.hi : v <= o.hi);
  if (!ok)
    bad_value(o, text);
  o.set_real(s, v);
}

inline void set_whole(const option& o, model_settings& s, double v, std::string_view text) {
  if (!std::isfinite(v) || v != std::floor(v) || v < o.lo || v > o.hi || v >= 0x1p64)
    bad_value(o, text);
  o.set_whole(s, static_cast<std::uint64_t>(v));
}

inline void set_whole(const option& o, model_settings& s, std::uint64_t v, std::string_view text) {
  if (double(v) < o.lo || double(v) > o.hi)
    bad_value(o, text);
  o.set_whole(s, v);
}

inline void set_choice(const option& o, model_settings& s, std::string_view name) {
  for (std::size_t k = 0; k < o.names.size(); ++k)
    if (o.names[k] == name) {
      o.set_choice(s, k);
      return;
    }
  bad_value(o, quoted(name));
}

/// The whole of `text` as a T (std::from_chars), or nothing.
template <class T> std::optional<T> parse_all(std::string_view text) {
  T v{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size())
    return std::nullopt;
  return v;
}

} // namespace options_detail

/// A seed from its text: the whole of it a whole number in [0, 2⁶⁴ − 1] (no sign, no rounding,
/// no clamping); invalid_parameter naming `name` otherwise.
[[nodiscard]] inline std::uint64_t parse_seed(std::string_view text, std::string_view name) {
  if (const auto v = options_detail::parse_all<std::uint64_t>(text))
    return *v;
  throw invalid_parameter(std::string(name) + " = " + std::string(text) +
                          " is invalid: must be a whole number in [0, 18446744073709551615]");
}

/// Sets option `key` from its text: a number, a whole number, true/false (also yes/no, on/off)
/// or a name, as the option's kind says.
inline void set_option(model_settings& s, std::string_view key, std::string_view value) {
  using namespace options_detail;
  const option& o = find_option(key);
  switch (o.type) {
  case option::kind::real:
    if (const auto v = parse_all<double>(value))
      return set_real(o, s, *v, value);
    bad_value(o, quoted(value));
  case option::kind::whole:
    if (const auto v = parse_all<std::uint64_t>(value))
      return set_whole(o, s, *v, value);
    if (const auto v = parse_all<double>(value))
      return set_whole(o, s, *v, value);
    bad_value(o, quoted(value));
  case option::kind::flag:
    if (value == "true" || value == "yes" || value == "on")
      return o.set_flag(s, true);
    if (value == "false" || value == "no" || value == "off")
      return o.set_flag(s, false);
    bad_value(o, quoted(value));
  case option::kind::choice:
    return set_choice(o, s, value);
  }
}

/// Sets option `key` from a JSON value: a number, a boolean or a string, as the option's kind says.
inline void set_option(model_settings& s, std::string_view key, const nlohmann::json& value) {
  using namespace options_detail;
  const option& o = find_option(key);
  const std::string text = value.dump();
  switch (o.type) {
  case option::kind::real:
    if (!value.is_number())
      bad_value(o, text);
    return set_real(o, s, value.get<double>(), text);
  case option::kind::whole:
    if (value.is_number_unsigned() || (value.is_number_integer() && value.get<std::int64_t>() >= 0))
      return set_whole(o, s, value.get<std::uint64_t>(), text);
    if (!value.is_number() || value.is_number_integer()) // a negative integer
      bad_value(o, text);
    return set_whole(o, s, value.get<double>(), text);
  case option::kind::flag:
    if (!value.is_boolean())
      bad_value(o, text);
    return o.set_flag(s, value.get<bool>());
  case option::kind::choice:
    if (!value.is_string())
      bad_value(o, text);
    return set_choice(o, s, value.get<std::string>());
  }
}

/// The checks between options, given which keys were set: min_relative_size ≤ ratio, fragment
/// counts of the smallest kept class within 32 bits, and family_batch_size only with family_rule
/// batch (not the default, capped).
inline void check_options(const model_settings& s, const std::vector<std::string>& given) {
  using options_detail::shown;
  const auto& f = s.model.families;
  if (f.min_relative_size > f.ratio)
    throw invalid_parameter("min_relative_size = " + shown(f.min_relative_size) +
                            " is invalid: must be <= ratio = " + shown(f.ratio) +
                            " (at least the largest class must be kept)");
  // The binomial trial count of a class, max(10, ⌈2μ_i⌉) with μ_i ≤ 1/D_i³ (SPEC §7), must fit
  // in 32 bits: the smallest kept class D_n = ratio^n must not be too small.
  const double smallest = std::pow(f.ratio, f.kept_classes());
  if (2.0 / (smallest * smallest * smallest) > double(UINT32_MAX))
    throw invalid_parameter(
        "classes = " + std::to_string(f.classes) + " is invalid with ratio = " + shown(f.ratio) +
        " and min_relative_size = " + shown(f.min_relative_size) +
        ": the smallest kept class D = " + shown(smallest) +
        " of the parent size could hold 1/D³ > 2³¹ fragments, beyond the 32-bit fragment counts; "
        "use fewer classes or min_relative_size >= " +
        shown(std::cbrt(2.0 / double(UINT32_MAX))));
  const bool batch_size_given =
      std::find(given.begin(), given.end(), "family_batch_size") != given.end();
  if (f.rule != families::rule::batch && batch_size_given)
    throw invalid_parameter("family_batch_size is invalid with family_rule = " +
                            std::string(families::rule_name(f.rule)) +
                            ": must be absent (single families; it is for family_rule batch)");
}

/// Settings from key/value pairs (LAMMPS keywords, dembreak-calc flags), applied in order over
/// `base`, then checked together (check_options).
[[nodiscard]] inline model_settings
options_from_strings(const std::vector<std::pair<std::string, std::string>>& pairs,
                     model_settings base = {}) {
  std::vector<std::string> given;
  for (const auto& [key, value] : pairs) {
    set_option(base, key, std::string_view(value));
    given.push_back(key);
  }
  check_options(base, given);
  return base;
}

/// Settings from the members of JSON object `j` over `base`, but for the caller's own keys
/// `own`. Messages start with "<source>: <path>." (the file and the object's key path, e.g.
/// "case.json: breakage.family_rule = ...").
[[nodiscard]] inline model_settings
options_from_json(const nlohmann::json& j, const std::string& source, const std::string& path,
                  std::initializer_list<std::string_view> own = {}, model_settings base = {}) {
  const std::string where = source + ": " + (path.empty() ? "" : path + ".");
  const auto located = [&where](const std::exception& e) { return where + e.what(); };
  if (!j.is_object())
    throw parse_error(source + ": key '" + path + "': expected an object");
  std::vector<std::string> given;
  try {
    for (const auto& item : j.items()) {
      if (std::find(own.begin(), own.end(), item.key()) != own.end() || item.value().is_null())
        continue;
      set_option(base, item.key(), item.value());
      given.push_back(item.key());
    }
    check_options(base, given);
  } catch (const invalid_parameter& e) {
    throw invalid_parameter(located(e));
  } catch (const parse_error& e) {
    throw parse_error(located(e));
  }
  return base;
}

} // namespace dembreak::io
