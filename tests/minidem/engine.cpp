// The minidem engine as a whole: insertion and deletion between steps, mass and momentum
// bookkeeping through breakage, the time step following the smallest particle, compression
// energy through the force loop, and results bit-identical for any thread count.
#include "common.hpp"

#include <dembreak/io/json.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>

using namespace minidem;
using namespace minidem::test;

namespace {

/// Copper ore (examples/materials) made weaker (E∞ in J/kg), so that the collisions below break it.
dembreak::material weak_ore(double e_inf) {
  auto m = dembreak::io::read_material(MINIDEM_SOURCE_DIR "/examples/materials/copper_ore.json");
  m.fracture_energy.e_inf = e_inf;
  return m;
}
material engine_material(const dembreak::material& m) {
  return {m.name, *m.density, {m.elastic->youngs_modulus, m.elastic->poisson_ratio}};
}

} // namespace

TEST_CASE("removing a particle ends its contacts; adding a smaller one shortens the step") {
  engine eng({test_material()}, options(0.5, 0.5, 0.05));
  const auto a =
      eng.add_particle({.position = {-radius, 0, 0}, .velocity = {0.5, 0, 0}, .radius = radius});
  const auto b =
      eng.add_particle({.position = {radius, 0, 0}, .velocity = {-0.5, 0, 0}, .radius = radius});
  const double dt0 = eng.time_step();
  CHECK(dt0 == doctest::Approx(0.05 * rayleigh()));
  eng.run(20);
  REQUIRE(eng.contacts() == 1);
  const auto open = eng.dissipated();
  CHECK(open.normal > 0.0);
  const double m0 = eng.particle_mass();
  const vec3 p_b = eng.store().mass[b] * eng.store().velocity[b];
  const vec3 p0 = eng.momentum();

  eng.remove_particle(a);
  CHECK(eng.contacts() == 0);
  CHECK(eng.dissipated().normal == doctest::Approx(open.normal)); // moved from open to ended
  CHECK(eng.removed_mass() == doctest::Approx(m0 / 2));
  CHECK(eng.particle_mass() == doctest::Approx(m0 / 2));
  CHECK((eng.momentum() - p_b).norm() == doctest::Approx(0.0));
  CHECK((p0 - eng.momentum() - eng.store().removed.momentum).norm() < 1e-15);

  const auto c = eng.add_particle({.position = {0.05, 0, 0}, .radius = radius / 4});
  CHECK(c == a); // the freed slot is reused
  CHECK(eng.time_step() == doctest::Approx(dt0 / 4));
  eng.run(10);
  CHECK(eng.store().velocity[c].norm() == 0.0); // no contact, no gravity
  CHECK(eng.added_mass() == doctest::Approx(m0 + eng.store().mass[c]));
}

TEST_CASE("relocating a particle ends its contacts, also without breakage") {
  engine eng({test_material()}, options(0.5, 0.5, 0.05));
  const auto a =
      eng.add_particle({.position = {-radius, 0, 0}, .velocity = {0.5, 0, 0}, .radius = radius});
  eng.add_particle({.position = {radius, 0, 0}, .velocity = {-0.5, 0, 0}, .radius = radius});
  eng.run(20);
  REQUIRE(eng.contacts() == 1);
  const auto open = eng.dissipated();
  eng.relocate(a, {-0.1, 0, 0}, vec3::Zero(), vec3::Zero());
  CHECK(eng.contacts() == 0);
  CHECK(eng.dissipated().normal == doctest::Approx(open.normal)); // moved from open to ended
}

