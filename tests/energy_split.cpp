// Tests of energy_split.hpp against SPEC §3 (factors from tests/reference/core_reference.py).
#include <dembreak/energy_split.hpp>

#include <doctest/doctest.h>

#include "reference/core_values.hpp"

using namespace dembreak;

TEST_CASE("stiffness factor e of eq. III.3 matches the reference") {
  for (const auto& r : reference::energy_split) {
    const double k_p = elastic_params{r.youngs_p, r.poisson_p}.stiffness();
    const double k_s = elastic_params{r.youngs_s, r.poisson_s}.stiffness();
    CHECK(energy_split::stiffness_factor(k_p, k_s, r.k_steel) ==
          doctest::Approx(r.factor).epsilon(1e-14));
  }
}

TEST_CASE("thesis split: one half between equal materials, the stiffness factor otherwise") {
  const energy_split::thesis thesis({.c_n = 1.0, .c_t = 0.5, .e_min = 0.0, .k_steel = 236e9});
  CHECK(thesis.factor(5e10, {.stiffness = 5e10, .same_material = true}) == 0.5);
  CHECK(thesis.factor(5e10, {.stiffness = 236e9, .same_material = false}) == doctest::Approx(1.0));
  // E_ef = e·(c_n·E_norm + c_t·E_tang) = 0.5·(2 + 0.5·4) = 2.
  CHECK(thesis.e_ef(0.5, 2.0, 4.0) == doctest::Approx(2.0));
}

TEST_CASE("stiffness split between equal materials gives ½(1 + k_p/k_steel)") {
  const energy_split::stiffness split;
  const double k_p = 7e10;
  CHECK(split.factor(k_p, {.stiffness = k_p, .same_material = true}) ==
        doctest::Approx(0.5 * (1.0 + k_p / 236e9)).epsilon(1e-14));
}

TEST_CASE("contact ends dissipating less than E_min are ignored") {
  const energy_split::thesis thesis({.e_min = 1e-3});
  CHECK(thesis.ignored(4e-4, 5e-4));
  CHECK_FALSE(thesis.ignored(5e-4, 5e-4));
}
