// Shared set-up of the minidem physics tests: one material, spheres, planes.
#pragma once

#include "../../examples/minidem/engine.hpp"

#include <cmath>
#include <numbers>

namespace minidem::test {

inline constexpr double density = 2700.0;     // kg/m³
inline constexpr double youngs_modulus = 1e8; // Pa
inline constexpr double poisson_ratio = 0.3;  // -
inline constexpr double radius = 0.005;       // m
// Pa, E* of two bodies of the test material (SPEC §13: 1/E* = Σ (1 − ν²)/E), by hand.
inline constexpr double e_star =
    1.0 / (2.0 * (1.0 - poisson_ratio * poisson_ratio) / youngs_modulus);

inline material test_material() {
  return {"test", density, {youngs_modulus, poisson_ratio}};
}

inline double rayleigh(double r = radius) {
  return contact_law::rayleigh_time(r, density, {youngs_modulus, poisson_ratio});
}

/// Options without gravity, restitution e and friction mu, dt = fraction · T_R.
inline engine_options options(double e, double mu, double fraction, int threads = 1) {
  engine_options o;
  o.gravity = vec3::Zero();
  o.restitution = e;
  o.friction = mu;
  o.rayleigh_fraction = fraction;
  o.threads = threads;
  return o;
}

/// A plane through `point` with normal `n`, of the particles' own material.
inline body plane_body(const vec3& point, const vec3& n, double e, double mu) {
  body b;
  b.name = "plane";
  b.kind = body::shape::plane;
  b.wall.point = point;
  b.wall.normal = n;
  b.elastic = {youngs_modulus, poisson_ratio};
  b.restitution = e;
  b.friction = mu;
  return b;
}

/// Steps until no contact is open (after one was), at most `max_steps`; returns steps in contact.
inline std::size_t run_through_contact(engine& eng, std::size_t max_steps = 1000000) {
  std::size_t touching = 0;
  bool seen = false;
  for (std::size_t k = 0; k < max_steps; ++k) {
    eng.step();
    const bool now = eng.contacts() > 0;
    touching += now ? 1 : 0;
    seen = seen || now;
    if (seen && !now)
      return touching;
  }
  return touching;
}

} // namespace minidem::test