TEST_CASE("a contact that begins overlapped starts from its overlap (placement, SPEC §9)") {
  // Two spheres at rest inserted between steps (as fragments are) 1 mm into each other and into
  // a plate: with the baseline no force acts, so they stay at rest; without it the overlap
  // repels them. An approach from the baseline loads the contact like a fresh one: a sphere
  // pushed 1 mm deeper into the plate starting from a baseline of 1 mm feels the Hertz force of
  // 1 mm, (4/3) E* √R δ^(3/2).
  for (const bool baseline : {true, false}) {
    auto o = options(0.5, 0.5, 0.05);
    o.overlap_baseline = baseline;
    engine eng({test_material()}, o);
    eng.add_body(plane_body({0, 0, 0}, {0, 0, 1}, 0.5, 0.5));
    eng.add_particle({.position = {1, 1, 1}, .radius = radius}); // far away
    eng.step(); // the initial configuration: its overlaps would be real contacts
    eng.add_particle({.position = {0, 0, radius - 1e-3}, .radius = radius});
    eng.add_particle({.position = {0, 0, 3 * radius - 2e-3}, .radius = radius});
    eng.run(5);
    CHECK(eng.contacts() == 2);
    if (baseline) {
      CHECK(eng.kinetic_energy() == 0.0);
      CHECK(eng.stored_energy() == 0.0);
    } else {
      CHECK(eng.kinetic_energy() > 1e-6);
    }
  }
  auto o = options(0.5, 0.0, 0.05);
  engine eng({test_material()}, o);
  eng.add_body(plane_body({0, 0, 0}, {0, 0, 1}, 1.0, 0.0));
  eng.add_particle({.position = {1, 1, 1}, .radius = radius});
  eng.step();
  const auto id = eng.add_particle({.position = {0, 0, radius - 1e-3}, .radius = radius});
  eng.run(1);
  eng.store().position[id].z() -= 1e-3; // 1 mm deeper, at rest
  eng.step();
  const double hertz = 4.0 / 3.0 * e_star * std::sqrt(radius) * std::pow(1e-3, 1.5);
  CHECK(eng.store().force[id].z() == doctest::Approx(hertz).epsilon(0.02)); // moved during a step
}

TEST_CASE("the overlaps of the initial configuration are real contacts from the first kick on") {
  // Two spheres at rest, 1 µm into each other, no gravity (a bed read from a data file). One
  // step of velocity Verlet with the law of SPEC §13 by hand: F(0) = (4/3) E* √R* δ0^(3/2),
  // R* = R/2, m* = m/2; each sphere gets v½ = F(0)/m dt/2 apart, so δ1 = δ0 − 2 v½ dt; then
  // F(dt) = (4/3) E* √R* δ1^(3/2) + 2 √(5/6) β √(S_n m*) 2 v½ (β < 0: damping against the
  // separation), S_n = 2 E* √(R* δ1), and v(dt) = v½ + F(dt)/m dt/2. Without F(0) the first
  // kick would give about half of that; with the placement baseline, nothing. With breakage the
  // model is told of the contact once (at F(0), not again in the first step). Steps of an empty
  // engine do not count: the first particles are the initial configuration.
  for (const int variant : {0, 1, 2}) {
    CAPTURE(variant);
    const bool breakage = variant == 1;
    engine eng({test_material()}, options(0.5, 0.5, 0.05));
    if (breakage)
      eng.enable_breakage({weak_ore(1e12)}, {.seed = 1}); // never breaks
    if (variant == 2)
      eng.step();
    const double overlap = 1e-6;
    const auto a = eng.add_particle({.position = {-radius + overlap / 2, 0, 0}, .radius = radius});
    const auto b = eng.add_particle({.position = {radius - overlap / 2, 0, 0}, .radius = radius});
    const double dt = eng.time_step(), m = eng.store().mass[a];
    eng.step();
    const double r_star = radius / 2, log_e = std::log(0.5);
    const double beta = log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
    const auto hertz = [&](double d) {
      return 4.0 / 3.0 * e_star * std::sqrt(r_star) * d * std::sqrt(d);
    };
    const double v_half = hertz(overlap) / m * dt / 2, d1 = overlap - 2 * v_half * dt;
    const double s_n = 2 * e_star * std::sqrt(r_star * d1);
    const double f1 =
        hertz(d1) + 2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(s_n * m / 2) * 2 * v_half;
    const double v = v_half + f1 / m * dt / 2;
    CHECK(std::abs(eng.store().velocity[a].x() / -v - 1.0) < 1e-10); // relative: v is ~1e-5 m/s
    CHECK(std::abs(eng.store().velocity[b].x() / v - 1.0) < 1e-10);
    eng.run(2);
    CHECK(eng.contacts() == 1);
    if (breakage)
      for (const auto id : {a, b})
        CHECK(eng.store().state[id].contacts == 1);
  }
}

