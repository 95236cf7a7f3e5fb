// Tests of t10.hpp against SPEC §5 (values from tests/reference/core_reference.py, mpmath).
#include <dembreak/t10.hpp>

#include <doctest/doctest.h>

#include <cmath>

#include "reference/core_values.hpp"
#include "reference_materials.hpp"

using namespace dembreak;

TEST_CASE("E50b and t10 match the reference from tiny to huge energies") {
  for (const auto& r : reference::t10) {
    CAPTURE(r.material);
    CAPTURE(r.e_spec);
    const auto& m = reference::materials[r.material];
    const auto fe = test::lognormal_of(m).at(r.d);
    const t10::tavares model({.A = m.A, .b_prime = m.b_prime});
    CHECK(t10::e50b(r.e_spec, fe) == doctest::Approx(r.e50b).epsilon(1e-12));
    CHECK(model.t10(r.e_spec, fe) == doctest::Approx(r.t10).epsilon(1e-12));
  }
}

TEST_CASE("SPEC §5 check value: copper ore, 20.6 mm, 1 kWh/t gives t10 ≈ 20.60 %") {
  const auto fe = test::lognormal_of(reference::materials[2]).at(20.6e-3);
  CHECK(fe.e50 == doctest::Approx(287.95).epsilon(1e-5));
  CHECK(t10::e50b(3600.0, fe) == doctest::Approx(287.72).epsilon(1e-5));
  CHECK(t10::tavares({.A = 67.7, .b_prime = 0.029}).t10(3600.0, fe) ==
        doctest::Approx(20.60).epsilon(1e-4));
}

TEST_CASE("limits: t10 → A(1 − e^(−b')) as E → 0 and → A as E → ∞") {
  const auto fe = test::lognormal_of(reference::materials[2]).at(20.6e-3);
  const t10::tavares model({.A = 67.7, .b_prime = 0.029});
  CHECK(model.t10(1e-300, fe) == doctest::Approx(67.7 * (1 - std::exp(-0.029))).epsilon(1e-2));
  CHECK(model.t10(1e12, fe) == doctest::Approx(67.7).epsilon(1e-12));
}

TEST_CASE("t10 is finite and increasing over 600 orders of magnitude of energy") {
  const auto fe = test::lognormal_of(reference::materials[2]).at(20.6e-3);
  const t10::tavares model({.A = 67.7, .b_prime = 0.029});
  double last = 0.0;
  for (double e = 1e-300; e < 1e300; e *= 10.0) {
    const double t = model.t10(e, fe);
    REQUIRE(std::isfinite(t));
    REQUIRE(t >= last);
    last = t;
  }
}
