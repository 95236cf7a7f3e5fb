// Scenario files and LAMMPS data files of minidem: errors name the key; a LAMMPS data file
// written by minidem reads back the same particles.
#include "../../examples/minidem/scenario.hpp"
#include "../../examples/minidem/lammps_data.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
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