TEST_CASE("two spheres squeezed by a piston gather E_comp = ∫F dδ_i (SPEC §10)") {
  // A column floor – A – B – piston, loaded slowly: every contact carries the same force F and,
  // Hertz, δ = a F^(2/3) with a = (3/(4 E* √R*))^(2/3); a travel T = 2 δ_wall + δ_pair gives
  // F = (T/(2 a_wall + a_pair))^(3/2). Each sphere takes the whole overlap of its wall contact
  // and half of the pair's (equal materials), so E_comp = ∫F dδ_i = (2/5) F (δ_wall + δ_pair/2).
  // A and B are 600 ids apart, so the pair crosses the force loop's blocks of 512.
  const auto ore = weak_ore(1e12); // never breaks
  auto o = options(0.5, 0.5, 0.05);
  o.block_size = 512;
  engine eng({test_material()}, o);
  eng.enable_breakage({ore}, {.seed = 1});
  const double travel = 2.6e-4, speed = 0.01; // m, m/s
  eng.add_body(plane_body({0, 0, 0}, {0, 0, 1}, 0.5, 0.5));
  auto piston = plane_body({0, 0, 4 * radius}, {0, 0, -1}, 0.5, 0.5);
  piston.wall.velocity = {0, 0, -speed};
  piston.wall.travel = travel;
  eng.add_body(piston);
  const auto a = eng.add_particle({.position = {0, 0, radius}, .radius = radius});
  for (int k = 0; k < 599; ++k) // at rest, far apart
    eng.add_particle({.position = {1.0 + 0.02 * k, 0, 0}, .radius = radius});
  const auto b = eng.add_particle({.position = {0, 0, 3 * radius}, .radius = radius});
  REQUIRE(b == 600);
  while (eng.time() < travel / speed)
    eng.step();
  const auto compliance = [&](double r_star) {
    return std::pow(3.0 / (4.0 * e_star * std::sqrt(r_star)), 2.0 / 3.0);
  };
  const double a_wall = compliance(radius), a_pair = compliance(radius / 2);
  const double force = std::pow(travel / (2 * a_wall + a_pair), 1.5);
  const double expected = 0.4 * std::pow(force, 5.0 / 3.0) * (a_wall + a_pair / 2);
  for (const auto id : {a, b}) {
    CAPTURE(id);
    CHECK(eng.store().state[id].contacts == 2);
    CHECK(eng.store().state[id].compression_energy == doctest::Approx(expected).epsilon(0.02));
  }
}

