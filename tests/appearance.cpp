// Tests of appearance.hpp against SPEC §6 (values from tests/reference/core_reference.py).
#include <dembreak/appearance.hpp>

#include <doctest/doctest.h>

#include "reference/core_values.hpp"

using namespace dembreak;

TEST_CASE("t_n = 100·I_{t10/100}(Z_n, W_n) with Table IV.4 matches the reference") {
  const appearance::incomplete_beta model;
  for (const auto& r : reference::appearance) {
    CAPTURE(r.t10);
    const auto t = model.t_n(r.t10);
    CHECK(t.t10 == r.t10);
    CHECK(t.t_n[0] == doctest::Approx(r.t2).epsilon(1e-12));
    CHECK(t.t_n[1] == doctest::Approx(r.t4).epsilon(1e-12));
    CHECK(t.t_n[2] == doctest::Approx(r.t25).epsilon(1e-12));
    CHECK(t.t_n[3] == doctest::Approx(r.t50).epsilon(1e-12));
    CHECK(t.t_n[4] == doctest::Approx(r.t75).epsilon(1e-12));
  }
}

TEST_CASE("the passing curve matches the log–log PCHIP reference, knots and between") {
  const appearance::incomplete_beta model;
  for (const auto& r : reference::passing) {
    CAPTURE(r.t10);
    CAPTURE(r.x);
    CHECK(model.passing(r.t10)(r.x) == doctest::Approx(r.passing).epsilon(1e-10));
  }
}

TEST_CASE("P(x) is non-decreasing, 100 at x = 1, 0 at x = 0, for t10 from 0.1 to 100 %") {
  const appearance::incomplete_beta model;
  for (double t10 = 0.1; t10 <= 100.0; t10 += 3.3) {
    const auto p = model.passing(t10);
    CHECK(p(1.0) == 100.0);
    CHECK(p(0.0) == 0.0);
    double last = 0.0;
    for (double x = 1e-4; x <= 1.0; x *= 1.05) {
      REQUIRE(p(x) >= last);
      last = p(x);
    }
  }
}

TEST_CASE("t10 outside (0, 100] is rejected naming t10") {
  const appearance::incomplete_beta model;
  CHECK_THROWS_WITH_AS((void)model.t_n(0.0), doctest::Contains("t10"), invalid_parameter);
  CHECK_THROWS_WITH_AS((void)model.t_n(100.5), doctest::Contains("t10"), invalid_parameter);
}
