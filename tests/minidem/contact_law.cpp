// Contact law of minidem against analytic values (SPEC §13): restitution, Hertz contact time,
// energy conservation, dissipated-energy bookkeeping and its convergence, sliding to rolling, the
// Coulomb impulse of an oblique impact in gross slip (the law alone: tests/host).
#include "../reference/contact_values.hpp"
#include "common.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace minidem;
using namespace minidem::test;

namespace {

/// Sphere on a plate: the ratio of rebound to impact normal speed.
double plate_restitution(double e, double v0) {
  engine eng({test_material()}, options(e, 0.5, 0.01));
  eng.add_body(plane_body(vec3::Zero(), {0, 0, 1}, e, 0.5));
  eng.add_particle({.position = {0, 0, radius + 1e-5}, .velocity = {0, 0, -v0}, .radius = radius});
  run_through_contact(eng);
  return eng.store().velocity[0][2] / v0;
}

/// Two equal spheres head-on at ±v0/2: the ratio of separation to approach speed.
double pair_restitution(double e, double v0) {
  engine eng({test_material()}, options(e, 0.5, 0.01));
  eng.add_particle(
      {.position = {-radius - 1e-5, 0, 0}, .velocity = {0.5 * v0, 0, 0}, .radius = radius});
  eng.add_particle(
      {.position = {radius + 1e-5, 0, 0}, .velocity = {-0.5 * v0, 0, 0}, .radius = radius});
  run_through_contact(eng);
  const auto& v = eng.store().velocity;
  return (v[1][0] - v[0][0]) / v0;
}

} // namespace

TEST_CASE("restitution of a sphere on a plate and of two spheres is the set e (2 %)") {
  for (const double e : {0.39, 0.5, 0.9})
    for (const double v0 : {0.5, 2.0}) {
      CAPTURE(e);
      CAPTURE(v0);
      CHECK(plate_restitution(e, v0) == doctest::Approx(e).epsilon(0.02));
      CHECK(pair_restitution(e, v0) == doctest::Approx(e).epsilon(0.02));
    }
}

TEST_CASE("Hertz contact duration is 2.868 (m*² / (R* E*² v))^(1/5) within 2 %") {
  // Elastic impact (e = 1, μ = 0): t = 2 (δ_max/v) ∫₀¹ dξ/√(1 − ξ^(5/2)) = 2.9432 δ_max/v with
  // δ_max = (15 m* v² / (16 E* √R*))^(2/5), i.e. 2.9432·(15/16)^(2/5) = 2.868 in the form below.
  for (const double v : {0.2, 1.0, 3.0}) {
    CAPTURE(v);
    engine eng({test_material()}, options(1.0, 0.0, 0.01));
    eng.add_particle({.position = {-radius, 0, 0}, .velocity = {0.5 * v, 0, 0}, .radius = radius});
    eng.add_particle({.position = {radius, 0, 0}, .velocity = {-0.5 * v, 0, 0}, .radius = radius});
    const double dt = eng.time_step();
    const auto steps = run_through_contact(eng);
    const double m_star = 0.5 * eng.store().mass[0], r_star = 0.5 * radius;
    const double expected = 2.868 * std::pow(m_star * m_star / (r_star * e_star * e_star * v), 0.2);
    CHECK(double(steps) * dt == doctest::Approx(expected).epsilon(0.02));
  }
}

TEST_CASE("without damping and friction, total energy drifts <= 1e-4 over 1e4 steps") {
  engine_options o = options(1.0, 0.0, 0.05);
  o.gravity = {0, 0, -9.81};
  engine eng({test_material()}, o);
  const double box = 0.05;
  eng.add_body(plane_body({0, 0, 0}, {0, 0, 1}, 1.0, 0.0));
  eng.add_body(plane_body({0, 0, 0}, {1, 0, 0}, 1.0, 0.0));
  eng.add_body(plane_body({box, 0, 0}, {-1, 0, 0}, 1.0, 0.0));
  eng.add_body(plane_body({0, 0, 0}, {0, 1, 0}, 1.0, 0.0));
  eng.add_body(plane_body({0, box, 0}, {0, -1, 0}, 1.0, 0.0));
  for (int k = 0; k < 27; ++k) {
    const vec3 x(0.01 + 0.015 * (k % 3), 0.01 + 0.015 * (k / 3 % 3), 0.01 + 0.012 * (k / 9));
    const vec3 v(std::sin(1.3 * k), std::cos(2.1 * k), 0.5 * std::sin(0.7 * k));
    eng.add_particle({.position = x, .velocity = v, .radius = radius});
  }
  const auto total = [&] {
    return eng.kinetic_energy() + eng.potential_energy() + eng.stored_energy();
  };
  eng.step();
  const double e0 = total();
  double worst = 0.0;
  for (int k = 0; k < 10000; ++k) {
    eng.step();
    worst = std::max(worst, std::abs(total() - e0) / e0);
  }
  MESSAGE("relative energy drift ", worst, " with ", eng.neighbour_builds(), " list builds");
  CHECK(worst <= 1e-4);
  CHECK(eng.dissipated().normal == 0.0);
}

