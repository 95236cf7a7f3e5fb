// Tests of damage.hpp against SPEC §4 (roots from tests/reference/core_reference.py, mpmath).
#include <dembreak/damage.hpp>

#include <doctest/doctest.h>

#include <cmath>

#include "reference/core_values.hpp"

using namespace dembreak;

TEST_CASE("the smallest root of III.5 to relative 1e-12 everywhere in 0 < x < 1") {
  for (const auto& r : reference::damage) {
    CAPTURE(r.gamma);
    CAPTURE(r.x);
    const damage::tavares model({.gamma = r.gamma});
    CHECK(std::abs(model.solve(r.x) - r.damage) <= 1e-12 * r.damage);
  }
}

TEST_CASE("small-x limit D ≈ (2γx/(2γ + 5))^(2γ/5)") {
  const double gamma = 5.0;
  const double x = 1e-10;
  const double limit = std::pow(2 * gamma * x / (2 * gamma + 5), 2 * gamma / 5);
  CHECK(damage::tavares({.gamma = gamma}).solve(x) == doctest::Approx(limit).epsilon(1e-9));
}

TEST_CASE("damage grows with x and stays inside (0, 1)") {
  for (double gamma : {0.5, 2.0, 5.0, 7.5, 20.0}) {
    const damage::tavares model({.gamma = gamma});
    double last = 0.0;
    for (double x = 1e-6; x < 1.0; x += 0.0137) {
      const double d = model.solve(x);
      REQUIRE(d > last);
      REQUIRE(d < 1.0);
      last = d;
    }
  }
}

TEST_CASE("damaged fracture energy is Ef·(1 − D)") {
  const damage::tavares model({.gamma = 7.5});
  CHECK(model.damaged(100.0, 0.5) == doctest::Approx(100.0 * (1.0 - model.solve(0.5))));
}
