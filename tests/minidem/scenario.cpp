// Scenario files and LAMMPS data files of minidem: errors name the key; a LAMMPS data file
// written by minidem reads back the same particles.
#include "../../examples/minidem/scenario.hpp"
#include "../../examples/minidem/lammps_data.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

using namespace minidem;

namespace {

const std::filesystem::path dir = std::filesystem::temp_directory_path() / "minidem_scenario_test";

std::filesystem::path write(const std::string& name, const std::string& text) {
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string scenario_text(const std::string& contact, const std::string& run = R"({"steps": 10})") {
  return R"({"materials": [{"file": ")" MINIDEM_SOURCE_DIR
         R"(/examples/materials/copper_ore.json"}],
  "contact": )" +
         contact + R"(,
  "walls": [{"point": [0, 0, 0], "normal": [0, 0, 1]}],
  "particles": [{"type": "lattice", "origin": [0, 0, 0.02], "counts": [2, 2, 2], "spacing": 0.03,
                 "radius": 0.01}],
  "run": )" +
         run + "}";
}

/// The message of reading `p` with `sets` applied, "" if it reads.
std::string error_of(const std::filesystem::path& p, const std::vector<std::string>& sets = {}) {
  try {
    (void)scenario::read(p, sets);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST_CASE("a valid scenario builds an engine") {
  const auto s = scenario::read(write("ok.json", scenario_text(R"({"restitution": 0.4})")));
  CHECK(s.particles.size() == 8);
  CHECK(s.engine.restitution == 0.4);
  CHECK(s.steps == 10);
  auto e = scenario::build(s);
  e.run(s.steps);
  CHECK(e.store().count() == 8);
}

TEST_CASE("unknown keys and out-of-range values are errors naming the key") {
  CHECK(error_of(write("k.json", scenario_text(R"({"restitutio": 0.4})")))
            .find("contact.restitutio") != std::string::npos);
  CHECK(error_of(write("r.json", scenario_text(R"({"restitution": 1.5})")))
            .find("contact.restitution") != std::string::npos);
  CHECK(error_of(write("f.json", scenario_text(R"({"friction": -1})"))).find("contact.friction") !=
        std::string::npos);
  CHECK(error_of(write("s.json", scenario_text("{}", R"({"steps": -3})"))).find("run.steps") !=
        std::string::npos);
  CHECK(error_of(write("t.json", scenario_text("{}", R"({"steps": 1, "extra": 2})")))
            .find("run.extra") != std::string::npos);
}

TEST_CASE("a LAMMPS data file (atom_style sphere) round-trips") {
  particles p;
  p.insert({.position = {0.1, 0.2, 0.3},
            .velocity = {1, 2, 3},
            .angular_velocity = {4, 5, 6},
            .radius = 0.005,
            .density = 2700});
  p.insert({.position = {0.4, 0.5, 0.6}, .radius = 0.004, .density = 2700});
  const auto file = dir / "two.data";
  std::filesystem::create_directories(dir);
  lammps_data::write(file, p, 1, vec3::Zero(), vec3::Ones(), {2700.0});
  const auto d = lammps_data::read(file);
  REQUIRE(d.atoms.size() == 2);
  CHECK(d.atoms[0].diameter == 0.01);
  CHECK(d.atoms[0].density == 2700.0);
  CHECK(d.atoms[0].position == p.position[0]);
  CHECK(d.atoms[0].velocity == p.velocity[0]);
  CHECK(d.atoms[0].angular_velocity == p.angular_velocity[0]);
  CHECK(d.atoms[1].position == p.position[1]);
  CHECK(d.hi == vec3::Ones());
  std::ofstream(dir / "bad.data") << "title\n\n2 atoms\n\nAtoms # sphere\n\n1 1 0.01 2700 0 0 0\n";
  CHECK_THROWS_WITH_AS(lammps_data::read(dir / "bad.data"), doctest::Contains("2 atoms"),
                       dembreak::parse_error);
}

TEST_CASE("drop-weight balls arrive with the specific energy times the particle's mass") {
  // examples/scenarios/dwt.json: balls r = 40 mm of 7850 kg/m³, 0.5 mm above each particle,
  // 3600 J/kg; particles 19.0–22.4 mm of 2700 kg/m³ resting on the anvil (z = 0).
  const std::filesystem::path file = MINIDEM_SOURCE_DIR "/examples/scenarios/dwt.json";
  const auto s = scenario::read(
      file, {"/particles/0/counts=[3,2,1]", "/particles/0/ball/specific_energy=900"});
  REQUIRE(s.particles.size() == 6);
  REQUIRE(s.bodies.size() == 1 + 6); // the anvil, then one ball per particle
  CHECK(s.mass_balance.choice == dembreak::mass_balance::selectable::policy::fines_bank); // default
  const double g = 9.81, gap = 5e-4;
  const double m_ball = 7850.0 * 4.0 / 3.0 * std::numbers::pi * 0.04 * 0.04 * 0.04;
  for (std::size_t k = 0; k < 6; ++k) {
    const auto& p = s.particles[k];
    const auto& b = s.bodies[1 + k].ball;
    const double m_p = 2700.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius, 3);
    CHECK(p.radius >= 0.0095);
    CHECK(p.radius <= 0.0112);
    CHECK(p.position.z() == doctest::Approx(p.radius).epsilon(1e-14)); // bottom on the anvil
    CHECK(b.mass == doctest::Approx(m_ball).epsilon(1e-14));
    CHECK(b.centre.z() - p.position.z() == doctest::Approx(p.radius + gap + 0.04).epsilon(1e-12));
    const double arrival = 0.5 * b.mass * b.velocity.squaredNorm() + b.mass * g * gap;
    CHECK(arrival == doctest::Approx(900.0 * m_p).epsilon(1e-12));
    CHECK(b.velocity.z() < 0.0);
  }
  CHECK(s.particles[0].radius != s.particles[1].radius); // drawn per particle
}

TEST_CASE("--set values and the mass balance are checked, naming the pointer or key") {
  const std::filesystem::path file = MINIDEM_SOURCE_DIR "/examples/scenarios/dwt.json";
  const auto message = [&](const std::string& set) { return error_of(file, {set}); };
  CHECK(message("/particles/0/counts").find("'/particles/0/counts'") != std::string::npos);
  CHECK(message("/particles/0/counts=[1,1") != "");
  CHECK(message("/breakage/mass_balance=\"finest\"").find("breakage.mass_balance") !=
        std::string::npos);
  CHECK(message("/particles/0/ball/gap=10").find("ball") != std::string::npos); // gap > drop
  CHECK(message("/cycles={\"count\": 2, \"period\": 1e-4}").find("run") != std::string::npos);
}

TEST_CASE("family_rule: capped, batch or weighted; family_batch_size only with batch") {
  const std::filesystem::path file = MINIDEM_SOURCE_DIR "/examples/scenarios/dwt.json";
  CHECK(scenario::read(file).model.families.rule == dembreak::families::rule::capped);
  CHECK(scenario::read(file, {"/breakage/family_rule=\"weighted\""}).model.families.rule ==
        dembreak::families::rule::weighted);
  CHECK(scenario::read(file, {"/breakage/family_rule=\"batch\""}).model.families.rule ==
        dembreak::families::rule::batch);
  const auto message = [&](std::vector<std::string> set) {
    try {
      (void)scenario::read(file, set);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(message({"/breakage/family_rule=\"tilted\""}).find("breakage.family_rule") !=
        std::string::npos);
  CHECK(message({"/breakage/family_rule=\"weighted\"", "/breakage/family_batch_size=1"})
            .find("breakage.family_batch_size") != std::string::npos);
}

TEST_CASE("the breakage section takes every option of io/options.hpp by its name") {
  const std::filesystem::path file = MINIDEM_SOURCE_DIR "/examples/scenarios/dwt.json";
  const auto s = scenario::read(
      file, {"/breakage/c_n=0.5", "/breakage/t10_step=0.5", "/breakage/keep_surplus=true"});
  CHECK(s.model.energy_split.c_n == 0.5);
  CHECK(s.model.family_table.t10_step == 0.5);
  CHECK(s.mass_balance.keep_surplus);
  CHECK(s.model.families.min_relative_size == 0.25); // from the file
  std::string message;
  try {
    (void)scenario::read(file, {"/breakage/sibling=0.2"});
  } catch (const dembreak::parse_error& e) {
    message = e.what();
  }
  CHECK(message.find("dwt.json: breakage.sibling is not an option") != std::string::npos);
  CHECK(message.find("sibling_coefficient") != std::string::npos);
}

TEST_CASE("lattice counts: whole numbers >= 1, and no more particles than memory holds") {
  const std::filesystem::path file = MINIDEM_SOURCE_DIR "/examples/scenarios/drop.json";
  const auto message = [&](const std::string& set) { return error_of(file, {set}); };
  for (const char* counts : {"[2.5, 1, 1]", "[0, 1, 1]", "[-1, 1, 1]", "[1, 1]"}) {
    CAPTURE(counts);
    const auto m = message("/particles/0/counts=" + std::string(counts));
    CHECK(m.find("drop.json: key 'particles[0].counts'") != std::string::npos);
    CHECK(m.find("three whole numbers >= 1") != std::string::npos);
  }
  // Refused before anything is allocated, the limit derived from this machine's memory.
  for (const char* counts : {"[1e9, 1e9, 1e9]", "[1e30, 1, 1]", "[1000000, 1000000, 1]"}) {
    CAPTURE(counts);
    const auto m = message("/particles/0/counts=" + std::string(counts));
    CHECK(m.find("key 'particles[0].counts'") != std::string::npos);
    CHECK(m.find("particles in all (this machine's memory") != std::string::npos);
  }
  CHECK(scenario::max_particles() >= 100000); // a machine that runs the examples
}

TEST_CASE("positions, lengths and speeds beyond ±1e6 are refused, naming the key") {
  const std::filesystem::path file = MINIDEM_SOURCE_DIR "/examples/scenarios/drop.json";
  const auto message = [&](const std::string& set) { return error_of(file, {set}); };
  CHECK(message("/particles/0/origin=[1e308, 0, 0]").find("key 'particles[0].origin'") !=
        std::string::npos);
  CHECK(message("/particles/0/spacing=1e300").find("key 'particles[0].spacing'") !=
        std::string::npos);
  CHECK(message("/particles/0/origin=[999999.99, 0, 0]").find("a lattice within ±1e+06 m") !=
        std::string::npos);
  CHECK(message("/particles/0/velocity=[0, 0, -1e308]").find("key 'particles[0].velocity'") !=
        std::string::npos);
  CHECK(message("/particles/0/radius=1e300").find("key 'particles[0].radius'") !=
        std::string::npos);
  CHECK(message("/skin=1e300").find("key 'skin'") != std::string::npos);
  CHECK(message("/particles/0={\"type\": \"list\", \"particles\": [{\"position\": [0, 0, -1e308], "
                "\"radius\": 0.01}]}")
            .find("key 'particles[0].particles[0].position'") != std::string::npos);
}

TEST_CASE("a particle at ±1e308 stops the neighbour search with a message, not a hang") {
  auto e = scenario::build(scenario::read(MINIDEM_SOURCE_DIR "/examples/scenarios/drop.json"));
  e.run(2);
  e.store().position[0] = vec3(1e308, 0.0, 0.0);
  e.store().position[1] = vec3(-1e308, 0.0, 0.0);
  e.store().velocity[0] = vec3(1e6, 0.0, 0.0); // beyond the skin: a rebuild
  CHECK_THROWS_WITH_AS(e.run(5), doctest::Contains("not within ±1e6 m of the origin"),
                       std::runtime_error);
}

TEST_CASE("a run that blows up (dt = 1e-3 on drop.json) stops on its energy balance") {
  const std::filesystem::path file = MINIDEM_SOURCE_DIR "/examples/scenarios/drop.json";
  { // As given (dt from 5 % of the Rayleigh time): kinetic + dissipated within the supply.
    auto e = scenario::build(scenario::read(file));
    // Before the first step: the initial motion only, 9 spheres at 25 m/s, ½ m v².
    CHECK(e.supplied_energy() == doctest::Approx(0.5 * e.added_mass() * 625.0).epsilon(1e-12));
    for (int k = 0; k < 70; ++k) {
      e.run(10);
      e.check_energy();
    }
    const auto d = e.dissipated();
    // Nothing created: at most what was supplied (the fragments' motion counts as supplied).
    CHECK(e.kinetic_energy() + d.normal + d.tangential <= e.supplied_energy() * (1.0 + 1e-3));
    CHECK(e.supplied_energy() >= 0.5 * e.added_mass() * 625.0);
  }
  auto e = scenario::build(scenario::read(file, {"/time_step={\"dt\": 1e-3}"}));
  e.run(10);
  CHECK_THROWS_WITH_AS(e.check_energy(), doctest::Contains("the run has blown up at step 10"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(e.check_energy(), doctest::Contains("use a smaller time step"),
                       std::runtime_error);
}

TEST_CASE("LAMMPS data files: counts, ids, types and numbers are checked, naming the line") {
  const auto error = [](const std::string& name, const std::string& text) {
    std::filesystem::create_directories(dir);
    std::ofstream(dir / name) << text;
    try {
      (void)lammps_data::read(dir / name);
    } catch (const dembreak::parse_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string head = "title\n\n2 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo "
                           "zhi\n\nAtoms # sphere\n\n";
  const std::string good = "1 1 0.01 2700 0.1 0.1 0.1 0 0 0\n2 1 0.01 2700 0.5 0.5 0.5\n";
  CHECK(error("good.data", head + good).empty());
  CHECK(error("minus.data", "title\n\n-5 atoms\n").find("minus.data:3: expected a header line") !=
        std::string::npos);
  CHECK(error("frac.data", "title\n\n2.5 atoms\n").find("frac.data:3:") != std::string::npos);
  CHECK(error("dup.data", head + "1 1 0.01 2700 0.1 0.1 0.1\n1 1 0.01 2700 0.5 0.5 0.5\n")
            .find("dup.data:12: atom id 1 appears twice") != std::string::npos);
  CHECK(error("garbage.data", "title\n\n2 atoms\nfoo bar\n").find("garbage.data:4: 'foo' is not") !=
        std::string::npos);
  CHECK(error("noise.data", "title\n\n%%%\n").find("noise.data:3: expected a header line") !=
        std::string::npos);
  CHECK(error("type.data", head + "1 2 0.01 2700 0.1 0.1 0.1\n2 1 0.01 2700 0.5 0.5 0.5\n")
            .find("type.data:11: expected 'id type") != std::string::npos);
  CHECK(error("far.data", head + "1 1 0.01 2700 1e308 0 0\n2 1 0.01 2700 0.5 0.5 0.5\n")
            .find("far.data:11: the position must be within") != std::string::npos);
  CHECK(error("inf.data", head + "1 1 0.01 2700 1e400 0 0\n2 1 0.01 2700 0.5 0.5 0.5\n")
            .find("inf.data:11:") != std::string::npos);
  CHECK(error("flags.data", head + "1 1 0.01 2700 0 0 0 1 2 x\n2 1 0.01 2700 0.5 0.5 0.5\n")
            .find("image flags") != std::string::npos);
  CHECK(error("more.data", head + good + "3 1 0.01 2700 0.9 0.9 0.9\n")
            .find("more.data:13: more atoms than the header's 2") != std::string::npos);
  CHECK(error("vel.data", head + good + "\nVelocities\n\n1 0 0 0 0 0 0\n1 0 0 0 0 0 0\n")
            .find("vel.data:17: a second velocity of atom 1") != std::string::npos);
  CHECK(error("none.data", "title\n\n").find("no 'N atoms' line") != std::string::npos);
  std::filesystem::create_directories(dir / "adir.data");
  CHECK_THROWS_WITH_AS(lammps_data::read(dir / "adir.data"), doctest::Contains("is a directory"),
                       dembreak::parse_error);
}

TEST_CASE("a number overflow or a directory in a scenario names the file and the key") {
  const auto p = write("overflow.json", scenario_text(R"({"restitution": 1e400})"));
  CHECK(error_of(p).find("overflow.json: key 'contact.restitution'") != std::string::npos);
  std::filesystem::create_directories(dir / "material_dir");
  std::string text = scenario_text("{}");
  const std::string from = MINIDEM_SOURCE_DIR "/examples/materials/copper_ore.json";
  text.replace(text.find(from), from.size(), (dir / "material_dir").string());
  CHECK(error_of(write("dir.json", text)).find("material_dir: is a directory") !=
        std::string::npos);
}
