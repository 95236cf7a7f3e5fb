// Family tables and fines banks to and from JSON (optional: needs nlohmann/json).
//
// A table is built once per material and written next to it; read back it gives the same
// families, so the same selections from the same random streams.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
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

/// A family table from JSON; `source` names the file in messages.
[[nodiscard]] inline families::family_table family_table_from_json(const nlohmann::json& j,
                                                                   const std::string& source) {
  const json_object top(j, source, "");
  top.allow_only({"format", "version", "rule", "ratio", "classes", "min_relative_size", "t10_step",
                  "selection", "sets"});
  if (top.string("format") != family_table_format)
    top.fail("format", std::string("\"") + family_table_format + "\"");
  const double version = top.number("version");
  if (version != 1 && version != family_table_version)
    top.fail("version", "1 or 2");
  families::params p{.ratio = top.number("ratio"),
                     .classes = static_cast<int>(top.number("classes")),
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
  const auto set_list = top.array<nlohmann::json>("sets");
  std::vector<families::family_set> sets;
  for (std::size_t k = 0; k < set_list.size(); ++k) {
    const json_object s(set_list[k], source, "sets[" + std::to_string(k) + "]");
    s.allow_only({"t10", "relative_sizes", "retained", "fines", "fine_tail", "counts", "weights"});
    const bool weighted = families::drawn_by_weight(p.rule);
    if (s.has("weights") != weighted)
      s.fail("weights", weighted ? "present (rule weighted or capped)" : "absent (rule batch)");
    std::vector<std::uint32_t> counts;
    if (!s.member("counts").is_array())
      s.fail("counts", "an array");
    for (const auto& row : s.member("counts"))
      for (const auto& c : s.array_of<nlohmann::json>(row, "counts")) {
        if (!c.is_number_unsigned())
          s.fail("counts", "non-negative integer counts");
        counts.push_back(c.get<std::uint32_t>());
      }
    families::classes c(s.array<double>("relative_sizes"), s.array<double>("retained"),
                        s.number("fines"), s.array<double>("fine_tail"));
    std::vector<double> weights = weighted ? s.array<double>("weights") : std::vector<double>{};
    if (weighted && weights.size() * c.size.size() != counts.size())
      s.fail("weights", "one weight per family");
    sets.emplace_back(s.number("t10"), std::move(c), std::move(counts), std::move(weights));
  }
  return families::family_table(p, g, std::move(sets));
}

inline void write_family_table(const families::family_table& table,
                               const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out)
    throw parse_error(file.string() + ": cannot write the file");
  out << to_json(table).dump() << "\n";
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
