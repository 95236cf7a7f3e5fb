// Tests of material.hpp: every invalid parameter of SPEC §1 is rejected, naming the parameter.
#include <dembreak/damage.hpp>
#include <dembreak/energy_split.hpp>
#include <dembreak/fracture_energy.hpp>
#include <dembreak/material.hpp>
#include <dembreak/t10.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "reference_materials.hpp"

using namespace dembreak;
using test::copper_ore;

namespace {

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();
constexpr double infinity = std::numeric_limits<double>::infinity();

struct bad_case {
  const char* parameter; // what the message must name
  std::function<void(material&)> spoil;
};

} // namespace

TEST_CASE("a valid material passes") {
  CHECK_NOTHROW(copper_ore().validate());
}

TEST_CASE("invalid material parameters throw invalid_parameter naming the parameter") {
  const bad_case cases[] = {
      {"fracture_energy.e_inf", [](material& m) { m.fracture_energy.e_inf = 0.0; }},
      {"fracture_energy.e_inf", [](material& m) { m.fracture_energy.e_inf = -5.0; }},
      {"fracture_energy.e_inf", [](material& m) { m.fracture_energy.e_inf = not_a_number; }},
      {"fracture_energy.e_inf", [](material& m) { m.fracture_energy.e_inf = infinity; }},
      {"fracture_energy.d0", [](material& m) { m.fracture_energy.d0 = -1e-3; }},
      {"fracture_energy.phi", [](material& m) { m.fracture_energy.phi = not_a_number; }},
      {"fracture_energy.sigma_inf", [](material& m) { m.fracture_energy.sigma_inf = 0.0; }},
      {"fracture_energy.sigma_inf", [](material& m) { m.fracture_energy.sigma_inf = -0.1; }},
      {"fracture_energy.truncation", [](material& m) { m.fracture_energy.truncation = 1.0; }},
      {"fracture_energy.truncation", [](material& m) { m.fracture_energy.truncation = 0.5; }},
      {"fracture_energy.d_star", [](material& m) { m.fracture_energy.d_star = 0.01; }},
      {"fracture_energy.d_star",
       [](material& m) {
         m.fracture_energy.d_star = -0.01;
         m.fracture_energy.theta = 0.5;
       }},
      {"fracture_energy.theta",
       [](material& m) {
         m.fracture_energy.d_star = 0.01;
         m.fracture_energy.theta = not_a_number;
       }},
      {"damage.gamma", [](material& m) { m.damage.gamma = 0.0; }},
      {"damage.gamma", [](material& m) { m.damage.gamma = -7.5; }},
      {"t10.A", [](material& m) { m.t10.A = 0.0; }},
      {"t10.A", [](material& m) { m.t10.A = 100.1; }},
      {"t10.b_prime", [](material& m) { m.t10.b_prime = 0.0; }},
      {"t10.b_prime", [](material& m) { m.t10.b_prime = infinity; }},
      {"appearance.t2.Z", [](material& m) { m.appearance.t_n[0].z = 0.0; }},
      {"appearance.t75.W", [](material& m) { m.appearance.t_n[4].w = -1.0; }},
      {"elastic.youngs_modulus", [](material& m) { m.elastic->youngs_modulus = 0.0; }},
      {"elastic.poisson_ratio", [](material& m) { m.elastic->poisson_ratio = 0.5; }},
      {"elastic.poisson_ratio", [](material& m) { m.elastic->poisson_ratio = -1.0; }},
      {"density", [](material& m) { m.density = -2700.0; }},
  };
  for (const auto& c : cases) {
    CAPTURE(c.parameter);
    material m = copper_ore();
    c.spoil(m);
    CHECK_THROWS_WITH_AS(m.validate(), doctest::Contains(c.parameter), invalid_parameter);
  }
}

TEST_CASE("the message gives the value and the valid range") {
  material m = copper_ore();
  m.damage.gamma = -7.5;
  CHECK_THROWS_WITH(m.validate(), "damage.gamma = -7.5 is invalid: must be finite and > 0");
}

TEST_CASE("models validate their parameters at construction") {
  CHECK_THROWS_AS(
      fracture_energy::lognormal({.e_inf = -1, .d0 = 0.4, .phi = 0.45, .sigma_inf = 0.8}),
      invalid_parameter);
  CHECK_THROWS_AS(damage::tavares({.gamma = not_a_number}), invalid_parameter);
  CHECK_THROWS_AS(t10::tavares({.A = 67.7, .b_prime = -1}), invalid_parameter);
  CHECK_THROWS_WITH_AS(energy_split::thesis({.c_n = -1}), doctest::Contains("energy_split.c_n"),
                       invalid_parameter);
  CHECK_THROWS_WITH_AS(energy_split::thesis({.c_t = -1}), doctest::Contains("energy_split.c_t"),
                       invalid_parameter);
  CHECK_THROWS_WITH_AS(energy_split::thesis({.e_min = -1}), doctest::Contains("energy_split.e_min"),
                       invalid_parameter);
}

TEST_CASE("invalid_parameter is a dembreak::error and a std::invalid_argument") {
  try {
    damage::tavares({.gamma = 0});
    FAIL("no exception");
  } catch (const error& e) {
    CHECK(std::string(e.what()).find("damage.gamma") != std::string::npos);
  }
  CHECK_THROWS_AS(damage::tavares({.gamma = 0}), std::invalid_argument);
}

TEST_CASE("sizes and probabilities outside their range are rejected") {
  const fracture_energy::lognormal model(copper_ore().fracture_energy);
  CHECK_THROWS_WITH_AS((void)model.e50(0.0), doctest::Contains("size"), invalid_parameter);
  CHECK_THROWS_WITH_AS((void)model.at(-1e-3), doctest::Contains("size"), invalid_parameter);
  CHECK_THROWS_WITH_AS((void)model.quantile(1.0, 0.02), doctest::Contains("probability"),
                       invalid_parameter);
}
