// The host kit's contact law (include/dembreak/host/hertz_mindlin.hpp, SPEC §13) on the benchmark
// tests of Chung & Ooi (2011, Granular Matter 13:643), the Coulomb impulse of gross slip and the
// sliding-to-rolling test. Each impact runs the batch law in a two-body velocity Verlet loop, as
// minidem does (kick, drift, the law on the half-step velocities, kick). Expected values come
// from tests/reference/contact_reference.py (Hertz theory, the normal ODE by scipy's solve_ivp,
// rigid-body impact theory with Coulomb friction); the measured values go to a CSV for
// tools/plot_contact_benchmarks.py (docs/contact_benchmarks.md).
#include "reference/contact_values.hpp"

#include <dembreak/host/contact_constants.hpp>
#include <dembreak/host/hertz_mindlin.hpp>
#include <dembreak/host/rayleigh_time.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace {

namespace law = dembreak::host::hertz_mindlin;
namespace ref = dembreak::reference::contact;
using dembreak::host::vec3;

/// A sphere of the two-body integrator.
struct sphere {
  vec3 x = vec3::Zero(), v = vec3::Zero(), w = vec3::Zero(); // m, m/s, rad/s
  vec3 f = vec3::Zero(), t = vec3::Zero();                   // N, N·m
  double r = 0.0, m = 0.0, inertia = 0.0;                    // m, kg, kg·m²
};

dembreak::elastic_params elastic(int material) {
  const auto& m = ref::materials[material];
  return {m.youngs_modulus, m.poisson_ratio};
}

sphere make_sphere(int material, double r) {
  sphere s;
  s.r = r;
  s.m = ref::materials[material].density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  s.inertia = 0.4 * s.m * r * r;
  return s;
}

/// Two bodies in contact through lane 0 of a batch: sphere a against the plane z = 0 (normal +z)
/// or against sphere b.
struct two_body {
  sphere a, b;
  bool pair = false;
  vec3 gravity = vec3::Zero();
  law::pair_constants constants{};
  law::history h{};
  double dt = 0.0;
  double normal_force = 0.0; // N, F·n of the last evaluation

  void forces(double step) {
    law::batch lanes{};
    if (pair)
      lanes.load_pair(0, constants, a.x - b.x, a.r, b.r, a.m, b.m, a.v - b.v, a.r * a.w + b.r * b.w,
                      1.0);
    else
      lanes.load_body(0, constants, {0, 0, 1}, a.r - a.x.z(), a.r, a.m, a.v, a.r * a.w);
    lanes.load_history(0, h);
    law::evaluate(lanes, step, false);
    lanes.store_history(0, h);
    const vec3 f = law::batch::at(lanes.force, 0), lever = law::batch::at(lanes.lever, 0);
    normal_force = f.dot(law::batch::at(lanes.normal, 0));
    a.f = f + a.m * gravity, a.t = -a.r * lever;
    b.f = -f + b.m * gravity, b.t = -b.r * lever;
  }
  void kick(sphere& s) const {
    s.v += 0.5 * dt * s.f / s.m;
    s.w += 0.5 * dt * s.t / s.inertia;
  }
  /// One velocity Verlet step.
  void step() {
    kick(a);
    a.x += dt * a.v;
    if (pair) {
      kick(b);
      b.x += dt * b.v;
    }
    forces(dt);
    kick(a);
    if (pair)
      kick(b);
  }
  [[nodiscard]] double kinetic() const {
    const auto k = [](const sphere& s) {
      return 0.5 * s.m * s.v.squaredNorm() + 0.5 * s.inertia * s.w.squaredNorm();
    };
    return k(a) + (pair ? k(b) : 0.0);
  }
};

/// What one impact gives.
struct outcome {
  vec3 v, w;               // sphere a after the contact
  double f_max = 0.0;      // N, largest normal force
  double duration = 0.0;   // s, time in contact
  double lost = 0.0;       // J, kinetic energy lost
  double dissipated = 0.0; // J, E_norm + E_tang of the contact
};

