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

std::string error_of(const std::filesystem::path& p) {
  try {
    (void)scenario::read(p);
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
  const auto message = [&](const std::string& set) {
    try {
      (void)scenario::read(file, {set});
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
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
