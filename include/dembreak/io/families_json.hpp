// Family tables and fines banks to and from JSON (optional: needs nlohmann/json).
//
// A table is built once per material and written next to it; read back it gives the same
// families, so the same selections from the same random streams.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "../families.hpp"
#include "../mass_balance.hpp"
#include "json.hpp"

namespace dembreak::io {

inline constexpr const char* family_table_format = "dembreak.family_table";
inline constexpr int family_table_version = 2; // 2: "rule" and per-set "weights"; 1 is read too

[[nodiscard]] inline nlohmann::json to_json(const families::family_table& table) {
  const auto& p = table.parameters();
  const auto& g = table.grid();
  nlohmann::json sets = nlohmann::json::array();
  for (const auto& s : table.sets()) {
    const auto& c = s.size_classes();
    nlohmann::json counts = nlohmann::json::array();
    for (std::size_t f = 0; f < s.size(); ++f)
      counts.push_back(std::vector<std::uint32_t>(s.counts(f).begin(), s.counts(f).end()));
    nlohmann::json set{{"t10", s.t10()},   {"relative_sizes", c.size}, {"retained", c.retained},
                       {"fines", c.fines}, {"fine_tail", c.fine_tail}, {"counts", counts}};
    if (s.weighted())
      set["weights"] = s.weights(); // shortest round-trip decimals: read back bit for bit
    sets.push_back(std::move(set));
  }
  return {{"format", family_table_format},
          {"version", family_table_version},
          {"rule", families::rule_name(p.rule)},
          {"ratio", p.ratio},
          {"classes", p.classes},
          {"min_relative_size", p.min_relative_size},
          {"t10_step", g.t10_step},
          {"selection", families::selection_name(g.select)},
          {"sets", sets}};
}

namespace families_json_detail {

using json_detail::shown;

/// A whole number in [lo, hi] under `key`.
inline double whole(const json_object& o, std::string_view key, double lo, double hi) {
  const double v = o.number(key);
  if (!(v >= lo && v <= hi) || v != std::floor(v))
    o.fail(key, "a whole number in [" + std::to_string(std::int64_t(lo)) + ", " +
                    std::to_string(std::int64_t(hi)) + "], got " + shown(v));
  return v;
}

/// Member `key` as an array of finite numbers in [lo, hi], of `size` elements (if given).
inline std::vector<double> numbers(const json_object& o, std::string_view key, double lo, double hi,
                                   std::optional<std::size_t> size = {}) {
  const auto v = o.array<double>(key);
  if (size && v.size() != *size)
    o.fail(key,
           std::to_string(*size) + " numbers (one per class), got " + std::to_string(v.size()));
  for (const double x : v)
    if (!(x >= lo && x <= hi))
      o.fail(key, "numbers in [" + shown(lo) + ", " + shown(hi) + "], got " + shown(x));
  return v;
}

/// A number in [0, 1] under `key`.
inline double fraction(const json_object& o, std::string_view key) {
  const double v = o.number(key);
  if (!(v >= 0.0 && v <= 1.0))
    o.fail(key, "a number in [0, 1], got " + shown(v));
  return v;
}

/// Whether a and b agree to a relative 1e-9 (values written as shortest round-trip decimals
/// read back exactly; the tolerance admits hand-written ones).
inline bool close(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
}

} // namespace families_json_detail

/// A family table from JSON; `source` names the file in messages. Every field is checked
/// against the others: the sets lie on the t10 grid (t10 = step, 2·step, ...), their classes are
/// D_i = ratio^i of the kept classes, each row of counts has one count (< 2³²) per class, and each
/// set has at least one family.
[[nodiscard]] inline families::family_table family_table_from_json(const nlohmann::json& j,
                                                                   const std::string& source) {
  using namespace families_json_detail;
  using json_detail::shown;
  const json_object top(j, source, "");
  top.allow_only({"format", "version", "rule", "ratio", "classes", "min_relative_size", "t10_step",
                  "selection", "sets"});
  if (top.string("format") != family_table_format)
    top.fail("format", std::string("\"") + family_table_format + "\"");
  const double version = top.number("version");
  if (version != 1 && version != family_table_version)
    top.fail("version", "1 or 2");
  families::params p{.ratio = top.number("ratio"),
                     .classes = static_cast<int>(whole(top, "classes", 1, 200)),
                     .min_relative_size = top.number("min_relative_size"),
                     .rule = families::rule::batch}; // version 1 files are batch tables
  if (top.has("rule")) {
    if (version == 1)
      top.fail("rule", "absent in version 1");
    try {
      p.rule = families::rule_named(top.string("rule"));
    } catch (const invalid_parameter&) {
      top.fail("rule", "\"batch\", \"weighted\" or \"capped\"");
    }
  }
  const std::string select = top.string("selection");
  if (select != "nearest" && select != "stochastic")
    top.fail("selection", "nearest or stochastic");
  families::table_params g{.t10_step = top.number("t10_step"),
                           .select = select == "nearest"
                                         ? families::selection::nearest
                                         : families::selection::stochastic_rounding};
  try {
    p.validate();
    g.validate();
  } catch (const invalid_parameter& e) {
    throw invalid_parameter(source + ": " + e.what());
  }
  const auto n = static_cast<std::size_t>(p.kept_classes());
  const auto set_list = top.array<nlohmann::json>("sets");
  if (set_list.empty())
    top.fail("sets", "at least one family set");
  std::vector<families::family_set> sets;
  for (std::size_t k = 0; k < set_list.size(); ++k) {
    const json_object s(set_list[k], source, "sets[" + std::to_string(k) + "]");
    s.allow_only({"t10", "relative_sizes", "retained", "fines", "fine_tail", "counts", "weights"});
    const double t10 = s.number("t10");
    if (!close(t10, double(k + 1) * g.t10_step))
      s.fail("t10", shown(double(k + 1) * g.t10_step) + " (set " + std::to_string(k) +
                        " of the grid t10_step = " + shown(g.t10_step) + "), got " + shown(t10));
    const auto size = numbers(s, "relative_sizes", 0.0, 1.0, n);
    for (std::size_t i = 0; i < n; ++i)
      if (!close(size[i], std::pow(p.ratio, double(i + 1))))
        s.fail("relative_sizes",
               "ratio^i for i = 1.." + std::to_string(n) + " (ratio = " + shown(p.ratio) + ")");
    const bool weighted = families::drawn_by_weight(p.rule);
    if (s.has("weights") != weighted)
      s.fail("weights", weighted ? "present (rule weighted or capped)" : "absent (rule batch)");
    const auto& rows = s.member("counts");
    if (!rows.is_array() || rows.empty())
      s.fail("counts", "a non-empty array of families (rows of counts)");
    std::vector<std::uint32_t> counts;
    counts.reserve(rows.size() * n);
    for (std::size_t f = 0; f < rows.size(); ++f) {
      const std::string row = "row " + std::to_string(f) + ": ";
      const auto& r = rows[f];
      if (!r.is_array() || r.size() != n)
        s.fail("counts", row + "an array of " + std::to_string(n) + " counts (one per class)");
      for (const auto& c : r) {
        if (!c.is_number_unsigned() || c.get<std::uint64_t>() > UINT32_MAX)
          s.fail("counts", row + "whole counts in [0, 4294967295], got " + c.dump());
        counts.push_back(static_cast<std::uint32_t>(c.get<std::uint64_t>()));
      }
    }
    families::classes c(size, numbers(s, "retained", 0.0, 1.0, n), fraction(s, "fines"),
                        numbers(s, "fine_tail", 0.0, 1.0));
    std::vector<double> weights =
        weighted ? numbers(s, "weights", 0.0, std::numeric_limits<double>::max(), rows.size())
                 : std::vector<double>{};
    try {
      sets.emplace_back(t10, std::move(c), std::move(counts), std::move(weights));
    } catch (const invalid_parameter& e) {
      throw invalid_parameter(source + ": sets[" + std::to_string(k) + "]: " + e.what());
    }
  }
  return families::family_table(p, g, std::move(sets));
}

inline void write_family_table(const families::family_table& table,
                               const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out)
    throw parse_error(file.string() + ": cannot write the file");
  out << to_json(table).dump() << "\n";
  out.close();
  if (!out)
    throw parse_error(file.string() + ": writing the file failed (disk full?)");
}

