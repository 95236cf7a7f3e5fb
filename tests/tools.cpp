// Black-box tests of the dembreak-calc command line (tools/dembreak_calc.cpp).
//
// The tool is run as a separate process (popen; stderr to a file), its stdout parsed as JSON and
// compared with the independent reference values of tests/reference/ (mpmath from SPEC formulas)
// or with analytic facts. The contract: one JSON object on one line and exit status 0 on success;
// on bad input exit status 2, nothing on stdout and a message on stderr that names the problem.
#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "reference/core_values.hpp"
#include "reference/families_values.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int copper = 2; // index of the copper ore (Table IV.5) in reference::materials

const std::string calc_path = DEMBREAK_CALC;
const std::string copper_file =
    std::string(DEMBREAK_SOURCE_DIR) + "/examples/materials/copper_ore.json";

/// A scratch directory for this process (mkdtemp), removed at exit.
const fs::path& scratch() {
  struct dir {
    fs::path path;
    dir() {
      std::string pattern = (fs::temp_directory_path() / "dembreak-tools-XXXXXX").string();
      if (mkdtemp(pattern.data()) == nullptr)
        throw std::runtime_error("mkdtemp failed for " + pattern);
      path = pattern;
    }
    ~dir() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const dir d;
  return d.path;
}

/// A number as text that parses back to exactly the same double.
std::string num(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

/// `s` in single quotes for /bin/sh (a ' inside becomes '\'').
std::string quote(const std::string& s) {
  std::string q(1, '\'');
  for (char c : s)
    if (c == '\'')
      q.append("'\\''");
    else
      q.push_back(c);
  q.push_back('\'');
  return q;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct result {
  int status; // exit status, or -1 if the process did not exit normally
  std::string out;
  std::string err;
  std::string command;
};

/// Runs dembreak-calc with `args` (each shell-quoted).
result calc(const std::vector<std::string>& args) {
  const fs::path err_file = scratch() / "stderr.txt";
  std::string command = quote(calc_path);
  for (const auto& a : args)
    command.append(" ").append(quote(a));
  command.append(" 2>").append(quote(err_file.string()));
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string out;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
    out.append(buffer, n);
  const int raw = pclose(pipe);
  const int status = raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return {status, out, read_text(err_file), command};
}

/// The JSON object of a successful run: exit 0, nothing on stderr, one object on one line.
json ok(const result& r) {
  INFO("command: " << r.command);
  INFO("stderr: " << r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  REQUIRE(!r.out.empty());
  CHECK(r.out.back() == '\n');
  CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 1);
  const json j = json::parse(r.out);
  REQUIRE(j.is_object());
  return j;
}

/// A rejected run: exit 2, nothing on stdout, a message on stderr naming every one of `names`.
void rejected(const result& r, std::initializer_list<std::string> names) {
  INFO("command: " << r.command);
  INFO("stdout: " << r.out);
  INFO("stderr: " << r.err);
  CHECK(r.status == 2);
  CHECK(r.out.empty());
  CHECK(r.err.rfind("dembreak-calc: ", 0) == 0);
  for (const auto& name : names)
    CHECK_MESSAGE(r.err.find(name) != std::string::npos, "stderr does not name " << name);
}

std::set<std::string> keys(const json& j) {
  std::set<std::string> k;
  for (const auto& item : j.items())
    k.insert(item.key());
  return k;
}

/// Writes `text` to a file in the scratch directory and returns its path.
std::string write_file(const std::string& name, const std::string& text) {
  const fs::path file = scratch() / name;
  std::ofstream(file) << text;
  return file.string();
}

/// The copper-ore material file with each `from` replaced by its `to` (each must occur).
std::string edited_copper(const std::string& name,
                          std::initializer_list<std::pair<std::string, std::string>> edits) {
  std::string text = read_text(copper_file);
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  }
  return write_file(name, text);
}

/// D_i = 2^(−i/4), i = 1..10: the default class sizes (SPEC §7).
double class_size(std::size_t i) {
  return std::pow(2.0, -0.25 * double(i + 1));
}

/// 1 − Σ c_i D_i³ from a family's counts and the class sizes, recomputed here.
double mass_loss(const json& counts, const std::vector<double>& size) {
  double mass = 0.0;
  for (std::size_t i = 0; i < size.size(); ++i)
    mass += counts.at(i).get<double>() * size[i] * size[i] * size[i];
  return 1.0 - mass;
}

} // namespace

TEST_CASE("fracture-energy: E50, σ, e_max, cdf and quantile of the copper ore (II.1, II.2)") {
  int rows = 0;
  for (const auto& r : dembreak::reference::fracture_energy) {
    if (r.material != copper)
      continue;
    ++rows;
    CAPTURE(r.d);
    CAPTURE(r.e_spec);
    CAPTURE(r.p);
    const json j = ok(calc({"fracture-energy", "--material", copper_file, "--size", num(r.d),
                            "--specific-energy", num(r.e_spec), "--probability", num(r.p)}));
    CHECK(keys(j) == std::set<std::string>{"e50", "sigma", "e_max", "specific_energy", "cdf",
                                           "probability", "quantile"});
    CHECK(j["e50"].get<double>() == doctest::Approx(r.e50).epsilon(1e-14));
    CHECK(j["sigma"].get<double>() == doctest::Approx(r.sigma).epsilon(1e-14));
    CHECK(j["e_max"].get<double>() == doctest::Approx(r.e_max).epsilon(1e-14));
    CHECK(j["specific_energy"].get<double>() == r.e_spec);
    CHECK(j["cdf"].get<double>() == doctest::Approx(r.cdf).epsilon(1e-12));
    CHECK(j["probability"].get<double>() == r.p);
    CHECK(j["quantile"].get<double>() == doctest::Approx(r.quantile).epsilon(1e-12));
  }
  CHECK(rows == 10);

  // Without --specific-energy and --probability only the distribution's three numbers.
  const json j = ok(calc({"fracture-energy", "--material", copper_file, "--size", "0.0206"}));
  CHECK(keys(j) == std::set<std::string>{"e50", "sigma", "e_max"});
  CHECK(j["e50"].get<double>() == doctest::Approx(287.95).epsilon(1e-5)); // SPEC §5 check value
}

TEST_CASE("sample: truncated Ef, never above 4·E50, one random stream per sample index") {
  const double e50 = dembreak::reference::fracture_energy[30].e50;
  REQUIRE(dembreak::reference::fracture_energy[30].material == copper);
  REQUIRE(dembreak::reference::fracture_energy[30].d == 0.0206);
  const auto run = [](const std::string& count, const std::string& seed) {
    const json j = ok(calc({"sample", "--material", copper_file, "--size", "0.0206", "--count",
                            count, "--seed", seed}));
    CHECK(keys(j) == std::set<std::string>{"samples"});
    return j["samples"].get<std::vector<double>>();
  };
  const auto samples = run("1000", "2019");
  REQUIRE(samples.size() == 1000);
  for (double e : samples) {
    CHECK(e > 0.0);
    CHECK(e <= 4.0 * e50);
  }
  // A median check: with 1000 samples of the truncated lognormal the fraction below E50 is
  // 0.5/F(4·E50) = 0.5217 (F(4·E50) = 0.95844, reference); 5 standard deviations is ±0.079.
  const double f_max = dembreak::reference::fracture_energy[30].f_trunc;
  const auto below =
      std::count_if(samples.begin(), samples.end(), [&](double e) { return e < e50; });
  CHECK(std::abs(double(below) / 1000.0 - 0.5 / f_max) < 5.0 * std::sqrt(0.25 / 1000.0));

  CHECK(run("1000", "2019") == samples); // same seed, same samples
  const auto first = run("5", "2019");   // sample i depends only on (seed, i)
  CHECK(std::equal(first.begin(), first.end(), samples.begin()));
  CHECK(run("5", "2020") != first);
  CHECK(run("0", "1").empty());
}

TEST_CASE("damage: the smallest root of III.5; x >= 1 means broken") {
  int rows = 0;
  for (const auto& r : dembreak::reference::damage) {
    if (r.x >= 0.9999) // the near-double root at x = 1 − 1e-6 is ill-conditioned in x
      continue;
    ++rows;
    CAPTURE(r.gamma);
    CAPTURE(r.x);
    const json j = ok(calc({"damage", "--gamma", num(r.gamma), "--ratio", num(r.x)}));
    CHECK(keys(j) == std::set<std::string>{"broken", "damage"});
    CHECK(j["broken"] == false);
    CHECK(std::abs(j["damage"].get<double>() - r.damage) <= 1e-12 * r.damage);
  }
  CHECK(rows == 24);
  for (const char* x : {"1", "1.5", "1e6"}) {
    CAPTURE(x);
    CHECK(ok(calc({"damage", "--gamma", "5", "--ratio", x})) == json{{"broken", true}});
  }
}

TEST_CASE("t10: E50b and t10 of the copper ore at d = 20.6 mm (III.6, III.7)") {
  int rows = 0;
  for (const auto& r : dembreak::reference::t10) {
    if (r.material != copper)
      continue;
    ++rows;
    CAPTURE(r.e_spec);
    const json j = ok(calc({"t10", "--material", copper_file, "--size", num(r.d),
                            "--specific-energy", num(r.e_spec)}));
    CHECK(keys(j) == std::set<std::string>{"e50b", "t10"});
    CHECK(j["e50b"].get<double>() == doctest::Approx(r.e50b).epsilon(1e-12));
    CHECK(j["t10"].get<double>() == doctest::Approx(r.t10).epsilon(1e-12));
  }
  CHECK(rows == 10);
  // SPEC §5 check value: 1 kWh/t = 3600 J/kg gives t10 ≈ 20.60 % (dissertation IV.3.2: ~20 %).
  const json j = ok(
      calc({"t10", "--material", copper_file, "--size", "20.6e-3", "--specific-energy", "3600"}));
  CHECK(j["t10"].get<double>() == doctest::Approx(20.60).epsilon(1e-4));
}

TEST_CASE("appearance: t_n (Table IV.4 incomplete beta) and the passing curve P(x)") {
  for (const auto& r : dembreak::reference::appearance) {
    CAPTURE(r.t10);
    const json j = ok(calc({"appearance", "--material", copper_file, "--t10", num(r.t10)}));
    CHECK(keys(j) == std::set<std::string>{"t2", "t4", "t10", "t25", "t50", "t75", "passing"});
    CHECK(j["t10"].get<double>() == r.t10);
    CHECK(j["t2"].get<double>() == doctest::Approx(r.t2).epsilon(1e-12));
    CHECK(j["t4"].get<double>() == doctest::Approx(r.t4).epsilon(1e-12));
    CHECK(j["t25"].get<double>() == doctest::Approx(r.t25).epsilon(1e-12));
    CHECK(j["t50"].get<double>() == doctest::Approx(r.t50).epsilon(1e-12));
    CHECK(j["t75"].get<double>() == doctest::Approx(r.t75).epsilon(1e-12));
    CHECK(j["passing"] == json::array());
  }
  for (double t10 : {2.0, 10.0, 40.0}) {
    CAPTURE(t10);
    std::vector<double> x, expected;
    for (const auto& r : dembreak::reference::passing)
      if (r.t10 == t10) {
        x.push_back(r.x);
        expected.push_back(r.passing);
      }
    REQUIRE(x.size() == 9);
    std::string list;
    for (double v : x)
      list.append(list.empty() ? "" : ",").append(num(v));
    const json j = ok(calc(
        {"appearance", "--material", copper_file, "--t10", num(t10), "--relative-sizes", list}));
    const auto p = j["passing"].get<std::vector<double>>();
    REQUIRE(p.size() == x.size());
    for (std::size_t k = 0; k < p.size(); ++k) {
      CAPTURE(x[k]);
      CHECK(p[k] == doctest::Approx(expected[k]).epsilon(1e-10));
    }
  }
}

TEST_CASE("energy-split: factor e and E_ef = e·(c_n E_norm + c_t E_tang) (III.1-III.4)") {
  SUBCASE("against steel the factor is exactly 1 (k_surf = k_steel)") {
    const json j = ok(calc({"energy-split", "--material", copper_file, "--steel", "--e-norm", "2.5",
                            "--e-tang", "0.75"}));
    CHECK(keys(j) == std::set<std::string>{"factor", "e_ef"});
    CHECK(j["factor"].get<double>() == 1.0);
    CHECK(j["e_ef"].get<double>() == 3.25);
    const json w = ok(calc({"energy-split", "--material", copper_file, "--steel", "--e-norm", "2.5",
                            "--e-tang", "0.75", "--c-n", "0.5", "--c-t", "2"}));
    CHECK(w["factor"].get<double>() == 1.0);
    CHECK(w["e_ef"].get<double>() == 0.5 * 2.5 + 2.0 * 0.75);
  }
  SUBCASE("the same material on both sides: ½ (thesis) or ½(1 + k_p/k_steel) (stiffness)") {
    const json j = ok(calc({"energy-split", "--material", copper_file, "--other", copper_file,
                            "--e-norm", "2.5", "--e-tang", "0.75"}));
    CHECK(j["factor"].get<double>() == 0.5);
    CHECK(j["e_ef"].get<double>() == 1.625);
    const auto& ref = dembreak::reference::energy_split[1]; // Y = 70 GPa, ν = 0.25 both sides
    REQUIRE(ref.youngs_p == 7e10);
    REQUIRE(ref.youngs_s == 7e10);
    const json s = ok(calc({"energy-split", "--material", copper_file, "--other", copper_file,
                            "--e-norm", "2.5", "--e-tang", "0.75", "--policy", "stiffness"}));
    CHECK(s["factor"].get<double>() == doctest::Approx(ref.factor).epsilon(1e-14));
    CHECK(s["e_ef"].get<double>() == doctest::Approx(ref.factor * 3.25).epsilon(1e-14));
  }
  SUBCASE("a different material: the stiffness factor III.3") {
    const auto& ref = dembreak::reference::energy_split[0]; // copper ore against Y = 210 GPa
    REQUIRE(ref.youngs_s == 210e9);
    const std::string other =
        edited_copper("steel210.json", {{"\"copper ore\"", "\"steel 210\""},
                                        {"\"youngs_modulus\": 7.0e10, \"poisson_ratio\": 0.25",
                                         "\"youngs_modulus\": 2.1e11, \"poisson_ratio\": 0.3"}});
    const json j = ok(calc({"energy-split", "--material", copper_file, "--other", other, "--e-norm",
                            "1", "--e-tang", "0"}));
    CHECK(j["factor"].get<double>() == doctest::Approx(ref.factor).epsilon(1e-14));
    CHECK(j["e_ef"].get<double>() == doctest::Approx(ref.factor).epsilon(1e-14));
  }
}

TEST_CASE("families: class sizes, retained mass and fines at t10 = 20 %; counts and mass loss") {
  const auto& ref = dembreak::reference::class_passing[2];
  REQUIRE(ref.t10 == 20.0);
  const auto run = [](const std::string& seed) {
    return ok(
        calc({"families", "--material", copper_file, "--t10", "20", "--count", "100", "--seed",
              seed, "--family-rule", "batch"})); // SPEC §7's batches (the default rule is capped)
  };
  const json j = run("7");
  CHECK(keys(j) == std::set<std::string>{"relative_sizes", "retained", "fines", "families"});
  const auto size = j["relative_sizes"].get<std::vector<double>>();
  const auto retained = j["retained"].get<std::vector<double>>();
  REQUIRE(size.size() == 10);
  REQUIRE(retained.size() == 10);
  double above = 100.0;
  for (std::size_t i = 0; i < 10; ++i) {
    CAPTURE(i);
    CHECK(size[i] == doctest::Approx(class_size(i)).epsilon(1e-15));
    CHECK(100.0 * retained[i] == doctest::Approx(above - ref.passing[i]).epsilon(1e-10));
    above = ref.passing[i];
  }
  CHECK(100.0 * j["fines"].get<double>() == doctest::Approx(ref.passing[9]).epsilon(1e-10));

  const json& list = j["families"];
  REQUIRE(list.size() == 100);
  double theory = 0.0;
  for (double w : retained)
    theory += w;
  for (std::size_t b = 0; b < 10; ++b) { // batches of ten, each within ±5 % of 10·Σ w_i (SPEC §7)
    double batch_mass = 0.0;
    for (std::size_t f = 10 * b; f < 10 * b + 10; ++f) {
      const json& family = list[f];
      CHECK(keys(family) == std::set<std::string>{"counts", "mass_loss"});
      REQUIRE(family["counts"].size() == 10);
      CHECK(family["mass_loss"].get<double>() ==
            doctest::Approx(mass_loss(family["counts"], size)).epsilon(1e-12));
      batch_mass += 1.0 - mass_loss(family["counts"], size);
    }
    CHECK(std::abs(batch_mass - 10.0 * theory) <= 0.05 * 10.0 * theory * (1.0 + 1e-12));
  }
  CHECK(run("7") == j);
  CHECK(run("8")["families"] != list);
}

TEST_CASE("families --family-rule weighted: each family has a weight; weighted means are mu_i") {
  const auto& ref = dembreak::reference::class_mu[2];
  REQUIRE(ref.t10 == 20.0);
  const json j = ok(calc({"families", "--material", copper_file, "--t10", "20", "--count", "100",
                          "--seed", "7", "--family-rule", "weighted"}));
  const json& list = j["families"];
  REQUIRE(list.size() >= 100); // a weighted set may grow (families.hpp)
  std::vector<double> mean(10, 0.0);
  double total = 0.0;
  for (const json& family : list) {
    CHECK(keys(family) == std::set<std::string>{"counts", "mass_loss", "weight"});
    const double w = family["weight"].get<double>();
    total += w;
    for (std::size_t i = 0; i < 10; ++i)
      mean[i] += w * family["counts"][i].get<double>();
  }
  CHECK(total == doctest::Approx(1.0).epsilon(1e-14));
  for (std::size_t i = 0; i < 10; ++i) {
    CAPTURE(i);
    CHECK(std::abs(mean[i] - ref.mu[i]) <= 2e-10 * ref.mu[i]);
  }
  rejected(calc({"families", "--material", copper_file, "--t10", "20", "--count", "10", "--seed",
                 "7", "--family-rule", "tilted"}),
           {"family_rule", "tilted", "batch, weighted"});
}

TEST_CASE("family-table: build, then draws from the file are reproducible and on the grid") {
  const std::string table = (scratch() / "table.json").string();
  const json built = ok(calc({"family-table", "--material", copper_file, "--seed", "11", "--out",
                              table, "--family-rule", "batch"})); // 100 families per set
  CHECK(keys(built) == std::set<std::string>{"out", "sets"});
  CHECK(built["out"] == table);
  CHECK(built["sets"] == 67); // t10 = 1, 2, ..., ⌊A⌋ = 67 %

  const json file = json::parse(read_text(table));
  REQUIRE(file["sets"].size() == 67);
  CHECK(file["format"] == "dembreak.family_table");
  const json& set20 = file["sets"][19];
  REQUIRE(set20["t10"] == 20.0);
  REQUIRE(set20["counts"].size() == 100);

  const auto draw = [&] {
    return calc({"family-table", "--in", table, "--t10", "20.2", "--draw", "5", "--seed", "3"});
  };
  const result first = draw();
  const json j = ok(first);
  CHECK(keys(j) == std::set<std::string>{"families"});
  REQUIRE(j["families"].size() == 5);
  const auto size = set20["relative_sizes"].get<std::vector<double>>();
  for (const auto& f : j["families"]) {
    CHECK(keys(f) == std::set<std::string>{"counts", "mass_loss", "t10", "family"});
    CHECK(f["t10"] == 20.0); // nearest grid value to 20.2 %
    const auto index = f["family"].get<std::size_t>();
    REQUIRE(index < 100);
    CHECK(f["counts"] == set20["counts"][index]); // the family as written in the file
    CHECK(f["mass_loss"].get<double>() ==
          doctest::Approx(mass_loss(f["counts"], size)).epsilon(1e-12));
  }
  CHECK(draw().out == first.out); // the same draws, byte for byte

  // The same seed rebuilds the same table.
  const std::string again = (scratch() / "table-again.json").string();
  ok(calc({"family-table", "--material", copper_file, "--seed", "11", "--out", again,
           "--family-rule", "batch"}));
  CHECK(read_text(again) == read_text(table));
}

TEST_CASE("family-table: a table built with --selection stochastic_rounding picks one of the two "
          "neighbouring grid values") {
  const std::string stochastic = (scratch() / "table-stochastic.json").string();
  ok(calc({"family-table", "--material", copper_file, "--seed", "11", "--families-per-t10", "10",
           "--selection", "stochastic_rounding", "--out", stochastic}));
  const json s = ok(
      calc({"family-table", "--in", stochastic, "--t10", "20.25", "--draw", "200", "--seed", "3"}));
  int upper = 0;
  for (const auto& f : s["families"]) {
    CHECK((f["t10"] == 20.0 || f["t10"] == 21.0));
    upper += f["t10"] == 21.0 ? 1 : 0;
  }
  // P(21 %) = 0.25: 200 draws give 50 ± 6.1 (one standard deviation); accept ±5 σ.
  CHECK(std::abs(upper - 50) <= 31);
}

TEST_CASE("bad input: exit status 2, nothing on stdout, a message naming the problem") {
  SUBCASE("an unknown key in a material file") {
    const std::string file = edited_copper("unknown.json", {{"\"density\"", "\"densty\""}});
    rejected(calc({"fracture-energy", "--material", file, "--size", "0.02"}),
             {file, "unknown key", "densty"});
    const std::string nested = edited_copper("nested.json", {{"\"b_prime\"", "\"b_prim\""}});
    rejected(calc({"t10", "--material", nested, "--size", "0.02", "--specific-energy", "10"}),
             {nested, "t10.b_prim"});
  }
  SUBCASE("a missing material file") {
    const std::string file = (scratch() / "no-such-material.json").string();
    rejected(calc({"sample", "--material", file, "--size", "0.02", "--count", "3", "--seed", "1"}),
             {file, "cannot open"});
  }
  SUBCASE("a malformed material file") {
    const std::string broken = write_file("broken.json", "{\"name\": \"x\",");
    rejected(calc({"fracture-energy", "--material", broken, "--size", "0.02"}),
             {broken, "not valid JSON"});
    const std::string wrong_type =
        edited_copper("wrong_type.json", {{"\"e_inf\": 60.0", "\"e_inf\": \"sixty\""}});
    rejected(calc({"fracture-energy", "--material", wrong_type, "--size", "0.02"}),
             {wrong_type, "fracture_energy.e_inf", "a number"});
  }
  SUBCASE("a negative or zero size") {
    rejected(calc({"fracture-energy", "--material", copper_file, "--size", "-0.02"}), {"--size"});
    rejected(calc({"t10", "--material", copper_file, "--size", "0", "--specific-energy", "10"}),
             {"--size"});
  }
  SUBCASE("an invalid gamma, on the command line or in a material file") {
    for (const char* gamma : {"-1", "0", "nan", "inf"}) {
      CAPTURE(gamma);
      rejected(calc({"damage", "--gamma", gamma, "--ratio", "0.5"}), {"damage.gamma"});
    }
    const std::string file = edited_copper("gamma.json", {{"\"gamma\": 5.0", "\"gamma\": -5.0"}});
    rejected(calc({"fracture-energy", "--material", file, "--size", "0.02"}),
             {file, "damage.gamma", "-5"});
  }
  SUBCASE("a t10 of 0 (or above 100 %)") {
    rejected(calc({"appearance", "--material", copper_file, "--t10", "0"}), {"t10", "(0, 100]"});
    rejected(calc({"appearance", "--material", copper_file, "--t10", "100.5"}), {"t10"});
    rejected(
        calc({"families", "--material", copper_file, "--t10", "0", "--count", "3", "--seed", "1"}),
        {"t10"});
  }
  SUBCASE("other out-of-range values and missing options") {
    rejected(calc({"fracture-energy", "--material", copper_file, "--size", "0.02", "--probability",
                   "1.5"}),
             {"probability"});
    rejected(calc({"damage", "--gamma", "5", "--ratio", "0"}), {"--ratio"});
    rejected(calc({"energy-split", "--material", copper_file, "--e-norm", "1", "--e-tang", "1"}),
             {"--other", "--steel"});
    rejected(calc({"energy-split", "--material", copper_file, "--steel", "--e-norm", "-1",
                   "--e-tang", "1"}),
             {"--e-norm"});
    rejected(calc({"t10", "--material", copper_file, "--size", "0.02"}), {"--specific-energy"});
    rejected(calc({"no-such-command"}), {"subcommand"}); // CLI11 does not echo the name
    rejected(calc({}), {"subcommand"});
  }
  SUBCASE("model options (io/options.hpp): the key, the value and the valid values") {
    const std::vector<std::string> families = {"families", "--material", copper_file, "--t10", "20",
                                               "--count",  "3",          "--seed",    "1"};
    const auto with = [&](std::vector<std::string> extra) {
      auto args = families;
      args.insert(args.end(), extra.begin(), extra.end());
      return calc(args);
    };
    rejected(with({"--classes", "2.5"}), {"classes = 2.5", "a whole number in [1, 200]"});
    rejected(with({"--classes", "1e30"}), {"classes = 1e30", "a whole number in [1, 200]"});
    rejected(with({"--ratio", "1"}), {"ratio = 1", "a number in (0, 1)"});
    rejected(with({"--min-relative-size", "0.9"}), {"min_relative_size = 0.9", "ratio"});
    rejected(with({"--family-rule", "weighted", "--family-batch-size", "3"}),
             {"family_batch_size", "family_rule = weighted"});
    rejected(calc({"family-table", "--material", copper_file, "--seed", "1", "--out",
                   (scratch() / "never.json").string(), "--selection", "round"}),
             {"selection = 'round'", "nearest, stochastic_rounding"});
    rejected(calc({"energy-split", "--material", copper_file, "--steel", "--e-norm", "1",
                   "--e-tang", "1", "--k-steel", "0"}),
             {"k_steel = 0", "a number in (0, inf)"});
  }
}

TEST_CASE("results that are not finite, failed writes and out-of-range seeds are errors") {
  SUBCASE("a NaN or infinite result names the quantity") {
    rejected(calc({"damage", "--gamma", "5", "--ratio", "nan"}), {"the result 'damage'"});
    // e_inf = 1e308: E50 = e_inf (1 + (d0/d)^phi) overflows to inf.
    const std::string file =
        edited_copper("e_inf.json", {{"\"e_inf\": 60.0", "\"e_inf\": 1.7e308"}});
    rejected(calc({"fracture-energy", "--material", file, "--size", "0.001"}),
             {"the result 'e50'", "not a finite number"});
  }
  SUBCASE("a failed write: a full device, a directory, stdout full") {
    for (const std::string& out :
         std::vector<std::string>{"/dev/full", scratch().string(), "/proc/self/table.json"}) {
      CAPTURE(out);
      rejected(calc({"family-table", "--material", copper_file, "--seed", "1", "--out", out}),
               {out});
    }
    const std::string command = quote(calc_path) + " damage --gamma 5 --ratio 0.5 >/dev/full 2>" +
                                quote((scratch() / "full.txt").string());
    const int raw = std::system(command.c_str());
    CHECK((WIFEXITED(raw) && WEXITSTATUS(raw) == 2));
    CHECK(read_text(scratch() / "full.txt").find("writing the result to stdout failed") !=
          std::string::npos);
  }
  SUBCASE("seeds are whole numbers in [0, 2^64 - 1]") {
    for (const char* seed : {"18446744073709551616", "-1", "1.5", "1e3"}) {
      CAPTURE(seed);
      rejected(calc({"sample", "--material", copper_file, "--size", "0.02", "--count", "2",
                     "--seed", seed}),
               {"--seed = " + std::string(seed) + " is invalid"});
    }
    ok(calc({"sample", "--material", copper_file, "--size", "0.02", "--count", "2", "--seed",
             "18446744073709551615"}));
  }
  SUBCASE("--classes 60: the fragment counts would overflow 32 bits") {
    rejected(calc({"families", "--material", copper_file, "--t10", "20", "--count", "3", "--seed",
                   "1", "--classes", "60"}),
             {"classes = 60 is invalid", "min_relative_size >="});
  }
  SUBCASE("number overflow and directories in material files") {
    const std::string file = edited_copper("e400.json", {{"\"e_inf\": 60.0", "\"e_inf\": 1e400"}});
    rejected(calc({"fracture-energy", "--material", file, "--size", "0.02"}),
             {file, "key 'fracture_energy.e_inf'", "1e400"});
    rejected(calc({"fracture-energy", "--material", scratch().string(), "--size", "0.02"}),
             {scratch().string(), "is a directory"});
  }
}

TEST_CASE("family-table --in: an edited table is refused, never drawn from") {
  const std::string table = (scratch() / "edit-me.json").string();
  ok(calc({"family-table", "--material", copper_file, "--seed", "3", "--out", table,
           "--families-per-t10", "4"}));
  const json original = json::parse(read_text(table));
  const auto draw = [&](const std::string& name, const std::function<void(json&)>& edit) {
    json j = original;
    edit(j);
    const std::string file = write_file(name, j.dump());
    return calc({"family-table", "--in", file, "--t10", "20", "--draw", "3", "--seed", "1"});
  };
  ok(draw("same.json", [](json&) {}));
  rejected(draw("empty.json", [](json& j) { j["sets"][19]["counts"] = json::array(); }),
           {"empty.json", "key 'sets[19].counts'", "a non-empty array"});
  rejected(draw("step.json", [](json& j) { j["t10_step"] = 2.0; }),
           {"step.json", "key 'sets[0].t10'", "expected 2"});
  rejected(draw("wide.json", [](json& j) { j["sets"][0]["counts"][0][0] = 4294967296ull; }),
           {"key 'sets[0].counts'", "got 4294967296"});
  rejected(draw("ragged.json", [](json& j) { j["sets"][0]["counts"][2].push_back(1); }),
           {"key 'sets[0].counts'", "row 2: an array of 10 counts"});
}