TEST_CASE("a sphere under a swinging plate: a stroke ends when it unloads (SPEC §10, §4)") {
  // A floor z = 0 and a plate above, normal −z, swinging about the y axis through a pivot L
  // away: θ = −A cos 2πft, so over the sphere (x = 0) the plate is at 2R − 2δ_p − LA(1 − cos 2πft)
  // and each of the two contacts is at δ_p + (LA/2)(1 − cos 2πft), slowly (f far below the
  // sphere's own frequency). Each loading half-cycle puts the Hertz work
  // 2·(8/15) E* √R [(δ_p + LA)^(5/2) − δ_p^(5/2)] into E_comp. With stroke_end unloading each
  // stroke ends on the way back and damages the sphere by its E_comp; with contacts (the sphere
  // never leaves its two contacts) E_comp sums every stroke and nothing damages it.
  const double L = 0.1, A = 1e-3, f = 10.0, preload = 2e-5;
  const double stroke = 2.0 * 8.0 / 15.0 * e_star * std::sqrt(radius) *
                        (std::pow(preload + L * A, 2.5) - std::pow(preload, 2.5));
  const int cycles = 4;
  for (const auto end : {dembreak::compression::stroke_end::unloading,
                         dembreak::compression::stroke_end::contacts}) {
    CAPTURE(int(end));
    engine eng({test_material()}, options(0.3, 0.5, 0.05));
    eng.enable_breakage({weak_ore(1e12)}, {.seed = 1, .stroke_end = end}); // never breaks
    eng.add_body(plane_body({0, 0, 0}, {0, 0, 1}, 0.3, 0.5));
    const double top = 2 * radius - 2 * preload - L * A;
    auto plate = plane_body({0, 0, top}, {0, 0, -1}, 0.3, 0.5);
    plate.motion.type = dembreak::host::motion::kind::swing;
    plate.motion.pivot = {-L, 0, top};
    plate.motion.axis = {0, 1, 0};
    plate.motion.amplitude = A, plate.motion.frequency = f;
    plate.motion.phase = -std::numbers::pi / 2.0;
    eng.add_body(plate);
    const auto id = eng.add_particle({.position = {0, 0, radius}, .radius = radius});
    const double ef = eng.store().state[id].fracture_energy;
    const double mass = eng.store().mass[id];
    double peak = 0.0; // the largest E_comp seen
    while (eng.time() < cycles / f) {
      eng.step();
      peak = std::max(peak, eng.store().state[id].compression_energy);
      REQUIRE(eng.store().state[id].contacts == 2);
    }
    const auto& damages = eng.model()->log().damages;
    if (end == dembreak::compression::stroke_end::contacts) {
      CHECK(damages.empty());
      CHECK(peak == doctest::Approx(cycles * stroke).epsilon(0.02));
      continue;
    }
    CHECK(peak == doctest::Approx(stroke).epsilon(0.02));
    // One stroke end per cycle, and a few of the sphere's first vibrations (its contacts start
    // at rest with the preload), each under 5 % of a stroke.
    int strokes = 0;
    double before = ef; // J/kg, Ef before each stroke's damage
    for (const auto& d : damages) {
      const double e_comp = d.ratio * before * mass; // x = E_comp/(Ef m)
      CAPTURE(e_comp / stroke);
      CHECK((e_comp < 0.05 * stroke || e_comp == doctest::Approx(stroke).epsilon(0.02)));
      strokes += e_comp > 0.5 * stroke ? 1 : 0;
      CHECK(d.fracture_energy == doctest::Approx(before * (1.0 - d.damage)).epsilon(1e-12));
      before = d.fracture_energy;
    }
    CHECK(strokes == cycles);
  }
}

