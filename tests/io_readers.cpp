// The JSON readers of include/dembreak/io refuse what they cannot represent: numbers beyond a
// double (named by key), directories, edited family tables (each field against the others),
// seeds outside [0, 2⁶⁴ − 1] and class counts whose fragment counts overflow 32 bits.
#include <dembreak/families.hpp>
#include <dembreak/io/families_json.hpp>
#include <dembreak/io/json.hpp>
#include <dembreak/io/options.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

using namespace dembreak;
namespace fs = std::filesystem;

namespace {

const fs::path dir = fs::temp_directory_path() / "dembreak_io_readers_test";

fs::path write(const std::string& name, const std::string& text) {
  fs::create_directories(dir);
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p;
}

const appearance::incomplete_beta beta_model;

/// doctest::Contains of a std::string (it copies the text).
doctest::Contains has(const std::string& text) {
  return doctest::Contains(text.c_str());
}

/// A small table (t10 = 2, 4, 6 %, 3 families each) as JSON.
nlohmann::json small_table() {
  return io::to_json(
      families::family_table(beta_model, 6.0, {}, {.t10_step = 2.0, .families = 3}, 7));
}

} // namespace

TEST_CASE("a number beyond the range of double names the file and the key") {
  const auto file = write("overflow.json", R"({"a": {"b": [1, 1e400]}, "c": 2})");
  CHECK_THROWS_WITH_AS((void)io::read_json(file), has(file.string() + ": key 'a.b[1]'"),
                       parse_error);
  CHECK_THROWS_WITH_AS((void)io::read_json(file), doctest::Contains("1e400"), parse_error);
  CHECK_THROWS_WITH_AS((void)io::material_from_string(R"({"name": "x", "density": -1e999})", "m"),
                       doctest::Contains("m: key 'density'"), parse_error);
  // A syntax error names the key the parser had reached.
  CHECK_THROWS_WITH_AS((void)io::read_json(write("syntax.json", R"({"x": {"y": [1, }})")),
                       doctest::Contains("(at key 'x.y[1]')"), parse_error);
}

TEST_CASE("a directory given as a JSON file is named as one") {
  fs::create_directories(dir / "sub.json");
  CHECK_THROWS_WITH_AS((void)io::read_json(dir / "sub.json"),
                       has((dir / "sub.json").string() + ": is a directory"), parse_error);
  CHECK_THROWS_WITH_AS((void)io::read_material(dir / "sub.json"),
                       doctest::Contains("is a directory"), parse_error);
}

TEST_CASE("an edited family table is refused, naming the key, the value and the valid range") {
  const auto table = small_table();
  REQUIRE(table["sets"].size() == 3);
  CHECK(io::family_table_from_json(table, "t.json").sets().size() == 3);
  const auto refused = [&](auto edit, const std::string& key, const std::string& text) {
    auto j = table;
    edit(j);
    CAPTURE(key);
    CHECK_THROWS_WITH_AS((void)io::family_table_from_json(j, "t.json"),
                         has("t.json: key '" + key + "'"), parse_error);
    CHECK_THROWS_WITH_AS((void)io::family_table_from_json(j, "t.json"), has(text), parse_error);
  };
  // The sets are at t10 = 2, 4, 6: a step of 3 puts set 0 at 3.
  refused([](auto& j) { j["t10_step"] = 3.0; }, "sets[0].t10", "expected 3 (set 0");
  refused([](auto& j) { j["sets"][1]["t10"] = 5.0; }, "sets[1].t10", "got 5");
  refused([](auto& j) { j["sets"][0]["counts"][0][0] = std::uint64_t(1) << 32; }, "sets[0].counts",
          "[0, 4294967295], got 4294967296");
  refused([](auto& j) { j["sets"][0]["counts"][1].erase(0); }, "sets[0].counts",
          "row 1: an array of 10 counts");
  refused([](auto& j) { j["sets"][2]["counts"] = nlohmann::json::array(); }, "sets[2].counts",
          "a non-empty array");
  refused([](auto& j) { j["sets"] = nlohmann::json::array(); }, "sets", "at least one");
  refused([](auto& j) { j["classes"] = 1e30; }, "classes", "a whole number in [1, 200]");
  refused([](auto& j) { j["classes"] = 2.5; }, "classes", "a whole number in [1, 200]");
  // Class 4 is r^4 = 0.5: 0.4 is off.
  refused([](auto& j) { j["sets"][0]["relative_sizes"][3] = 0.4; }, "sets[0].relative_sizes",
          "ratio^i");
  refused([](auto& j) { j["sets"][0]["retained"].erase(0); }, "sets[0].retained",
          "10 numbers (one per class), got 9");
  refused([](auto& j) { j["sets"][0]["fines"] = 1.5; }, "sets[0].fines", "[0, 1], got 1.5");
  // A ratio other than the table's changes every class size.
  refused([](auto& j) { j["ratio"] = 0.8; }, "sets[0].relative_sizes", "ratio = 0.8");
}

TEST_CASE("seeds: every whole number in [0, 2^64 - 1], nothing else") {
  CHECK(io::parse_seed("0", "--seed") == 0);
  CHECK(io::parse_seed("18446744073709551615", "--seed") == UINT64_MAX);
  for (const char* bad : {"18446744073709551616", "-1", "1e3", "", "7x", "+3", " 1"}) {
    CAPTURE(bad);
    CHECK_THROWS_WITH_AS((void)io::parse_seed(bad, "--seed"),
                         has("--seed = " + std::string(bad) + " is invalid"), invalid_parameter);
  }
  CHECK_THROWS_WITH_AS(
      (void)io::options_from_json(nlohmann::json::parse(R"({"seed": 18446744073709551616})"), "s",
                                  "breakage"),
      doctest::Contains("s: breakage.seed = "), invalid_parameter);
  CHECK_THROWS_WITH_AS(
      (void)io::options_from_json(nlohmann::json::parse(R"({"seed": -1})"), "s", "breakage"),
      doctest::Contains("s: breakage.seed = -1"), invalid_parameter);
}

TEST_CASE("classes: the finest kept class's binomial trial count fits in 32 bits") {
  // N_i = max(10, ⌈2μ_i⌉) with μ_i ≤ 1/D_i³ and D_n = r^n, r = 2^(−1/4): 2·2^(3n/4) ≤ 2³² − 1
  // holds for n ≤ 41 (2^31.75) and fails for n = 42 (2^32.5).
  CHECK(io::options_from_strings({{"classes", "41"}}).model.families.classes == 41);
  CHECK_THROWS_WITH_AS((void)io::options_from_strings({{"classes", "42"}}),
                       doctest::Contains("classes = 42 is invalid"), invalid_parameter);
  CHECK_THROWS_WITH_AS((void)io::options_from_strings({{"classes", "60"}}),
                       doctest::Contains("min_relative_size >= "), invalid_parameter);
  // Classes below min_relative_size are fines, not counted: 60 classes are fine with 1e-3.
  CHECK(io::options_from_strings({{"classes", "60"}, {"min_relative_size", "1e-3"}})
            .model.families.classes == 60);
}
