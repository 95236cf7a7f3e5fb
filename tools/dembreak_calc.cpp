// dembreak-calc: the model's functions on the command line, one JSON object out (README).
//
// Exit status 0 with JSON on stdout; on bad input a message on stderr, nothing on stdout, and 2.
#include <dembreak/dembreak.hpp>
#include <dembreak/io/families_json.hpp>
#include <dembreak/io/json.hpp>
#include <dembreak/io/options.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

using namespace dembreak;
using nlohmann::json;

namespace {

// A subcommand and what it computes: one JSON object, printed only when nothing threw.
struct subcommand {
  CLI::App* app;
  std::function<json()> run;
};

material load(const std::string& file) {
  return io::read_material(file);
}

const elastic_params& elastic_of(const material& m) {
  if (!m.elastic)
    throw parse_error("material '" + m.name + "': this command needs the 'elastic' block");
  return *m.elastic;
}

void add_material(CLI::App* sub, std::string& file) {
  sub->add_option("--material", file, "material file (JSON)")->required();
}

// --seed: a whole number in [0, 2^64 - 1], all of it (no sign, no clamping).
void add_seed(CLI::App* sub, std::uint64_t& seed) {
  sub->add_option_function<std::string>(
         "--seed",
         [&seed](const std::string& text) {
           try {
             seed = io::parse_seed(text, "--seed");
           } catch (const invalid_parameter& e) {
             throw CLI::ValidationError(e.what());
           }
         },
         "seed (0 to 2^64 - 1)")
      ->required()
      ->type_name("UINT64");
}

// Throws naming the first number of `j` that is not finite (JSON would print it as null).
void require_finite(const json& j, const std::string& path = "") {
  if (j.is_number_float() && !std::isfinite(j.get<double>()))
    throw std::domain_error("the result '" + path + "' is " + std::to_string(j.get<double>()) +
                            ", not a finite number: the inputs are outside its domain");
  if (j.is_object())
    for (const auto& item : j.items())
      require_finite(item.value(), path.empty() ? item.key() : path + "." + item.key());
  if (j.is_array())
    for (std::size_t k = 0; k < j.size(); ++k)
      require_finite(j[k], path + "[" + std::to_string(k) + "]");
}

// The options of io/options.hpp a subcommand takes, as flags --some-name for some_name; their
// values are read together (io::options_from_strings) when the subcommand runs.
using given_options = std::vector<std::pair<std::string, std::string>>;

void add_model_options(CLI::App* sub, given_options& given,
                       const std::vector<std::string_view>& names) {
  for (const auto name : names) {
    const auto& row = io::find_option(name);
    std::string flag = "--" + std::string(name);
    std::replace(flag.begin(), flag.end(), '_', '-');
    sub->add_option_function<std::string>(
           flag, [&given, name](const std::string& v) { given.emplace_back(name, v); },
           std::string(row.help) + "; " + row.valid())
        ->type_name(row.type == io::option::kind::choice ? "NAME" : "VALUE");
  }
}

bool given_option(const given_options& given, std::string_view name) {
  return std::any_of(given.begin(), given.end(), [name](const auto& g) { return g.first == name; });
}

void positive_size(CLI::App* sub, double& d) {
  sub->add_option("--size", d, "particle diameter (m)")->required()->check(CLI::PositiveNumber);
}

struct options {
  std::string material, other;
  double size = 0, e_spec = 0, p = 0, gamma = 0, ratio = 0, t10 = 0;
  double e_norm = 0, e_tang = 0;
  bool has_e_spec = false, has_p = false, steel = false;
  std::vector<double> relative_sizes;
  std::string policy = "thesis";
  std::size_t count = 0;
  std::uint64_t seed = 0;
  given_options model; // io/options.hpp options given as flags
  std::string in, out;
  std::size_t draws = 0;
};

json family_json(const families::family_set& s, std::size_t f) {
  json j{{"counts", std::vector<std::uint32_t>(s.counts(f).begin(), s.counts(f).end())},
         {"mass_loss", s.mass_loss(f)}};
  if (s.weighted())
    j["weight"] = s.weight(f);
  return j;
}

subcommand fracture_energy_command(CLI::App& app, options& o) {
  auto* sub = app.add_subcommand("fracture-energy", "E50, sigma, e_max; cdf at E; quantile at P");
  add_material(sub, o.material);
  positive_size(sub, o.size);
  auto* e = sub->add_option("--specific-energy", o.e_spec, "E (J/kg) for cdf")
                ->check(CLI::PositiveNumber);
  auto* p = sub->add_option("--probability", o.p, "P in (0, 1) for quantile");
  return {sub, [&o, e, p] {
            const fracture_energy::lognormal model(load(o.material).fracture_energy);
            const auto at = model.at(o.size);
            json out{{"e50", at.e50}, {"sigma", at.sigma}, {"e_max", at.e_max}};
            if (e->count() > 0) {
              out["specific_energy"] = o.e_spec;
              out["cdf"] = at.cdf(o.e_spec);
            }
            if (p->count() > 0) {
              out["probability"] = o.p;
              out["quantile"] = model.quantile(o.p, o.size);
            }
            return out;
          }};
}

subcommand sample_command(CLI::App& app, options& o) {
  auto* sub = app.add_subcommand("sample", "N truncated-lognormal Ef (J/kg); sample i uses the "
                                           "random stream (seed, uid = i, counter = 0)");
  add_material(sub, o.material);
  positive_size(sub, o.size);
  sub->add_option("--count", o.count, "number of samples")
      ->required()
      ->check(CLI::Range(0, 100000000));
  add_seed(sub, o.seed);
  return {sub, [&o] {
            const auto at = fracture_energy::lognormal(load(o.material).fracture_energy).at(o.size);
            std::vector<double> samples(o.count);
            for (std::size_t i = 0; i < o.count; ++i)
              samples[i] = at.sample(random::stream(o.seed, i, 0).uniform());
            return json{{"samples", samples}};
          }};
}

subcommand damage_command(CLI::App& app, options& o) {
  auto* sub = app.add_subcommand("damage", "damage D of eq. III.5 for x = E_ef/(Ef m_p)");
  sub->add_option("--gamma", o.gamma, "damage exponent gamma")->required();
  sub->add_option("--ratio", o.ratio, "x = E_ef/(Ef m_p) > 0")
      ->required()
      ->check(CLI::PositiveNumber);
  return {sub, [&o] {
            const damage::tavares model({.gamma = o.gamma});
            if (o.ratio >= 1.0)
              return json{{"broken", true}};
            return json{{"broken", false}, {"damage", model.solve(o.ratio)}};
          }};
}

subcommand t10_command(CLI::App& app, options& o) {
  auto* sub = app.add_subcommand("t10", "E50b (J/kg) and t10 (%) of eqs. III.6-III.7");
  add_material(sub, o.material);
  positive_size(sub, o.size);
  sub->add_option("--specific-energy", o.e_spec, "E_ef/m_p (J/kg)")
      ->required()
      ->check(CLI::PositiveNumber);
  return {sub, [&o] {
            const material m = load(o.material);
            const auto at = fracture_energy::lognormal(m.fracture_energy).at(o.size);
            return json{{"e50b", t10::e50b(o.e_spec, at)},
                        {"t10", t10::tavares(m.t10).t10(o.e_spec, at)}};
          }};
}

subcommand appearance_command(CLI::App& app, options& o) {
  auto* sub = app.add_subcommand("appearance", "t2..t75 (%) and P(x) (%) for a t10 (%)");
  add_material(sub, o.material);
  sub->add_option("--t10", o.t10, "t10 (%)")->required();
  sub->add_option("--relative-sizes", o.relative_sizes, "x1,x2,...: fragment/parent size")
      ->delimiter(',');
  return {sub, [&o] {
            const appearance::incomplete_beta model(load(o.material).appearance);
            const auto t = model.t_n(o.t10);
            json out{{"t2", t.t_n[0]},  {"t4", t.t_n[1]},  {"t10", t.t10},
                     {"t25", t.t_n[2]}, {"t50", t.t_n[3]}, {"t75", t.t_n[4]}};
            const appearance::passing_curve passing(t);
            std::vector<double> p;
            for (double x : o.relative_sizes)
              p.push_back(passing(x));
            out["passing"] = p;
            return out;
          }};
}

subcommand energy_split_command(CLI::App& app, options& o) {
  auto* sub = app.add_subcommand("energy-split", "factor e and E_ef (J) of eqs. III.1-III.4");
  add_material(sub, o.material);
  auto* other = sub->add_option("--other", o.other, "material file of the other body");
  auto* steel = sub->add_flag("--steel", o.steel, "the other body is steel");
  other->excludes(steel);
  sub->add_option("--e-norm", o.e_norm, "normal dissipated energy (J)")
      ->required()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--e-tang", o.e_tang, "tangential dissipated energy (J)")
      ->required()
      ->check(CLI::NonNegativeNumber);
  add_model_options(sub, o.model, {"c_n", "c_t", "k_steel"});
  sub->add_option("--policy", o.policy, "thesis (III.1 + III.3) or stiffness (III.3 always)")
      ->check(CLI::IsMember({"thesis", "stiffness"}))
      ->capture_default_str();
  return {sub, [&o] {
            if (o.other.empty() == !o.steel)
              throw parse_error("energy-split: give exactly one of --other F2 or --steel");
            const material m = load(o.material);
            const energy_split::params p = io::options_from_strings(o.model).model.energy_split;
            energy_split::other_body body{.stiffness = p.k_steel, .same_material = false};
            if (!o.steel) {
              const material other = load(o.other);
              body = {.stiffness = elastic_of(other).stiffness(),
                      .same_material = other.name == m.name};
            }
            const double k_p = elastic_of(m).stiffness();
            const double factor = o.policy == "thesis"
                                      ? energy_split::thesis(p).factor(k_p, body)
                                      : energy_split::stiffness(p).factor(k_p, body);
            return json{{"factor", factor},
                        {"e_ef", energy_split::thesis(p).e_ef(factor, o.e_norm, o.e_tang)}};
          }};
}

subcommand families_command(CLI::App& app, options& o) {
  auto* sub = app.add_subcommand("families", "N fragment families for one t10 (SPEC §7); drawn "
                                             "from the random stream (seed, uid = 0, counter = 0)");
  add_material(sub, o.material);
  sub->add_option("--t10", o.t10, "t10 (%)")->required();
  sub->add_option("--count", o.count, "number of families")
      ->required()
      ->check(CLI::Range(1, 10000000));
  add_seed(sub, o.seed);
  add_model_options(sub, o.model, io::family_option_names());
  return {sub, [&o] {
            const auto family = io::options_from_strings(o.model).model.families;
            const appearance::incomplete_beta model(load(o.material).appearance);
            random::stream rng(o.seed, 0, 0);
            const auto s = families::generate(o.t10, model.passing(o.t10), family, o.count, rng);
            json list = json::array();
            for (std::size_t f = 0; f < s.size(); ++f)
              list.push_back(family_json(s, f));
            return json{{"relative_sizes", s.size_classes().size},
                        {"retained", s.size_classes().retained},
                        {"fines", s.size_classes().fines},
                        {"families", list}};
          }};
}

subcommand family_table_command(CLI::App& app, options& o) {
  auto* sub = app.add_subcommand(
      "family-table", "build a family table (--material --seed --out) or draw from one (--in "
                      "--t10 --draw --seed; draw k uses the stream (seed, uid = k, counter = 0))");
  auto* material_file = sub->add_option("--material", o.material, "material file (JSON)");
  auto* out = sub->add_option("--out", o.out, "table file to write");
  auto* in = sub->add_option("--in", o.in, "table file to read");
  add_seed(sub, o.seed);
  add_model_options(sub, o.model, io::family_option_names());
  add_model_options(sub, o.model, io::family_table_option_names());
  auto* t10 = sub->add_option("--t10", o.t10, "t10 (%) to draw families for")
                  ->check(CLI::Range(0.0, 100.0).description("in (0, 100]"));
  auto* draw = sub->add_option("--draw", o.draws, "number of families to draw")
                   ->check(CLI::Range(1, 10000000));
  material_file->needs(out);
  out->needs(material_file);
  in->excludes(material_file)->needs(t10)->needs(draw);
  return {sub, [&o] {
            if (o.in.empty() == o.out.empty())
              throw parse_error("family-table: give --material F --out FILE, or --in FILE");
            const auto settings = io::options_from_strings(o.model).model;
            if (!o.out.empty()) {
              const material m = load(o.material);
              const families::family_table table(appearance::incomplete_beta(m.appearance), m.t10.A,
                                                 settings.families, settings.family_table, o.seed);
              io::write_family_table(table, o.out);
              return json{{"out", o.out}, {"sets", table.sets().size()}};
            }
            if (!(o.t10 > 0.0))
              throw invalid_parameter("--t10 must be in (0, 100] (%)");
            const auto stored = io::read_family_table(o.in);
            auto grid = stored.grid(); // the file's grid and selection, unless --selection
            if (given_option(o.model, "selection"))
              grid.select = settings.family_table.select;
            const families::family_table table(stored.parameters(), grid, stored.sets());
            json list = json::array();
            for (std::size_t k = 0; k < o.draws; ++k) {
              random::stream rng(o.seed, k, 0);
              const auto c = table.select(o.t10, rng);
              json f = family_json(*c.set, c.family);
              f["t10"] = c.set->t10();
              f["family"] = c.family;
              list.push_back(f);
            }
            return json{{"families", list}};
          }};
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app("dembreak-calc: the UFRJ/Tavares breakage model, one function at a time");
  app.require_subcommand(1);
  options o;
  const subcommand commands[] = {fracture_energy_command(app, o), sample_command(app, o),
                                 damage_command(app, o),          t10_command(app, o),
                                 appearance_command(app, o),      energy_split_command(app, o),
                                 families_command(app, o),        family_table_command(app, o)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "dembreak-calc: " << e.what() << "\n";
    return 2;
  }
  try {
    for (const auto& c : commands)
      if (c.app->parsed()) {
        const json result = c.run();
        require_finite(result);
        std::cout << result.dump() << "\n" << std::flush;
        if (!std::cout)
          throw std::runtime_error("writing the result to stdout failed");
      }
  } catch (const std::exception& e) {
    std::cerr << "dembreak-calc: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