/// The impact of case c with dt = fraction · T_R.
outcome collide(const ref::impact_ref& c, double fraction) {
  two_body s;
  s.pair = c.wall == -2;
  s.a = make_sphere(c.material, c.radius);
  const auto mine = elastic(c.material);
  const dembreak::elastic_params rigid{std::numeric_limits<double>::infinity(), 0.0};
  const auto other = s.pair ? mine : (c.wall == -1 ? rigid : elastic(c.wall));
  s.constants = law::pair_constants::make(mine, other, c.e, c.mu);
  s.dt =
      fraction * dembreak::host::rayleigh_time(c.radius, ref::materials[c.material].density, mine);
  const double half = s.pair ? 0.5 : 1.0;
  s.a.x = {0, 0, c.radius};
  s.a.v = {half * c.v_t, 0, -half * c.v_n};
  s.a.w = {0, c.omega, 0};
  if (s.pair) {
    s.b = make_sphere(c.material, c.radius);
    s.b.x = {0, 0, -c.radius};
    s.b.v = -s.a.v;
    s.b.w = s.a.w;
  }
  const double k0 = s.kinetic();
  s.forces(0.0);
  outcome o;
  bool seen = false;
  for (long k = 0; k < 10'000'000; ++k) {
    s.step();
    if (s.h.touching()) {
      seen = true;
      o.duration += s.dt;
      o.f_max = std::max(o.f_max, s.normal_force);
    } else if (seen)
      break;
  }
  REQUIRE(seen);
  o.v = s.a.v, o.w = s.a.w;
  o.lost = k0 - s.kinetic();
  o.dissipated = s.h.e_norm + s.h.e_tang;
  return o;
}

/// |measured − expected| ≤ 1 % of max(|expected|, scale).
bool within(double measured, double expected, double scale) {
  return std::abs(measured - expected) <= 0.01 * std::max(std::abs(expected), scale);
}

constexpr double fraction = 0.005; // dt = 0.5 % T_R

} // namespace

TEST_CASE("Chung & Ooi Tests 1-7: restitution, Hertz peak force and duration, gross-slip rebound") {
  std::FILE* csv = std::fopen(CONTACT_BENCHMARKS_CSV, "w");
  REQUIRE(csv != nullptr);
  std::fprintf(csv, "test,label,exact,gross,radius,e,mu,v_n,v_t,omega,vx,wy,vz,vx_ref,wy_ref,"
                    "vz_ref,f_max,f_max_ref,duration,duration_ref\n");
  int exact = 0;
  for (const auto& c : ref::impacts) {
    CAPTURE(c.test);
    CAPTURE(std::string(c.label));
    const auto o = collide(c, fraction);
    const double half = c.wall == -2 ? 0.5 : 1.0;
    std::fprintf(csv,
                 "%d,%s,%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                 "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                 c.test, c.label, c.exact, c.gross, c.radius, c.e, c.mu, c.v_n, c.v_t, c.omega,
                 o.v.x(), o.w.y(), o.v.z(), c.vx, c.wy, c.vz, o.f_max, c.f_max, o.duration,
                 c.t_contact);
    // Normal restitution: exact for every case (the normal law does not see the tangential one).
    CHECK(o.v.z() / (half * c.v_n) == doctest::Approx(c.e_n).epsilon(0.01));
    // Elastic normal impacts: Hertz's peak force and duration.
    if (c.e == 1.0 && c.v_t == 0.0 && c.omega == 0.0) {
      CHECK(o.f_max == doctest::Approx(c.f_max).epsilon(0.01));
      CHECK(o.duration == doctest::Approx(c.t_contact).epsilon(0.01));
    }
    // Gross slip: the rebound follows from the Coulomb impulse μ P_n. Scales for values near 0:
    // the velocity and spin changes that impulse makes.
    if (c.exact) {
      ++exact;
      const auto& mat = ref::materials[c.material];
      const double m = mat.density * 4.0 / 3.0 * std::numbers::pi * std::pow(c.radius, 3);
      const double dv = c.mu * (1.0 + c.e_n) * c.v_n * (c.wall == -2 ? 0.5 : 1.0);
      const double dw = dv * m * c.radius / (0.4 * m * c.radius * c.radius);
      CHECK(within(o.v.x(), c.vx, dv));
      CHECK(within(o.w.y(), c.wy, dw));
    }
  }
  std::fclose(csv);
  MESSAGE(exact, " gross-slip cases checked, the others written to ", CONTACT_BENCHMARKS_CSV);
  CHECK(exact >= 40);
}