TEST_CASE("breakage conserves mass exactly and carries the momentum to the fragments") {
  // Each particle receives E_ef/m = (1 − e²)·v²/2 = 1350 J/kg > the largest Ef (4 E50 = 1164 J/kg).
  const auto ore = weak_ore(60.0);
  engine_options o = options(0.5, 0.0, 0.05);
  engine eng({engine_material(ore)}, o);
  eng.enable_breakage({ore}, {.seed = 7, .min_size = 0.005});
  const double r = 0.01, v = 60.0, side = 0.7; // m, m/s head-on, m/s common sideways
  eng.add_particle({.position = {-r - 1e-5, 0, 0}, .velocity = {v, side, 0}, .radius = r});
  eng.add_particle({.position = {r + 1e-5, 0, 0}, .velocity = {-v, side, 0}, .radius = r});
  const double m0 = eng.added_mass();
  std::size_t steps = 0;
  while (eng.broken() == 0 && steps < 200000) {
    eng.step();
    ++steps;
  }
  REQUIRE(eng.broken() == 2);
  // Just after the break: fragments move with their parent (ω = 0: no friction, head-on), so
  // each has the common sideways velocity.
  REQUIRE(eng.store().count() > 2);
  for (std::size_t k = 0; k < eng.store().slots(); ++k)
    if (eng.store().alive[k])
      CHECK(eng.store().velocity[k][1] == doctest::Approx(side).epsilon(1e-12));
  eng.run(3000); // fragments push their siblings apart, some break again
  const auto t = eng.model()->ledger().totals();
  MESSAGE(eng.broken(), " broken, ", eng.store().count(), " fragments; of the mass: fines ",
          t.banked / m0, ", lost ", t.lost / m0);
  CHECK(std::abs(eng.particle_mass() + t.banked + t.lost - m0) <= 1e-12 * m0);
  // Momentum: what is in the particles is what entered minus what left (broken parents carry
  // theirs out, fragments bring it back in); internal forces cancel pairwise.
  const auto& s = eng.store();
  const vec3 balance = eng.momentum() - (s.inserted.momentum - s.removed.momentum);
  CHECK(balance.norm() <= 1e-12 * m0 * v);
  CHECK(s.inserted.mass - s.removed.mass == doctest::Approx(eng.particle_mass()).epsilon(1e-12));
  // Every contact end reached the model: no particle believes it is still in contact.
  eng.run(20000);
  std::size_t open = 0;
  for (std::size_t k = 0; k < eng.store().slots(); ++k)
    open += eng.store().alive[k] ? eng.store().state[k].contacts : 0;
  CHECK(open == 2 * eng.contacts());
  // The step follows the smallest fragment.
  double r_min = 1.0;
  for (std::size_t k = 0; k < eng.store().slots(); ++k)
    if (eng.store().alive[k])
      r_min = std::min(r_min, eng.store().radius[k]);
  CHECK(eng.time_step() ==
        doctest::Approx(0.05 * contact_law::rayleigh_time(
                                   r_min, *ore.density,
                                   {ore.elastic->youngs_modulus, ore.elastic->poisson_ratio})));
}

namespace {

/// A 10×10×10 jittered lattice of weak ore falling into a box, breaking on the floor; with
/// block_size 0, 10×10×15 particles in the engine's automatic blocks (two, cut at equal work).
std::vector<vec3> falling_bed(int threads, std::size_t block_size,
                              std::vector<double> thread_weights = {}) {
  const auto ore = weak_ore(30.0);
  engine_options o;
  o.restitution = 0.5;
  o.friction = 0.5;
  o.rayleigh_fraction = 0.1;
  o.threads = threads;
  o.block_size = block_size;
  o.thread_weights = std::move(thread_weights);
  engine eng({engine_material(ore)}, o);
  eng.enable_breakage({ore}, {.seed = 3, .min_size = 0.004});
  const double r = 0.005, side = 0.12;
  const auto wall = [&](vec3 point, vec3 n) {
    body b;
    b.wall.point = point;
    b.wall.normal = n;
    eng.add_body(b);
  };
  wall({0, 0, 0}, {0, 0, 1});
  wall({0, 0, 0}, {1, 0, 0});
  wall({side, 0, 0}, {-1, 0, 0});
  wall({0, 0, 0}, {0, 1, 0});
  wall({0, side, 0}, {0, -1, 0});
  for (int k = 0; k < (block_size == 0 ? 1500 : 1000); ++k) {
    const vec3 x(0.011 * (k % 10) + 0.008, 0.011 * (k / 10 % 10) + 0.008,
                 0.011 * (k / 100) + 0.006);
    const vec3 jitter(std::sin(12.9 * k), std::sin(78.2 * k), std::sin(37.7 * k));
    eng.add_particle({.position = x + 0.0005 * jitter, .velocity = {0, 0, -8.0}, .radius = r});
  }
  eng.run(3000);
  CHECK(eng.broken() > 0);
  std::vector<vec3> state;
  for (std::size_t k = 0; k < eng.store().slots(); ++k)
    if (eng.store().alive[k]) {
      state.push_back(eng.store().position[k]);
      state.push_back(eng.store().velocity[k]);
      state.push_back(eng.store().angular_velocity[k]);
    }
  const auto d = eng.dissipated();
  state.emplace_back(d.normal, d.tangential, double(eng.broken()));
  return state;
}

} // namespace

