// io/options.hpp: every option read from JSON and from strings gives the same settings; bad
// values name the key and the valid values.
#include <dembreak/io/options.hpp>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

using dembreak::io::model_settings;
using nlohmann::json;

namespace {

// Every field the options reach, written out here (not taken from the table), so that two
// settings compare field by field.
std::vector<double> fields(const model_settings& s) {
  const auto& m = s.model;
  return {double(m.seed >> 32),
          double(m.seed & 0xffffffffu),
          m.energy_split.c_n,
          m.energy_split.c_t,
          m.energy_split.e_min,
          m.energy_split.k_steel,
          m.families.ratio,
          double(m.families.classes),
          m.families.min_relative_size,
          double(static_cast<int>(m.families.rule)),
          double(m.families.batch_size),
          m.families.batch_tolerance,
          double(m.families.max_batches),
          m.families.weight_tolerance,
          double(m.families.weight_iterations),
          double(m.families.max_families),
          m.families.min_effective_fraction,
          m.family_table.t10_step,
          m.family_table.t10_max,
          double(m.family_table.families),
          double(static_cast<int>(m.family_table.select)),
          m.bank.top_size,
          double(m.bank.classes),
          double(m.packing.candidates),
          double(m.packing.in_plane),
          m.min_size,
          m.sibling_coefficient,
          m.sibling_energy_breaks ? 1.0 : 0.0,
          m.damage_under_compression ? 1.0 : 0.0,
          double(static_cast<int>(m.compression_trigger)),
          double(static_cast<int>(m.stroke_end)),
          m.stroke_unload_fraction,
          m.log_events ? 1.0 : 0.0,
          double(static_cast<int>(s.mass_balance.choice)),
          s.mass_balance.keep_surplus ? 1.0 : 0.0};
}

struct case_ {
  std::string key;
  std::string text; // as a LAMMPS keyword value or a dembreak-calc flag value
  json value;       // as in a scenario file
  std::function<bool(const model_settings&)> holds; // the field has the value
};

namespace families = dembreak::families;
using policy = dembreak::mass_balance::selectable::policy;

const std::vector<case_>& cases() {
  static const std::vector<case_> list = {
      {"seed", "18446744073709551615", json(std::uint64_t(18446744073709551615u)),
       [](auto& s) { return s.model.seed == 18446744073709551615u; }},
      {"c_n", "0.5", 0.5, [](auto& s) { return s.model.energy_split.c_n == 0.5; }},
      {"c_t", "2", 2, [](auto& s) { return s.model.energy_split.c_t == 2.0; }},
      {"e_min", "1e-6", 1e-6, [](auto& s) { return s.model.energy_split.e_min == 1e-6; }},
      {"k_steel", "2.0e11", 2.0e11, [](auto& s) { return s.model.energy_split.k_steel == 2e11; }},
      {"ratio", "0.8", 0.8, [](auto& s) { return s.model.families.ratio == 0.8; }},
      {"classes", "12", 12, [](auto& s) { return s.model.families.classes == 12; }},
      {"min_relative_size", "0.25", 0.25,
       [](auto& s) { return s.model.families.min_relative_size == 0.25; }},
      {"family_rule", "weighted", "weighted",
       [](auto& s) { return s.model.families.rule == families::rule::weighted; }},
      {"family_batch_size", "7", 7, [](auto& s) { return s.model.families.batch_size == 7; }},
      {"family_batch_tolerance", "0.1", 0.1,
       [](auto& s) { return s.model.families.batch_tolerance == 0.1; }},
      {"family_max_batches", "500", 500,
       [](auto& s) { return s.model.families.max_batches == 500; }},
      {"family_weight_tolerance", "1e-8", 1e-8,
       [](auto& s) { return s.model.families.weight_tolerance == 1e-8; }},
      {"family_weight_iterations", "50", 50,
       [](auto& s) { return s.model.families.weight_iterations == 50; }},
      {"family_max_families", "1000", 1000,
       [](auto& s) { return s.model.families.max_families == 1000u; }},
      {"family_min_effective_fraction", "0.5", 0.5,
       [](auto& s) { return s.model.families.min_effective_fraction == 0.5; }},
      {"t10_step", "0.5", 0.5, [](auto& s) { return s.model.family_table.t10_step == 0.5; }},
      {"t10_max", "40", 40, [](auto& s) { return s.model.family_table.t10_max == 40.0; }},
      {"families_per_t10", "1e3", 1000,
       [](auto& s) { return s.model.family_table.families == 1000u; }},
      {"selection", "stochastic_rounding", "stochastic_rounding",
       [](auto& s) {
         return s.model.family_table.select == families::selection::stochastic_rounding;
       }},
      {"bank_top_size", "0.05", 0.05, [](auto& s) { return s.model.bank.top_size == 0.05; }},
      {"bank_classes", "30", 30, [](auto& s) { return s.model.bank.classes == 30; }},
      {"packing_candidates", "8", 8, [](auto& s) { return s.model.packing.candidates == 8; }},
      {"packing_in_plane", "2", 2, [](auto& s) { return s.model.packing.in_plane == 2; }},
      {"min_size", "0.001", 0.001, [](auto& s) { return s.model.min_size == 0.001; }},
      {"sibling_coefficient", "1", 1.0, [](auto& s) { return s.model.sibling_coefficient == 1.0; }},
      {"compression_trigger", "end_of_loading", "end_of_loading",
       [](auto& s) {
         return s.model.compression_trigger == dembreak::compression::trigger::end_of_loading;
       }},
      {"stroke_end", "contacts", "contacts",
       [](auto& s) { return s.model.stroke_end == dembreak::compression::stroke_end::contacts; }},
      {"stroke_unload_fraction", "0.5", 0.5,
       [](auto& s) { return s.model.stroke_unload_fraction == 0.5; }},
      {"log_events", "no", false, [](auto& s) { return !s.model.log_events; }},
      {"sibling_energy_breaks", "yes", true, [](auto& s) { return s.model.sibling_energy_breaks; }},
      {"damage_under_compression", "yes", true,
       [](auto& s) { return s.model.damage_under_compression; }},
      {"mass_balance", "discard", "discard",
       [](auto& s) { return s.mass_balance.choice == policy::discard; }},
      {"keep_surplus", "yes", true, [](auto& s) { return s.mass_balance.keep_surplus; }},
  };
  return list;
}

model_settings from_string(const std::string& key, const std::string& value) {
  return dembreak::io::options_from_strings({{key, value}});
}

model_settings from_json(const std::string& key, const json& value) {
  return dembreak::io::options_from_json(json{{key, value}}, "case.json", "breakage");
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

} // namespace

TEST_CASE("every option of the table has a case here, and the defaults are model_options'") {
  std::set<std::string> table, tested;
  for (const auto& o : dembreak::io::option_table())
    CHECK(table.insert(std::string(o.name)).second); // no name twice
  for (const auto& c : cases())
    tested.insert(c.key);
  CHECK(table == tested);
  CHECK(fields(dembreak::io::options_from_strings({})) == fields(model_settings{}));
  CHECK(fields(dembreak::io::options_from_json(json::object(), "f", "")) ==
        fields(model_settings{}));
}

TEST_CASE("each key read from JSON and from a string sets its field, and only that field") {
  const auto defaults = fields(model_settings{});
  for (const auto& c : cases()) {
    CAPTURE(c.key);
    // family_batch_size needs family_rule batch (the default rule is capped): both are set.
    const bool batch = c.key == "family_batch_size";
    const auto a =
        batch ? dembreak::io::options_from_strings({{"family_rule", "batch"}, {c.key, c.text}})
              : from_string(c.key, c.text);
    const auto b =
        batch ? dembreak::io::options_from_json(json{{"family_rule", "batch"}, {c.key, c.value}},
                                                "case.json", "breakage")
              : from_json(c.key, c.value);
    CHECK(c.holds(a));
    CHECK(c.holds(b));
    CHECK(fields(a) == fields(b));
    std::size_t changed = 0;
    for (std::size_t k = 0; k < defaults.size(); ++k)
      changed += fields(a)[k] != defaults[k] ? 1 : 0;
    CHECK(changed == (c.key == "seed" || batch ? 2u : 1u)); // the seed is two fields here
  }
}

TEST_CASE("all keys at once, in either front end, give the same settings") {
  std::vector<std::pair<std::string, std::string>> pairs;
  json j = json::object();
  for (const auto& c : cases()) {
    if (c.key == "family_batch_size") // not allowed with family_rule weighted
      continue;
    pairs.emplace_back(c.key, c.text);
    j[c.key] = c.value;
  }
  const auto a = dembreak::io::options_from_strings(pairs);
  const auto b = dembreak::io::options_from_json(j, "case.json", "breakage");
  CHECK(fields(a) == fields(b));
  for (const auto& c : cases())
    if (c.key != "family_batch_size") {
      CAPTURE(c.key);
      CHECK(c.holds(a));
    }
  a.model.validate(); // a consistent set
}

TEST_CASE("the caller's own keys are skipped, a base is kept where no key sets it") {
  model_settings base;
  base.model.seed = 9;
  const auto s = dembreak::io::options_from_json(json{{"enabled", true}, {"min_size", 0.002}},
                                                 "case.json", "breakage", {"enabled"}, base);
  CHECK(s.model.seed == 9);
  CHECK(s.model.min_size == 0.002);
  CHECK(contains(message_of([] { (void)from_json("enabled", true); }), "breakage.enabled"));
}

TEST_CASE("bad numbers name the key, the value and the range") {
  using doctest::Contains;
  struct bad {
    std::string key, text;
    json value;
    std::string range;
  };
  const std::vector<bad> list = {
      {"sibling_coefficient", "0", 0.0, "a number in (0, 1]"},
      {"sibling_coefficient", "1.5", 1.5, "a number in (0, 1]"},
      {"ratio", "1", 1, "a number in (0, 1)"},
      {"min_size", "-1e-3", -1e-3, "a number in [0, inf)"},
      {"c_n", "nan", "nan", "a number in [0, inf)"},
      {"c_n", "inf", "inf", "a number in [0, inf)"},
      {"c_t", "abc", "abc", "a number in [0, inf)"},
      {"c_t", "1x", json::array({1}), "a number in [0, inf)"},
      {"t10_step", "0", 0, "a number in (0, 100]"},
      {"classes", "2.5", 2.5, "a whole number in [1, 200]"},
      {"classes", "0", 0, "a whole number in [1, 200]"},
      {"classes", "1e30", 1e30, "a whole number in [1, 200]"},
      {"families_per_t10", "-1", -1, "a whole number in [1, 10000000]"},
      {"seed", "1e30", 1e30, "a whole number in [0, 18446744073709551615]"},
      {"seed", "-1", -1, "a whole number in [0, 18446744073709551615]"},
      {"seed", "18446744073709551616", 18446744073709551616.0,
       "a whole number in [0, 18446744073709551615]"},
      {"packing_in_plane", "4", 4, "a whole number in [2, 3]"},
      {"family_batch_size", "ten", "ten", "a whole number in [1, 1000]"},
      {"keep_surplus", "maybe", 1, "true or false"},
      {"log_events", "1", "yes", "true or false"},
      {"family_rule", "tilted", "tilted", "one of batch, weighted"},
      {"family_rule", "Batch", 0, "one of batch, weighted"},
      {"compression_trigger", "end", "end", "one of stressing_event, threshold, end_of_loading"},
      {"mass_balance", "finest", "finest", "one of fines_bank, to_finest, discard"},
      {"stroke_end", "unload", "unload", "one of contacts, unloading"},
      {"stroke_unload_fraction", "1", 1, "a number in (0, 1)"},
      {"stroke_unload_fraction", "0", 0, "a number in (0, 1)"},
      {"selection", "round", "round", "one of nearest, stochastic_rounding"},
  };
  for (const auto& b : list) {
    CAPTURE(b.key);
    CAPTURE(b.text);
    const auto s = message_of([&] { (void)from_string(b.key, b.text); });
    CHECK(contains(s, b.key + " = "));
    CHECK(contains(s, b.text));
    CHECK(contains(s, "must be " + b.range));
    const auto j = message_of([&] { (void)from_json(b.key, b.value); });
    CHECK(contains(j, "case.json: breakage." + b.key + " = "));
    CHECK(contains(j, "must be " + b.range));
    CHECK_THROWS_AS((void)from_string(b.key, b.text), dembreak::invalid_parameter);
    CHECK_THROWS_AS((void)from_json(b.key, b.value), dembreak::invalid_parameter);
  }
}

TEST_CASE("whole numbers: exact up to 2^64 - 1 from text, whole doubles accepted") {
  CHECK(from_string("seed", "9007199254740993").model.seed == 9007199254740993u); // 2^53 + 1
  CHECK(from_json("seed", json(std::uint64_t(9007199254740993u))).model.seed == 9007199254740993u);
  CHECK(from_string("classes", "20.0").model.families.classes == 20);
  CHECK(from_json("classes", 20.0).model.families.classes == 20);
}

TEST_CASE("an unknown key lists the valid keys") {
  const auto s = message_of([] { (void)from_string("sibling", "0.2"); });
  CHECK(contains(s, "sibling is not an option"));
  for (const auto& o : dembreak::io::option_table())
    CHECK(contains(s, std::string(o.name)));
  const auto j = message_of([] { (void)from_json("min_relative", 0.1); });
  CHECK(contains(j, "case.json: breakage.min_relative is not an option (valid: seed, c_n"));
  CHECK_THROWS_AS((void)from_string("rule", "batch"), dembreak::parse_error);
  CHECK_THROWS_AS((void)from_json("trigger", "threshold"), dembreak::parse_error);
}

TEST_CASE("checks between keys: min_relative_size <= ratio, no batch size with weighted") {
  const auto a = message_of([] {
    (void)dembreak::io::options_from_strings({{"ratio", "0.5"}, {"min_relative_size", "0.6"}});
  });
  CHECK(contains(a, "min_relative_size = 0.6"));
  CHECK(contains(a, "ratio = 0.5"));
  const auto b = message_of([] {
    (void)dembreak::io::options_from_json(
        json{{"family_rule", "weighted"}, {"family_batch_size", 3}}, "case.json", "breakage");
  });
  CHECK(contains(b, "case.json: breakage.family_batch_size"));
  CHECK(contains(b, "family_rule = weighted"));
  CHECK(dembreak::io::options_from_strings({{"family_rule", "weighted"}}).model.families.rule ==
        families::rule::weighted);
}

TEST_CASE("the family and family-table groups name rows of the table, each once") {
  std::set<std::string_view> seen;
  for (const auto& group :
       {dembreak::io::family_option_names(), dembreak::io::family_table_option_names()})
    for (const auto name : group) {
      CAPTURE(name);
      CHECK(dembreak::io::find_option(name).name == name);
      CHECK(seen.insert(name).second);
    }
  CHECK(seen.size() == 15);
  CHECK(seen.count("family_rule") == 1);
  CHECK(seen.count("families_per_t10") == 1);
}