namespace {

/// Relative error of E_norm + E_tang against the kinetic energy lost in an oblique collision
/// of two spinning spheres (e = 0.5, μ = 0.5), with dt = fraction · T_R.
double dissipation_error(double fraction) {
  engine eng({test_material()}, options(0.5, 0.5, fraction));
  eng.add_particle({.position = {-radius - 1e-6, 0.002, 0},
                    .velocity = {1.0, 0, 0},
                    .angular_velocity = {0, 0, 30},
                    .radius = radius});
  eng.add_particle(
      {.position = {radius + 1e-6, 0, 0}, .velocity = {-1.0, 0.3, 0}, .radius = radius});
  const double k0 = eng.kinetic_energy();
  run_through_contact(eng);
  const double lost = k0 - eng.kinetic_energy();
  const auto d = eng.dissipated();
  CHECK(d.normal > 0.0);
  CHECK(d.tangential > 0.0);
  return std::abs(d.normal + d.tangential - lost) / lost;
}

} // namespace

TEST_CASE("dissipated energy equals the kinetic energy lost, to O(dt²) (SPEC §13)") {
  const double e1 = dissipation_error(0.01), e2 = dissipation_error(0.005);
  MESSAGE("relative error ", e1, " at dt = 1 % T_R, ", e2, " at 0.5 %, ratio ", e1 / e2);
  CHECK(e1 <= 1e-3);
  CHECK(e1 / e2 == doctest::Approx(4.0).epsilon(0.25));
}

TEST_CASE("a sphere sliding on a plate ends rolling at 5/7 of its initial speed (1 %)") {
  engine_options o = options(0.5, 0.3, 0.02);
  o.gravity = {0, 0, -9.81};
  engine eng({test_material()}, o);
  eng.add_body(plane_body(vec3::Zero(), {0, 0, 1}, 0.5, 0.3));
  const double v0 = 1.0;
  eng.add_particle({.position = {0, 0, radius}, .velocity = {v0, 0, 0}, .radius = radius});
  // Sliding lasts 2 v0 / (7 μ g) ≈ 0.1 s; run 0.3 s.
  const double dt = eng.time_step();
  const auto steps = std::size_t(0.3 / dt);
  eng.run(steps);
  const auto& p = eng.store();
  const double v = p.velocity[0][0], slip = v - p.angular_velocity[0][1] * radius;
  MESSAGE("v/v0 = ", v / v0, ", slip ", slip, " m/s");
  CHECK(v / v0 == doctest::Approx(5.0 / 7.0).epsilon(0.01));
  CHECK(std::abs(slip) < 1e-3 * v0);
}

TEST_CASE("oblique impact on a plate in gross slip: tangential impulse = mu P_n+ (1 %)") {
  // SPEC §13 [revised 2026-12]: v_t = 5, v_n = 1 m/s, μ = 0.3, the plate of the test material.
  // P_n+ is the compressive part of the normal impulse (tests/reference/contact_reference.py).
  int cases = 0;
  for (const auto& c : dembreak::reference::contact::impacts) {
    if (c.test != 0)
      continue;
    ++cases;
    CAPTURE(c.e);
    REQUIRE(c.radius == radius);
    engine eng({test_material()}, options(c.e, c.mu, 0.01));
    eng.add_body(plane_body(vec3::Zero(), {0, 0, 1}, c.e, c.mu));
    eng.add_particle(
        {.position = {0, 0, radius + 1e-5}, .velocity = {c.v_t, 0, -c.v_n}, .radius = radius});
    run_through_contact(eng);
    const vec3 v = eng.store().velocity[0];
    const double ratio = (c.v_t - v.x()) / (c.mu * (v.z() + c.v_n) * c.compressive_share);
    MESSAGE("e = ", c.e, ": J_t / (mu P_n+) = ", ratio, ", v_x' = ", v.x(), " (theory ", c.vx, ")");
    CHECK(ratio == doctest::Approx(1.0).epsilon(0.01));
    CHECK(v.x() == doctest::Approx(c.vx).epsilon(0.01));
    CHECK(eng.store().angular_velocity[0].y() == doctest::Approx(c.wy).epsilon(0.01));
  }
  CHECK(cases == 3);
}