TEST_CASE("gross slip: tangential impulse = mu * compressive normal impulse (1 %), energy = loss") {
  // SPEC §13 [revised 2026-12]: v_t = 5, v_n = 1 m/s, μ = 0.3 on a plane of the same material.
  // The normal impulse m(1 + e) v_n includes the tensile tail of the damping at the end of
  // unloading, which friction (|F_t| ≤ μ max(F_n, 0)) does not see: the Coulomb impulse is μ
  // times the compressive part, compressive_share · m(1 + e) v_n (its share from the normal ODE).
  int cases = 0;
  for (const auto& c : ref::impacts) {
    if (c.test != 0)
      continue;
    ++cases;
    CAPTURE(c.e);
    for (const double f : {0.01, 0.005}) {
      CAPTURE(f);
      const auto o = collide(c, f);
      const double normal = o.v.z() + c.v_n, tangential = c.v_t - o.v.x(); // impulses per kg
      const double ratio = tangential / (c.mu * normal * c.compressive_share);
      MESSAGE("e = ", c.e, ", dt = ", f, " T_R: J_t / (mu J_n+) = ", ratio,
              ", J_t / (mu J_n) = ", tangential / (c.mu * normal),
              ", (E_norm + E_tang) / lost = ", o.dissipated / o.lost);
      CHECK(ratio == doctest::Approx(1.0).epsilon(0.01));
      CHECK(o.dissipated == doctest::Approx(o.lost).epsilon(2e-3));
    }
  }
  CHECK(cases == 3);
}

TEST_CASE("sliding to rolling: 5/7 v0 at t = 2 v0 / (7 mu g), both within 1 %") {
  // A sphere at rest on a plane at its static overlap, given v0 and no spin.
  const int material = 6; // "test"
  REQUIRE(std::string(ref::materials[material].name) == "test");
  two_body s;
  s.a = make_sphere(material, 0.005);
  const auto mine = elastic(material);
  s.constants = law::pair_constants::make(mine, mine, 0.5, ref::roll_mu);
  s.gravity = {0, 0, -ref::roll_g};
  s.dt = 0.02 * dembreak::host::rayleigh_time(s.a.r, ref::materials[material].density, mine);
  const double k_hertz = 4.0 / 3.0 * s.constants.e_star * std::sqrt(s.a.r);
  const double rest = std::pow(s.a.m * ref::roll_g / k_hertz, 2.0 / 3.0);
  s.a.x = {0, 0, s.a.r - rest};
  s.a.v = {ref::roll_v0, 0, 0};
  s.forces(0.0);
  double t = 0.0, t_roll = -1.0, v_roll = 0.0;
  while (t < 2.0 * ref::roll_time) {
    s.step();
    t += s.dt;
    const double slip = s.a.v.x() - s.a.r * s.a.w.y();
    if (t_roll < 0.0 && slip <= 0.0)
      t_roll = t, v_roll = s.a.v.x();
  }
  MESSAGE("rolling from t = ", t_roll, " s (theory ", ref::roll_time, "), v = ", v_roll,
          " m/s (theory ", ref::roll_speed, "), at 2 t: v = ", s.a.v.x());
  CHECK(t_roll == doctest::Approx(ref::roll_time).epsilon(0.01));
  CHECK(v_roll == doctest::Approx(ref::roll_speed).epsilon(0.01));
  CHECK(s.a.v.x() == doctest::Approx(ref::roll_speed).epsilon(0.01));
}