[[nodiscard]] inline families::family_table read_family_table(const std::filesystem::path& file) {
  return family_table_from_json(read_json(file), file.string());
}

/// The fines bank: per material its class edges (m) and masses (kg).
[[nodiscard]] inline nlohmann::json to_json(const mass_balance::bank& bank) {
  nlohmann::json materials = nlohmann::json::array();
  for (std::size_t m = 0; m < bank.materials(); ++m) {
    const auto mass = bank.mass(m);
    materials.push_back(std::vector<double>(mass.begin(), mass.end()));
  }
  std::vector<double> edges;
  for (std::size_t k = 0; k <= std::size_t(bank.parameters().classes); ++k)
    edges.push_back(bank.upper_edge(k));
  return {{"top_size", bank.parameters().top_size},
          {"ratio", bank.ratio()},
          {"upper_edges", edges},
          {"mass", materials}};
}

[[nodiscard]] inline mass_balance::bank bank_from_json(const nlohmann::json& j,
                                                       const std::string& source) {
  const json_object top(j, source, "");
  top.allow_only({"top_size", "ratio", "upper_edges", "mass"});
  const auto edges = top.array<double>("upper_edges");
  if (edges.size() < 2)
    top.fail("upper_edges", "at least two edges");
  const auto mass = top.array<nlohmann::json>("mass");
  mass_balance::bank bank(mass.size(), top.number("ratio"),
                          {.top_size = top.number("top_size"), .classes = int(edges.size()) - 1});
  for (std::size_t m = 0; m < mass.size(); ++m) {
    const auto row = top.array_of<double>(mass[m], "mass");
    if (row.size() != edges.size())
      top.fail("mass", "one value per class (as upper_edges)");
    bank.restore(m, row);
  }
  return bank;
}

} // namespace dembreak::io