TEST_CASE("1, 2 and 3 threads give bit-identical results (with breakage)") {
  // Blocks of 256 ids (four: pairs within and across blocks) and the automatic ones (two); the
  // threads' blocks split by their measured speeds (balance.hpp) and by fixed weights: of four
  // blocks, thread 0 gets three, or thread 1 three, or thread 2 two; of two blocks, 1 + 1 and,
  // with {1, 1, 4}, both to thread 2 (threads without blocks).
  const std::vector<std::pair<int, std::vector<double>>> runs = {
      {2, {}}, {3, {}}, {2, {3.0, 1.0}}, {2, {1.0, 3.0}}, {3, {1.0, 1.0, 4.0}}};
  for (const std::size_t block_size : {std::size_t{256}, std::size_t{0}}) {
    CAPTURE(block_size);
    const auto one = falling_bed(1, block_size);
    for (const auto& run : runs) { // not a structured binding: CAPTURE's lambda (clang 14)
      const int threads = run.first;
      const auto& weights = run.second;
      CAPTURE(threads);
      CAPTURE(weights.size());
      const auto other = falling_bed(threads, block_size, weights);
      REQUIRE(one.size() == other.size());
      CHECK(std::memcmp(one.data(), other.data(), one.size() * sizeof(vec3)) == 0);
    }
  }
}

TEST_CASE("thread_weights: one per thread, finite and > 0") {
  engine_options o;
  o.threads = 2;
  o.thread_weights = {1.0};
  CHECK_THROWS_WITH_AS(
      engine({test_material()}, o),
      "minidem: thread_weights has 1 values for 2 threads (one per thread, or none)",
      std::invalid_argument);
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    o.thread_weights = {1.0, bad};
    CHECK_THROWS_AS(engine({test_material()}, o), std::invalid_argument);
  }
  o.thread_weights = {2.0, 1.0};
  CHECK_NOTHROW(engine({test_material()}, o));
}

TEST_CASE(
    "free particles follow the velocity-Verlet path from the first step on, 1 and 2 threads") {
  // Velocity Verlet is exact for a constant force: after n steps (t = n dt) v = v0 + g t and
  // x = x0 + v0 t + g t²/2, also for particles inserted between steps (their force is their
  // weight until it is evaluated, which is also what F(0) gives these particles; the test above
  // covers F(0) with contacts). Without a force for the first kick v is off by g dt/2; a step
  // that skipped the first kick and drift (as once happened when the blocks were not yet built)
  // is off by v0 dt.
  for (const int threads : {1, 2}) {
    auto o = options(0.5, 0.5, 0.05, threads);
    o.gravity = {0.0, 0.0, -9.81};
    engine eng({test_material()}, o);
    const vec3 v0(0.3, -0.2, 1.5);
    const auto start = [](std::size_t k) {
      return vec3(0.03 * double(k % 50), 0.03 * double(k / 50), 0.0);
    };
    for (std::size_t k = 0; k < 2500; ++k) // more than one block of the force loop, far apart
      eng.add_particle({.position = start(k), .velocity = v0, .radius = radius});
    const double dt = eng.time_step();
    const auto exact = [&](const vec3& x0, double t) {
      return std::pair{vec3(x0 + v0 * t + 0.5 * o.gravity * t * t), vec3(v0 + o.gravity * t)};
    };
    const auto check = [&](std::size_t k, const vec3& x0, double t) {
      CAPTURE(k);
      const auto [x, v] = exact(x0, t);
      CHECK((eng.store().position[k] - x).norm() < 1e-15);
      CHECK((eng.store().velocity[k] - v).norm() < 1e-14);
    };
    eng.step();
    const vec3 later_start(0.0, 0.0, 1.0);
    const auto later =
        eng.add_particle({.position = later_start, .velocity = v0, .radius = radius});
    for (const std::size_t k : {std::size_t{0}, std::size_t{1249}, std::size_t{2499}})
      check(k, start(k), dt);
    eng.run(2);
    for (const std::size_t k : {std::size_t{0}, std::size_t{1249}, std::size_t{2499}})
      check(k, start(k), 3 * dt);
    check(later, later_start, 2 * dt);
  }
}
