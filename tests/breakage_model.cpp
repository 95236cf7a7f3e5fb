// Tests of breakage_model.hpp (SPEC §3, §9–11): ledger, momentum, placement, reproducibility,
// the IV.2 pellet drops against an exact computation, compression breakage, bad input.
#include <dembreak/breakage_model.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include "reference/pellets_values.hpp"
#include "reference/stroke_values.hpp"
#include "reference_materials.hpp"
#include "vector_store.hpp"

using namespace dembreak;
using test::copper_ore;
using test::pellet;
using test::vector_store;
using model_type = breakage_model<vector_store>;
using event = model_type::event;

namespace {

constexpr double k_steel = 236e9;
constexpr double density = 2700.0;

event against_steel(std::size_t id, double e_norm, double e_tang = 0.0,
                    Eigen::Vector3d normal = {0, 0, 1}) {
  return {.first = contact_body<std::size_t>::particle(id),
          .second = contact_body<std::size_t>::geometry(k_steel),
          .e_norm = e_norm,
          .e_tang = e_tang,
          .normal = normal};
}

/// A host's closer for particles whose open contacts are `n` contacts with steel plates.
struct plates_closer {
  std::size_t n = 2;
  bool close(std::span<const std::size_t> ids, contact_sink<std::size_t> sink) const {
    for (const auto i : ids)
      for (std::size_t k = 0; k < n; ++k)
        sink(against_steel(i, 0.0));
    return !ids.empty();
  }
};

/// A contact end against steel dissipating `ratio` times particle id's capacity Ef·m_p.
void hit(model_type& model, vector_store& s, std::size_t id, double ratio) {
  const auto& p = s.particles[id];
  model.on_contact_end(s, against_steel(id, ratio * p.mass * p.state.fracture_energy));
}

/// A store of n particles of random sizes, positions, velocities and spins, two materials.
vector_store random_store(model_type& model, std::size_t n, std::uint64_t seed) {
  vector_store s;
  random::stream rng(seed, 0, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t m = rng.uniform() < 0.5 ? 0 : 1;
    const auto id = s.add(2e-3 + 30e-3 * rng.uniform(), m == 0 ? density : 4000.0, m);
    auto& p = s.particles[id];
    p.position = Eigen::Vector3d(rng.uniform(), rng.uniform(), rng.uniform());
    p.velocity = Eigen::Vector3d(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform()) * 10;
    p.angular_velocity = Eigen::Vector3d(rng.uniform(), rng.uniform() - 0.5, 0.2) * 300;
    model.on_particle_created(s, id, 1000 + i);
  }
  return s;
}

/// The fragments of the store as comparable rows (uid, diameter, position, velocity, Ef).
std::vector<std::vector<double>> fragments_of(const vector_store& s) {
  std::vector<std::vector<double>> rows;
  for (const auto& p : s.particles)
    if (p.alive && p.parent != ~std::size_t{0})
      rows.push_back({double(p.state.uid), p.diameter, p.position.x(), p.position.y(),
                      p.position.z(), p.velocity.x(), p.velocity.y(), p.velocity.z(),
                      p.state.fracture_energy, double(p.state.sibling_group)});
  std::sort(rows.begin(), rows.end());
  return rows;
}

} // namespace

TEST_CASE("property: 1e5 random contact ends — ledger, momentum, containment, no NaN") {
  // 1e5 contact ends in rounds of 20000, each round followed by apply_pending.
  // Impacts of random energies on random particles of two materials, to_finest and fines_bank.
  model_type model({copper_ore(), pellet()},
                   {.seed = 5, .family_table = {.families = 30}, .min_size = 1e-3});
  auto s = random_store(model, 20000, 1);
  random::stream rng(2, 0, 0);
  std::size_t breakages = 0;
  std::size_t events = 0;
  double worst_mass = 0.0;
  double worst_momentum = 0.0;
  while (events < 100000) {
    const std::size_t live = s.particles.size();
    for (std::size_t k = 0; k < 20000;) { // 20000 contact ends per round
      const auto id = static_cast<std::size_t>(rng.uniform() * double(live));
      if (!s.particles[id].alive || s.particles[id].state.pending)
        continue;
      const double capacity = s.particles[id].mass * s.particles[id].state.fracture_energy;
      const Eigen::Vector3d normal =
          Eigen::Vector3d(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5)
              .normalized();
      model.on_contact_end(s, against_steel(id, 2.0 * capacity * rng.uniform(),
                                            0.5 * capacity * rng.uniform(), normal));
      ++k;
      ++events;
    }
    const std::size_t before = s.particles.size();
    breakages += model.apply_pending(s);
    // Check every new fragment against its parent.
    std::vector<Eigen::Vector3d> momentum(before, Eigen::Vector3d::Zero());
    std::vector<double> fragment_mass(before, 0.0);
    for (std::size_t j = before; j < s.particles.size(); ++j) {
      const auto& f = s.particles[j];
      const auto& p = s.particles[f.parent];
      REQUIRE(std::isfinite(f.position.norm() + f.velocity.norm() + f.state.fracture_energy));
      REQUIRE(f.state.fracture_energy > 0.0);
      const double bound = std::max(0.0, 0.5 * (p.diameter - f.diameter));
      REQUIRE((f.position - p.position).norm() <= bound * (1 + 1e-12) + 1e-15);
      momentum[f.parent] += f.mass * f.velocity;
      fragment_mass[f.parent] += f.mass;
    }
    for (std::size_t i = 0; i < before; ++i) {
      if (fragment_mass[i] == 0.0)
        continue;
      const auto& p = s.particles[i];
      // Σ m_j v_j = (Σ m_j)·v_p exactly when mass is kept: compare with the fragments' mass.
      const Eigen::Vector3d expected = fragment_mass[i] * p.velocity;
      worst_momentum = std::max(worst_momentum, (momentum[i] - expected).norm() / expected.norm());
    }
  }
  for (const auto& b : model.log().breakages)
    worst_mass = std::max(worst_mass, b.mass_error);
  CHECK(breakages > 10000);
  CHECK(worst_mass <= 1e-12);
  CHECK(worst_momentum <= 1e-12);
  const auto t = model.ledger().totals();
  CHECK(model.ledger().events() == breakages);
  CHECK(std::abs(t.parent - t.fragments - t.banked - t.lost) <= 1e-12 * t.parent);
  // The store agrees with the ledger: removed parents and inserted fragments.
  mass_balance::exact_sum removed, inserted;
  for (const auto& p : s.particles) {
    if (!p.alive)
      removed.add(p.mass);
    if (p.parent != ~std::size_t{0})
      inserted.add(p.mass);
  }
  CHECK(std::abs(removed.value() - t.parent) <= 1e-12 * t.parent);
  CHECK(std::abs(inserted.value() - t.fragments) <= 1e-12 * t.parent);
}

TEST_CASE("IV.2 pellet drops: cumulative broken fraction within 3 binomial sd of the exact value") {
  // 2000 pellets per height, the same specific energy (1 − 0.39²)·g·h at each impact, against
  // steel; fragments leave the test. Expected values: tests/reference/pellets_reference.py.
  constexpr std::size_t n = 2000;
  for (const auto& ref : reference::pellet_drops) {
    CAPTURE(ref.height);
    model_type model({pellet()}, {.seed = 8, .family_table = {.families = 10}});
    vector_store s;
    for (std::size_t i = 0; i < n; ++i)
      model.on_particle_created(s, s.add(10.6e-3, 4000.0), i + 1);
    std::size_t broken = 0;
    for (int impact = 0; impact < 10; ++impact) {
      for (std::size_t i = 0; i < n; ++i)
        if (s.particles[i].alive)
          model.on_contact_end(s, against_steel(i, ref.specific_energy * s.particles[i].mass));
      broken += model.apply_pending(s);
      const double p = ref.broken[impact];
      CAPTURE(impact);
      CHECK(std::abs(double(broken) / n - p) <= 3.0 * std::sqrt(p * (1 - p) / n));
    }
  }
}

TEST_CASE("compression: breaks when ∫F dδ_i reaches Ef·m_p and not before; no damage meanwhile") {
  model_type model({copper_ore()}, {.seed = 3, .family_table = {.families = 10}});
  vector_store s;
  const auto id = s.add(20e-3, density);
  model.on_particle_created(s, id, 77);
  const double ef = s.particles[id].state.fracture_energy;
  const double capacity = ef * s.particles[id].mass;
  const auto plate = contact_body<std::size_t>::geometry(k_steel);
  const event top{.first = contact_body<std::size_t>::particle(id), .second = plate};
  model.on_contact_begin(s, top);
  model.on_contact_begin(s, top);
  REQUIRE(model.compression_share(s, id, plate) == 1.0); // the whole overlap against geometry
  // Both plates close in by dδ per step on a Hertz sphere: F = (4/3)·E*·√R·δ^(3/2).
  const double e_star = 1.0 / (1.0 / copper_ore().elastic->stiffness() + 1.0 / k_steel);
  const double radius = 10e-3;
  const double step = 1e-7;
  double delta = 0.0;
  double work = 0.0; // Σ F·dδ over both contacts, computed here independently
  int steps = 0;
  while (model.pending() == 0) {
    REQUIRE(steps < 1000000);
    delta += step;
    const double force = 4.0 / 3.0 * e_star * std::sqrt(radius) * std::pow(delta, 1.5);
    const double w = 2.0 * compression::work(force, step);
    const bool crossed = work + w >= capacity;
    model.on_compression(s, id, w);
    CHECK(model.pending() == (crossed ? 1u : 0u));
    work += w;
    CHECK(s.particles[id].state.fracture_energy == ef); // no damage while the contacts last
    ++steps;
  }
  CHECK(s.particles[id].state.compression_energy == doctest::Approx(work).epsilon(1e-12));
  model.on_compression(s, id, 1.0); // queued: nothing more is added
  CHECK(s.particles[id].state.compression_energy == doctest::Approx(work).epsilon(1e-12));
  // The host's closer ends the two plate contacts; the deeper one gives the fragments' plane.
  struct closer {
    std::size_t id;
    int rounds = 0;
    bool close(std::span<const std::size_t> ids, contact_sink<std::size_t> sink) {
      ++rounds;
      for (const auto i : ids) {
        CHECK(i == id);
        sink({.first = contact_body<std::size_t>::particle(i),
              .second = contact_body<std::size_t>::geometry(k_steel),
              .normal = {1, 0, 0},
              .overlap = 1e-6});
        sink({.first = contact_body<std::size_t>::particle(i),
              .second = contact_body<std::size_t>::geometry(k_steel),
              .normal = {0, 1, 0},
              .overlap = 2e-6});
      }
      return !ids.empty();
    }
  } c{id};
  const auto& plan = model.break_pending(s, c);
  CHECK(c.rounds == 2); // the parent's contacts, then an empty round
  REQUIRE(plan.removals.size() == 1);
  CHECK(plan.removals[0] == id);
  REQUIRE_FALSE(plan.fragments.empty());
  for (const auto& f : plan.fragments) {
    CHECK(f.parent == id);
    CHECK(f.parent_uid == 77u);
  }
  // The largest fragments (the first packing.in_plane = 3 placed) lie in the plane through the
  // parent's centre ⟂ the deepest contact's normal, (0, 1, 0), not ⟂ the other's (1, 0, 0).
  const std::size_t in_plane = std::min<std::size_t>(plan.fragments.size(), 3);
  for (std::size_t k = 0; k < in_plane; ++k)
    CHECK(std::abs(plan.fragments[k].position.y() - s.particles[id].position.y()) <= 1e-12);
  if (in_plane >= 2) // and they do not all lie in the other plane
    CHECK(std::max(std::abs(plan.fragments[0].position.x() - s.particles[id].position.x()),
                   std::abs(plan.fragments[1].position.x() - s.particles[id].position.x())) > 1e-6);
  apply_plan(s, plan);
  REQUIRE(model.log().breakages.size() == 1);
  CHECK(model.log().breakages[0].rule == breakage_rule::compression);
  CHECK(model.log().breakages[0].e_ef == doctest::Approx(work).epsilon(1e-12));
  CHECK_FALSE(s.particles[id].alive);
}

TEST_CASE("compression::approach: the loaders' kinetic energy against analytic cases") {
  // A weight M at v on a particle that moves towards the anvil at u: it closes on the particle at
  // v − u and the particle on the anvil at u; K = ½ M v², whatever u.
  for (const double u : {0.0, 0.7, 1.5}) {
    compression::approach k;
    k.add_free(2.1, compression::closing_speed(-(3.0 - u)));
    k.add_prescribed(compression::closing_speed(-u));
    CHECK(k.kinetic_energy() == doctest::Approx(0.5 * 2.1 * 9.0).epsilon(1e-14));
  }
  // Two equal free loaders closing symmetrically at a each: their kinetic energy in their centre
  // of mass frame, 2 · ½ m a²; a receding contact (v_n > 0) brings nothing.
  compression::approach two;
  two.add_free(0.3, compression::closing_speed(-2.0));
  two.add_free(0.3, compression::closing_speed(-2.0));
  two.add_free(5.0, compression::closing_speed(+4.0));
  CHECK(two.kinetic_energy() == doctest::Approx(0.3 * 4.0).epsilon(1e-14));
  // Platens alone (prescribed motion): displacement-driven, K = 0.
  compression::approach platens;
  platens.add_prescribed(0.01);
  platens.add_prescribed(0.0);
  CHECK(platens.kinetic_energy() == 0.0);
}

TEST_CASE("compression, stressing_event: E_ef adds the loaders' approach; fragments get credit") {
  // A particle between a drop weight and an anvil: at the step its E_comp reaches Ef·m_p the
  // weight still brings K = ½ M v² (J). The default trigger breaks it then with E_ef = E_comp + K
  // (the event's energy); threshold with E_comp alone. The fragments share K by mass as a credit
  // that their next loading spends before any of it counts.
  for (const auto trigger :
       {compression::trigger::stressing_event, compression::trigger::threshold}) {
    CAPTURE(compression::name_of(trigger));
    model_type model({copper_ore()}, {.seed = 5, .min_size = 0.0, .compression_trigger = trigger});
    vector_store s;
    const auto id = s.add(20e-3, density);
    model.on_particle_created(s, id, 31);
    const double capacity = s.particles[id].state.fracture_energy * s.particles[id].mass;
    const auto plate = contact_body<std::size_t>::geometry(k_steel);
    const event e{.first = contact_body<std::size_t>::particle(id), .second = plate};
    model.on_contact_begin(s, e);
    model.on_contact_begin(s, e);
    const double k = 0.5 * 2.1 * 3.0 * 3.0; // a 2.1 kg weight still at 3 m/s
    // K given as a callable: the model asks for it only in the step the particle breaks, and
    // only if the trigger adds it.
    int asked = 0;
    const auto approach = [&] { return ++asked, k; };
    model.on_compression(s, id, 0.6 * capacity, approach);
    CHECK(model.pending() == 0u);
    CHECK(asked == 0);
    model.on_compression(s, id, 0.6 * capacity, approach);
    REQUIRE(model.pending() == 1u);
    CHECK(asked == (trigger == compression::trigger::stressing_event ? 1 : 0));
    struct closer {
      contact_body<std::size_t> plate;
      bool close(std::span<const std::size_t> ids, contact_sink<std::size_t> sink) {
        for (const auto i : ids)
          for (int n = 0; n < 2; ++n)
            sink({.first = contact_body<std::size_t>::particle(i), .second = plate});
        return !ids.empty();
      }
    } c{plate};
    const auto& plan = model.break_pending(s, c);
    const auto& r = model.log().breakages.at(0);
    const bool event = trigger == compression::trigger::stressing_event;
    CHECK(r.absorbed == doctest::Approx(1.2 * capacity).epsilon(1e-14));
    CHECK(r.capacity == doctest::Approx(capacity).epsilon(1e-14));
    CHECK(r.e_ef == doctest::Approx(1.2 * capacity + (event ? k : 0.0)).epsilon(1e-14));
    for (const auto& f : plan.fragments)
      CHECK(f.state.credit == doctest::Approx(event ? k : 0.0).epsilon(1e-14));
    if (!event)
      continue;
    // The largest fragment, loaded between two plates: in this first stroke it breaks at
    // Ef·m_p + credit, with E_ef less the credit; another one's credit expires with its stroke.
    apply_plan(s, plan);
    const auto f = s.particles.size() - plan.fragments.size();
    const double cap_f = s.particles[f].state.fracture_energy * s.particles[f].mass;
    const auto body = contact_body<std::size_t>::particle;
    for (const auto i : {f, f + 1})
      for (int n = 0; n < 2; ++n)
        model.on_contact_begin(s, {.first = body(i), .second = plate});
    model.on_compression(s, f, cap_f);
    CHECK(model.pending() == 0u);
    model.on_compression(s, f, 0.999 * k);
    CHECK(model.pending() == 0u);
    model.on_compression(s, f, 0.002 * k);
    REQUIRE(model.pending() == 1u);
    model.on_compression(s, f + 1, 0.5 * k);
    for (int n = 0; n < 2; ++n)
      model.on_contact_end(s, {.first = body(f + 1), .second = plate});
    CHECK(s.particles[f + 1].state.credit == 0.0);
    model.break_pending(s, c);
    const auto& g = model.log().breakages.at(1);
    CHECK(g.e_ef == doctest::Approx(cap_f + 0.001 * k).epsilon(1e-12));
    CHECK(g.capacity == doctest::Approx(cap_f + k).epsilon(1e-14));
  }
}

TEST_CASE("compression: on_compression writes one particle's state; nothing below 2 contacts") {
  // Two particles in contact, each also on a plate: the work given to one changes only its E_comp;
  // it is queued exactly when the sum reaches Ef·m_p, with E_ef the E_comp at that step.
  model_type model({copper_ore()}, {.seed = 3, .family_table = {.families = 10}});
  vector_store s;
  const auto a = s.add(20e-3, density), b = s.add(20e-3, density);
  model.on_particle_created(s, a, 11);
  model.on_particle_created(s, b, 12);
  const auto particle = contact_body<std::size_t>::particle;
  const auto plate = contact_body<std::size_t>::geometry(k_steel);
  CHECK(model.overlap_share(s, a, particle(b)) == 0.5); // equal materials (SPEC §10)
  CHECK(model.compression_share(s, a, particle(b)) == 0.5);
  CHECK(model.overlap_share(s, a, plate) == 1.0); // against geometry: the whole overlap
  model.on_compression(s, a, 1.0);                // no contact yet: nothing is added
  CHECK(s.particles[a].state.compression_energy == 0.0);
  model.on_contact_begin(s, {.first = particle(a), .second = particle(b)});
  model.on_contact_begin(s, {.first = particle(a), .second = plate});
  model.on_contact_begin(s, {.first = particle(b), .second = plate});
  const double capacity = s.particles[a].state.fracture_energy * s.particles[a].mass;
  model.on_compression(s, a, 0.75 * capacity);
  CHECK(s.particles[a].state.compression_energy == 0.75 * capacity);
  CHECK(s.particles[b].state.compression_energy == 0.0);
  CHECK(model.pending() == 0u);
  model.on_compression(s, a, 0.5 * capacity);
  CHECK(model.pending() == 1u);
  model.on_compression(s, a, 0.5 * capacity); // queued: nothing more is added, queued once
  CHECK(model.pending() == 1u);
  CHECK(s.particles[a].state.compression_energy == doctest::Approx(1.25 * capacity));
  // b loses its partner a and keeps one contact: its E_comp resets (§10).
  model.on_compression(s, b, 0.25 * s.particles[b].state.fracture_energy * s.particles[b].mass);
  CHECK(s.particles[b].state.compression_energy > 0.0);
  struct closer {
    bool close(std::span<const std::size_t> ids, contact_sink<std::size_t> sink) {
      for (const auto i : ids) {
        sink({.first = contact_body<std::size_t>::particle(i),
              .second = contact_body<std::size_t>::particle(i == 0 ? 1 : 0)});
        sink({.first = contact_body<std::size_t>::particle(i), .second = plate});
      }
      return !ids.empty();
    }
    contact_body<std::size_t> plate;
  } c{plate};
  model.apply_pending(s, c);
  REQUIRE(model.log().breakages.size() == 1);
  CHECK(model.log().breakages[0].rule == breakage_rule::compression);
  CHECK(model.log().breakages[0].e_ef == doctest::Approx(1.25 * capacity));
  CHECK(s.particles[b].state.contacts == 1u);
  CHECK(s.particles[b].state.compression_energy == 0.0);
}

TEST_CASE("compression, end_of_loading: breaks after the stroke with all its energy") {
  model_type model({copper_ore()}, {.seed = 3,
                                    .family_table = {.families = 10},
                                    .compression_trigger = compression::trigger::end_of_loading});
  vector_store s;
  const auto id = s.add(20e-3, density);
  model.on_particle_created(s, id, 77);
  const double capacity = s.particles[id].state.fracture_energy * s.particles[id].mass;
  event e{.first = contact_body<std::size_t>::particle(id),
          .second = contact_body<std::size_t>::geometry(k_steel),
          .normal = {0, 0, 1}};
  model.on_contact_begin(s, e);
  model.on_contact_begin(s, e);
  // Two contacts, each step a work of capacity/2: the threshold is reached in step 2; the stroke
  // goes on to step 5 (2.5 capacities), then a step without loading.
  for (int step = 1; step <= 5; ++step) {
    model.on_compression(s, id, capacity / 2);
    CHECK(model.pending() == 0); // still loading
  }
  model.on_compression(s, id, 0.0); // a step in which E_comp did not grow
  REQUIRE(model.pending() == 1);
  plates_closer plates{2};
  model.apply_pending(s, plates);
  REQUIRE(model.log().breakages.size() == 1);
  CHECK(model.log().breakages[0].rule == breakage_rule::compression);
  CHECK(model.log().breakages[0].e_ef == doctest::Approx(2.5 * capacity).epsilon(1e-14));
}

TEST_CASE("compression, end_of_loading: a stroke that ends by unloading breaks with its energy") {
  model_type model({copper_ore()}, {.seed = 3,
                                    .family_table = {.families = 10},
                                    .compression_trigger = compression::trigger::end_of_loading});
  vector_store s;
  const auto id = s.add(20e-3, density);
  model.on_particle_created(s, id, 79);
  const double capacity = s.particles[id].state.fracture_energy * s.particles[id].mass;
  const auto e = against_steel(id, 0.0);
  model.on_contact_begin(s, e);
  model.on_contact_begin(s, e);
  model.on_compression(s, id, 0.6 * capacity);
  model.on_compression(s, id, 0.9 * capacity); // past Ef·m_p, still loading
  CHECK(model.pending() == 0);
  model.on_contact_end(s, e); // back to one contact: the stroke is over
  REQUIRE(model.pending() == 1);
  CHECK(s.particles[id].state.compression_energy == 0.0);
  CHECK(s.particles[id].state.fracture_energy * s.particles[id].mass == capacity); // no damage
  plates_closer plate{1};
  model.apply_pending(s, plate);
  REQUIRE(model.log().breakages.size() == 1);
  CHECK(model.log().breakages[0].e_ef == doctest::Approx(1.5 * capacity).epsilon(1e-14));
}

TEST_CASE("compression energy resets at one contact; damage comes at the contact's end") {
  model_type model({copper_ore()}, {.seed = 3,
                                    .family_table = {.families = 10},
                                    .stroke_end = compression::stroke_end::contacts});
  vector_store s;
  const auto id = s.add(20e-3, density);
  model.on_particle_created(s, id, 78);
  const double ef = s.particles[id].state.fracture_energy;
  event e = against_steel(id, 0.0);
  model.on_contact_begin(s, e);
  model.on_compression(s, id, compression::work(10.0, 1e-6)); // one contact: no E_comp
  CHECK(s.particles[id].state.compression_energy == 0.0);
  model.on_contact_begin(s, e);
  model.on_compression(s, id, compression::work(10.0, 1e-6));
  CHECK(s.particles[id].state.compression_energy == doctest::Approx(1e-5));
  model.on_compression(s, id, compression::work(10.0, -1e-6)); // unloading adds nothing
  CHECK(s.particles[id].state.compression_energy == doctest::Approx(1e-5));
  e.e_norm = 0.3 * ef * s.particles[id].mass;
  model.on_contact_end(s, e);
  CHECK(s.particles[id].state.compression_energy == 0.0);
  const double d = damage::tavares({.gamma = 5.0}).solve(0.3);
  CHECK(s.particles[id].state.fracture_energy == doctest::Approx(ef * (1 - d)).epsilon(1e-14));
}

namespace {

/// A sphere between two steel plates, each closing on it to δ(t) = δ_a (1 − cos 2πt/T)/2, with
/// the Hertz force F = (4/3)·E*·√R·δ^(3/2) and no damping (tests/reference/stroke_reference.py).
struct squeeze {
  double e_star, root_r;
  double delta = 0.0;
  /// One step to overlap d: both contacts' loading and signed work (SPEC §10), with the force
  /// at the step's middle (the integral to O(Δδ²)).
  void to(model_type& model, vector_store& s, std::size_t id, double d) {
    const double f = 4.0 / 3.0 * e_star * root_r * std::pow(0.5 * (d + delta), 1.5);
    model.on_compression(s, id, 2.0 * compression::work(f, d - delta), 0.0,
                         2.0 * compression::net_work(f, d - delta));
    delta = d;
  }
};

struct broken_at {
  std::size_t id; // the particle
  int stroke;     // 1, 2, ...: the stroke it broke in
  double delta;   // m, the overlap then
};

/// Adds a particle of Ef = ref::ef0 to `s` and squeezes it in cycles of N steps between two
/// plates until it breaks, checking each stroke end on the way.
broken_at cycle_until_broken(model_type& model, vector_store& s) {
  namespace ref = reference::stroke;
  const auto id = s.add(ref::diameter, ref::density);
  model.on_particle_created(s, id, 81);
  s.particles[id].state.fracture_energy = ref::ef0;
  constexpr int steps = 20000; // per cycle
  const double e_star = 1.0 / (1.0 / copper_ore().elastic->stiffness() + 1.0 / ref::k_steel);
  squeeze plates{e_star, std::sqrt(0.5 * ref::diameter)};
  const auto plate = against_steel(id, 0.0);
  model.on_contact_begin(s, plate);
  model.on_contact_begin(s, plate);
  std::size_t ends = 0;
  for (int stroke = 1; stroke <= 40; ++stroke)
    for (int k = 1; k <= steps; ++k) {
      plates.to(model, s, id,
                ref::delta_a * 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * k / steps)));
      if (model.pending() > 0) {
        CHECK(k < steps / 2); // while loading
        return {id, stroke, plates.delta};
      }
      const auto& damages = model.log().damages;
      if (damages.size() == ends)
        continue;
      // A stroke ended: unloading, where U = the Hertz energy fell to f of its peak.
      CAPTURE(stroke);
      REQUIRE(damages.size() == ends + 1);
      REQUIRE(ends < std::size(ref::damages));
      CHECK(k > steps / 2);
      CHECK(plates.delta == doctest::Approx(ref::delta_end).epsilon(1e-3));
      const auto& expected = ref::damages[ends];
      CHECK(damages[ends].ratio == doctest::Approx(expected.x).epsilon(1e-3));
      CHECK(damages[ends].damage == doctest::Approx(expected.damage).epsilon(2e-3));
      CHECK(damages[ends].fracture_energy ==
            doctest::Approx(expected.fracture_energy).epsilon(2e-3));
      CHECK(s.particles[id].state.compression_energy == 0.0);
      ++ends;
    }
  return {id, 0, 0.0};
}

} // namespace

TEST_CASE("compression, stroke_end unloading: each stroke of a cyclic squeeze damages (SPEC §4)") {
  namespace ref = reference::stroke;
  model_type model({copper_ore()}, {.seed = 3,
                                    .family_table = {.families = 10},
                                    .stroke_end = compression::stroke_end::unloading,
                                    .stroke_unload_fraction = ref::fraction});
  vector_store s;
  const auto [id, stroke, delta] = cycle_until_broken(model, s);
  CHECK(stroke == ref::breaking_stroke);
  CHECK(model.log().damages.size() == std::size(ref::damages));
  CHECK(delta == doctest::Approx(ref::delta_break).epsilon(1e-3));
  // It breaks once the stroke's E_comp reaches its damaged capacity.
  plates_closer plates{2};
  model.apply_pending(s, plates);
  REQUIRE(model.log().breakages.size() == 1);
  const auto& b = model.log().breakages[0];
  CHECK(b.capacity ==
        doctest::Approx(std::end(ref::damages)[-1].fracture_energy * s.particles[id].mass)
            .epsilon(2e-3));
  CHECK(b.absorbed / b.capacity == doctest::Approx(1.0).epsilon(1e-3));
}

TEST_CASE("the default stroke rule is the one the validation label passes with") {
  // docs/stressing_events.md: unloading at f = 0.25 passes every row; f = 0.5 fails the piston
  // bed, contacts counts a choke-fed jaw's cycles again.
  const model_options defaults;
  CHECK(defaults.stroke_end == compression::stroke_end::unloading);
  CHECK(defaults.stroke_unload_fraction == 0.25);
}

TEST_CASE("compression, stroke_end contacts: the strokes of a cyclic squeeze add up, no damage") {
  namespace ref = reference::stroke;
  model_type model({copper_ore()}, {.seed = 3,
                                    .family_table = {.families = 10},
                                    .stroke_end = compression::stroke_end::contacts});
  vector_store s;
  const auto [id, stroke, delta] = cycle_until_broken(model, s);
  CHECK(stroke == ref::breaking_stroke_contacts);
  CHECK(delta == doctest::Approx(ref::delta_break_contacts).epsilon(1e-3));
  CHECK(model.log().damages.empty());
  CHECK(s.particles[id].state.fracture_energy == ref::ef0);
}

TEST_CASE("compression, stroke_end unloading: a stroke ending at one contact damages by E_comp") {
  for (const auto end : {compression::stroke_end::unloading, compression::stroke_end::contacts}) {
    CAPTURE(int(end));
    model_type model({copper_ore()},
                     {.seed = 3, .family_table = {.families = 10}, .stroke_end = end});
    vector_store s;
    const auto id = s.add(20e-3, density);
    model.on_particle_created(s, id, 82);
    const double ef = s.particles[id].state.fracture_energy;
    const double capacity = ef * s.particles[id].mass;
    const auto e = against_steel(id, 0.0);
    model.on_contact_begin(s, e);
    model.on_contact_begin(s, e);
    model.on_compression(s, id, 0.3 * capacity, 0.0, 0.3 * capacity);
    model.on_compression(s, id, 0.0, 0.0, -0.1 * capacity); // U 2/3 of its peak: not over
    CHECK(model.log().damages.empty());
    if (end == compression::stroke_end::unloading) {
      CHECK(s.particles[id].state.stroke_energy == doctest::Approx(0.2 * capacity).epsilon(1e-14));
      CHECK(s.particles[id].state.stroke_peak == doctest::Approx(0.3 * capacity).epsilon(1e-14));
    }
    model.on_contact_end(s, e); // back to one contact, dissipating nothing
    CHECK(s.particles[id].state.compression_energy == 0.0);
    CHECK(s.particles[id].state.stroke_energy == 0.0);
    CHECK(s.particles[id].state.stroke_peak == 0.0);
    if (end == compression::stroke_end::contacts) {
      CHECK(model.log().damages.empty());
      CHECK(s.particles[id].state.fracture_energy == ef);
    } else {
      REQUIRE(model.log().damages.size() == 1);
      CHECK(model.log().damages[0].ratio == doctest::Approx(0.3).epsilon(1e-14));
      const double d = damage::tavares({.gamma = 5.0}).solve(0.3);
      CHECK(s.particles[id].state.fracture_energy == doctest::Approx(ef * (1 - d)).epsilon(1e-14));
    }
    CHECK_THROWS_WITH_AS(model.on_compression(s, id, 0.0, 0.0, std::nan("")),
                         doctest::Contains("net compression work"), invalid_parameter);
  }
  CHECK_THROWS_WITH_AS(model_type({copper_ore()}, {.stroke_unload_fraction = 1.0}),
                       doctest::Contains("stroke_unload_fraction"), invalid_parameter);
}

TEST_CASE("energy split: ½ between equal particles, e against other bodies (SPEC §3)") {
  model_type model({copper_ore()}, {.seed = 4, .family_table = {.families = 10}});
  vector_store s;
  const auto a = s.add(20e-3, density);
  const auto b = s.add(20e-3, density);
  model.on_particle_created(s, a, 1);
  model.on_particle_created(s, b, 2);
  const double ef_a = s.particles[a].state.fracture_energy;
  const double ef_b = s.particles[b].state.fracture_energy;
  const double energy = 0.4 * std::min(ef_a, ef_b) * s.particles[a].mass; // J dissipated in all
  model.on_contact_end(s, {.first = contact_body<std::size_t>::particle(a),
                           .second = contact_body<std::size_t>::particle(b),
                           .e_norm = energy});
  REQUIRE(model.log().damages.size() == 2);
  CHECK(model.log().damages[0].ratio ==
        doctest::Approx(0.2 * std::min(ef_a, ef_b) / ef_a).epsilon(1e-14)); // ½ of the energy
  // Against a softer wall (k = k_p): e = ½·(k_steel + k_p)/k_steel.
  const double k_p = copper_ore().elastic->stiffness();
  model.on_contact_end(s, {.first = contact_body<std::size_t>::particle(b),
                           .second = contact_body<std::size_t>::geometry(k_p),
                           .e_norm = 1e-3});
  const double x = 1e-3 * 0.5 * (k_steel + k_p) / k_steel /
                   (model.log().damages[1].fracture_energy * s.particles[b].mass);
  CHECK(model.log().damages[2].ratio == doctest::Approx(x).epsilon(1e-14));
}

/// Two hits per particle (in order per particle) for the first n particles of a store.
std::vector<std::vector<event>> two_hits(const vector_store& s, std::size_t n) {
  std::vector<std::vector<event>> per(n);
  random::stream rng(6, 0, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 2; ++k)
      per[i].push_back(against_steel(i, 1.2 * s.particles[i].mass *
                                            s.particles[i].state.fracture_energy * rng.uniform()));
  return per;
}

TEST_CASE("reproducible: shuffled event order between particles gives bit-identical fragments") {
  constexpr std::size_t n = 500;
  std::vector<std::vector<double>> results[2];
  for (int run = 0; run < 2; ++run) {
    model_type model({copper_ore(), pellet()}, {.seed = 9, .family_table = {.families = 20}});
    auto s = random_store(model, n, 4);
    const auto per = two_hits(s, n);
    // Run 0: particle by particle. Run 1: a random interleaving keeping each particle's order.
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < n; ++i)
      order.insert(order.end(), 2, i);
    if (run == 1) {
      random::stream shuffle(7, 0, 0);
      std::shuffle(order.begin(), order.end(), shuffle);
    }
    std::vector<std::size_t> next(n, 0);
    for (auto i : order)
      model.on_contact_end(s, per[i][next[i]++]);
    model.apply_pending(s);
    results[run] = fragments_of(s);
  }
  CHECK(results[0].size() > 100);
  CHECK(results[0] == results[1]);
}

TEST_CASE("reproducible: events split over two model instances (two domains) match one") {
  constexpr std::size_t n = 400;
  model_type whole({copper_ore(), pellet()}, {.seed = 9, .family_table = {.families = 20}});
  auto s = random_store(whole, n, 4);
  const auto per = two_hits(s, n);
  for (std::size_t i = 0; i < n; ++i)
    for (const auto& e : per[i])
      whole.on_contact_end(s, e);
  whole.apply_pending(s);

  // The same particles, even ids in one domain, odd in the other, each with its own model.
  model_type even({copper_ore(), pellet()}, {.seed = 9, .family_table = {.families = 20}});
  model_type odd({copper_ore(), pellet()}, {.seed = 9, .family_table = {.families = 20}});
  auto split = random_store(even, n, 4); // the same particles and Ef (keyed by uid)
  for (std::size_t i = 0; i < n; ++i)
    for (const auto& e : per[i])
      (i % 2 ? odd : even).on_contact_end(split, e);
  even.apply_pending(split);
  odd.apply_pending(split);
  CHECK(fragments_of(s).size() > 100);
  CHECK(fragments_of(s) == fragments_of(split));
  const auto a = whole.ledger().totals();
  const auto b = even.ledger().totals();
  const auto c = odd.ledger().totals();
  CHECK(a.parent == doctest::Approx(b.parent + c.parent).epsilon(1e-15));
  CHECK(a.fragments == doctest::Approx(b.fragments + c.fragments).epsilon(1e-15));
}

TEST_CASE("siblings: scaled repulsion until a fragment overlaps no sibling (SPEC §9)") {
  model_type model({copper_ore()}, {.seed = 12, .family_table = {.families = 10}});
  vector_store s;
  const auto id = s.add(20e-3, density);
  model.on_particle_created(s, id, 5);
  hit(model, s, id, 50.0);
  model.apply_pending(s);
  REQUIRE(s.particles.size() > 3);
  // Fragments that overlap a sibling are in the parent's group, the others are free.
  std::vector<std::size_t> grouped;
  for (std::size_t j = 1; j < s.particles.size(); ++j) {
    bool overlaps = false;
    for (std::size_t k = 1; k < s.particles.size(); ++k)
      overlaps =
          overlaps || (k != j && (s.particles[j].position - s.particles[k].position).norm() <
                                     0.5 * (s.particles[j].diameter + s.particles[k].diameter));
    CHECK(s.particles[j].state.sibling_group == (overlaps ? 5u : 0u));
    if (overlaps)
      grouped.push_back(j);
  }
  REQUIRE(grouped.size() >= 2);
  const auto i = grouped[0];
  const auto j = grouped[1];
  CHECK(model.sibling_force_scale(s, i, j) == 0.2);
  CHECK(model.sibling_force_scale(s, i, 0) == 1.0);
  CHECK(model.is_sibling_contact(s, i, contact_body<std::size_t>::particle(j)));
  CHECK_FALSE(model.is_sibling_contact(s, i, contact_body<std::size_t>::geometry(k_steel)));
  // A ghost of a sibling on another domain is named by its material and group.
  CHECK(model.is_sibling_contact(s, i, contact_body<std::size_t>::remote(0, 5)));
  CHECK_FALSE(model.is_sibling_contact(s, i, contact_body<std::size_t>::remote(0, 6)));
  CHECK(model.compression_share(s, i, contact_body<std::size_t>::particle(j)) == 0.0);
  // The host reports the sibling contact i–j beginning and ending: once i has no open sibling
  // contact it is released.
  const event e{.first = contact_body<std::size_t>::particle(i),
                .second = contact_body<std::size_t>::particle(j)};
  model.on_contact_begin(s, e);
  CHECK(s.particles[i].state.sibling_contacts == 1);
  model.on_contact_end(s, e);
  CHECK(s.particles[i].state.sibling_group == 0);
  CHECK(model.sibling_force_scale(s, i, j) == 1.0);
  // The breakage record reports the largest sibling overlap and its Hertz energy.
  const auto& b = model.log().breakages.at(0);
  CHECK(b.max_sibling_overlap > 0.0);
  CHECK(b.sibling_energy > 0.0);
  CHECK(b.fragments == s.particles.size() - 1);
}

TEST_CASE("siblings: the model's test, not the force scale; their contact energy is no impact") {
  // With a coefficient of 1 the force is not scaled, but siblings are still siblings: the release
  // of their placement overlap neither damages nor breaks them (SPEC §9), unless asked to.
  for (const bool breaks : {false, true}) {
    model_type model({copper_ore()}, {.seed = 12,
                                      .family_table = {.families = 10},
                                      .sibling_coefficient = 1.0,
                                      .sibling_energy_breaks = breaks});
    vector_store s;
    const auto id = s.add(20e-3, density);
    model.on_particle_created(s, id, 5);
    hit(model, s, id, 50.0);
    model.apply_pending(s);
    std::vector<std::size_t> grouped;
    for (std::size_t j = 1; j < s.particles.size(); ++j)
      if (s.particles[j].state.sibling_group != 0)
        grouped.push_back(j);
    REQUIRE(grouped.size() >= 2);
    const auto i = grouped[0], j = grouped[1];
    const auto other = contact_body<std::size_t>::particle(j);
    CHECK(model.sibling_force_scale(s, i, j) == 1.0);
    CHECK(model.is_sibling_contact(s, i, other));
    CHECK(model.compression_share(s, i, other) == (breaks ? 0.5 : 0.0));
    const double ef = s.particles[i].state.fracture_energy;
    const event e{.first = contact_body<std::size_t>::particle(i),
                  .second = other,
                  .e_norm = 0.5 * ef * s.particles[i].mass};
    model.on_contact_begin(s, e);
    model.on_contact_end(s, e);
    CHECK((s.particles[i].state.fracture_energy < ef) == breaks);
  }
}

TEST_CASE("siblings: groups, largest overlap and stored energy match a pass over the fragments") {
  model_type model({copper_ore(), pellet()}, {.seed = 13, .family_table = {.families = 20}});
  auto s = random_store(model, 300, 7);
  for (std::size_t id = 0; id < 300; ++id)
    hit(model, s, id, 1.0 + 20.0 * double(id) / 300.0);
  model.apply_pending(s);
  std::vector<std::vector<std::size_t>> children(300);
  for (std::size_t j = 300; j < s.particles.size(); ++j)
    children.at(s.particles[j].parent).push_back(j);
  std::size_t grouped = 0, free = 0;
  for (const auto& b : model.log().breakages) {
    const auto parent = std::size_t(b.uid - 1000); // random_store's uids
    const auto& f = children.at(parent);
    const auto& elastic = *model.material_of(b.material).elastic;
    REQUIRE(f.size() == b.fragments);
    double max_overlap = 0.0, stored = 0.0;
    std::vector<bool> touches(f.size(), false);
    for (std::size_t a = 0; a < f.size(); ++a)
      for (std::size_t c = a + 1; c < f.size(); ++c) {
        const auto& p = s.particles[f[a]];
        const auto& q = s.particles[f[c]];
        const double overlap = 0.5 * (p.diameter + q.diameter) - (p.position - q.position).norm();
        if (overlap <= 0.0)
          continue;
        touches[a] = touches[c] = true;
        max_overlap = std::max(max_overlap, overlap);
        stored += hertz_energy{}(0.5 * p.diameter, 0.5 * q.diameter, overlap, elastic);
      }
    for (std::size_t a = 0; a < f.size(); ++a) {
      CHECK(s.particles[f[a]].state.sibling_group == (touches[a] ? b.uid : 0u));
      (touches[a] ? grouped : free) += 1;
    }
    CHECK(b.max_sibling_overlap == doctest::Approx(max_overlap).epsilon(1e-12));
    CHECK(b.sibling_energy == doctest::Approx(stored).epsilon(1e-12));
  }
  CHECK(model.log().breakages.size() == 300);
  CHECK(grouped > 1000);
  CHECK(free > 10); // both outcomes occur
}

TEST_CASE("the event log writes CSV with a header and one row per event") {
  model_type model({copper_ore()}, {.seed = 12, .family_table = {.families = 10}});
  vector_store s;
  const auto id = s.add(20e-3, density);
  model.on_particle_created(s, id, 5);
  hit(model, s, id, 0.1);
  hit(model, s, id, 50.0);
  model.apply_pending(s);
  std::ostringstream breakage_csv, damage_csv;
  model.log().write_breakages_csv(breakage_csv);
  model.log().write_damages_csv(damage_csv);
  const std::string breakages = breakage_csv.str();
  const std::string damages = damage_csv.str();
  CHECK(breakages.rfind("uid,material,size,mass,e_ef,t10,", 0) == 0);
  CHECK(std::count(breakages.begin(), breakages.end(), '\n') == 2);
  // An impact: e_absorbed is its E_ef, the capacity Ef·m_p before it; no time was set.
  const auto& r = model.log().breakages.at(0);
  CHECK(r.absorbed == r.e_ef);
  CHECK(r.capacity <= r.e_ef);
  CHECK(breakages.find(",impact,0,") != std::string::npos);
  CHECK(std::count(damages.begin(), damages.end(), '\n') == 2);

  // take_log hands the records over and starts an empty log; later events go to the new one.
  const auto taken = model.take_log();
  CHECK(taken.breakages.size() == 1);
  CHECK(taken.damages.size() == 1);
  CHECK(taken.breakages[0].uid == 5);
  CHECK(model.log().breakages.empty());
  CHECK(model.log().damages.empty());
  const auto other = s.add(20e-3, density);
  model.on_particle_created(s, other, 6);
  hit(model, s, other, 50.0);
  model.apply_pending(s);
  REQUIRE(model.log().breakages.size() == 1);
  CHECK(model.log().breakages[0].uid == 6);
  CHECK(model.log().damages.empty());
}

TEST_CASE("bad input from a host is rejected with a clear error and changes nothing") {
  model_type model({copper_ore()}, {.seed = 4, .family_table = {.families = 10}});
  vector_store s;
  const auto id = s.add(20e-3, density);
  model.on_particle_created(s, id, 1);
  const auto before = s.particles[id].state;
  CHECK_THROWS_WITH_AS(model.on_contact_end(s, against_steel(id, std::nan(""))),
                       doctest::Contains("contact_event.e_norm"), invalid_parameter);
  CHECK_THROWS_WITH_AS(model.on_contact_end(s, against_steel(id, 1.0, -1.0)),
                       doctest::Contains("contact_event.e_tang"), invalid_parameter);
  const event e = against_steel(id, 0.0);
  model.on_contact_begin(s, e);
  model.on_contact_begin(s, e);
  CHECK_THROWS_WITH_AS(model.on_compression(s, id, std::numeric_limits<double>::infinity()),
                       doctest::Contains("compression work"), invalid_parameter);
  CHECK_THROWS_WITH_AS(model.on_compression(s, id, std::nan("")),
                       doctest::Contains("compression work"), invalid_parameter);
  model.on_compression(s, id, -1e-15); // a tensile force: no work
  CHECK(s.particles[id].state.compression_energy == 0.0);
  // A bad K is refused in the step it is asked for (the particle would break), and the step
  // leaves nothing behind.
  const double capacity = before.fracture_energy * s.particles[id].mass;
  CHECK_THROWS_WITH_AS(model.on_compression(s, id, 2.0 * capacity, -1.0),
                       doctest::Contains("approach energy"), invalid_parameter);
  CHECK_THROWS_WITH_AS(model.on_compression(s, id, 2.0 * capacity, [] { return std::nan(""); }),
                       doctest::Contains("approach energy"), invalid_parameter);
  CHECK(s.particles[id].state.compression_energy == 0.0);
  CHECK(model.pending() == 0);
  model.on_contact_end(s, e);
  model.on_contact_end(s, e);
  CHECK(s.particles[id].state.fracture_energy == before.fracture_energy);
  CHECK(s.particles[id].state.contacts == before.contacts);
  CHECK(model.pending() == 0);
  CHECK_THROWS_WITH_AS(model.on_particle_created(s, id, 0), doctest::Contains("uid"),
                       invalid_parameter);
  auto no_elastic = copper_ore();
  no_elastic.elastic.reset();
  CHECK_THROWS_WITH_AS(model_type({no_elastic}, {}), doctest::Contains("elastic"),
                       invalid_parameter);
  CHECK_THROWS_WITH_AS(model_type({copper_ore()}, {.sibling_coefficient = 0.0}),
                       doctest::Contains("sibling_coefficient"), invalid_parameter);
}

TEST_CASE("families rule weighted: the model's tables are weighted, breakages balance") {
  model_type model({copper_ore()},
                   {.seed = 3,
                    .families = {.min_relative_size = 0.25, .rule = families::rule::weighted},
                    .family_table = {.families = 30}});
  for (const auto& set : model.table(0).sets())
    REQUIRE(set.weighted());
  vector_store s;
  for (std::size_t i = 0; i < 200; ++i) {
    const auto id = s.add(20e-3, density, 0);
    s.particles[id].position = Eigen::Vector3d(0.1 * double(i), 0, 0);
    model.on_particle_created(s, id, 1 + i);
  }
  for (std::size_t id = 0; id < 200; ++id)
    hit(model, s, id, 3.0);
  CHECK(model.apply_pending(s) == 200);
  for (const auto& b : model.log().breakages) {
    CHECK(b.mass_error <= 1e-12);
    CHECK(b.family < model.table(0).sets()[std::size_t(b.table_t10) - 1].size());
  }
  const auto t = model.ledger().totals();
  CHECK(std::abs(t.parent - t.fragments - t.banked - t.lost) <= 1e-12 * t.parent);
}

TEST_CASE("break_pending: the cascade of contact ends is the model's, in rounds") {
  // a (uid 30) breaks; ending its contact with b gives b enough energy to break; b's contact with
  // c ends in the next round and damages c. The host's closer only ends what it is asked to.
  model_type model({copper_ore()}, {.seed = 9, .family_table = {.families = 10}});
  vector_store s;
  const auto a = s.add(20e-3, density), b = s.add(20e-3, density), c = s.add(20e-3, density);
  model.on_particle_created(s, a, 30);
  model.on_particle_created(s, b, 20);
  model.on_particle_created(s, c, 10);
  const auto particle = contact_body<std::size_t>::particle;
  model.on_contact_begin(s, {.first = particle(a), .second = particle(b)});
  model.on_contact_begin(s, {.first = particle(b), .second = particle(c)});
  const double cap_b = s.particles[b].state.fracture_energy * s.particles[b].mass;
  const double ef_c = s.particles[c].state.fracture_energy;
  hit(model, s, a, 2.0);
  REQUIRE(model.pending() == 1);
  struct closer {
    double e_ab, e_bc;
    std::vector<std::vector<std::size_t>> rounds;
    bool close(std::span<const std::size_t> ids, contact_sink<std::size_t> sink) {
      rounds.emplace_back(ids.begin(), ids.end());
      for (const auto i : ids) {
        if (i == 0) // a–b: E_ef = ½ E for equal materials (SPEC §3a)
          sink({.first = contact_body<std::size_t>::particle(0),
                .second = contact_body<std::size_t>::particle(1),
                .e_norm = e_ab});
        if (i == 1)
          sink({.first = contact_body<std::size_t>::particle(1),
                .second = contact_body<std::size_t>::particle(2),
                .e_norm = e_bc});
      }
      return !ids.empty();
    }
  } host{4.0 * cap_b, 0.2 * ef_c * s.particles[c].mass, {}};
  const auto& plan = model.break_pending(s, host);
  REQUIRE(host.rounds.size() == 3);
  CHECK(host.rounds[0] == std::vector<std::size_t>{a});
  CHECK(host.rounds[1] == std::vector<std::size_t>{b});
  CHECK(host.rounds[2].empty());
  CHECK(plan.removals == std::vector<std::size_t>{b, a}); // uid order: 20, 30
  CHECK(s.particles[c].state.fracture_energy < ef_c);     // damaged by b's contact end
  CHECK(s.particles[c].state.contacts == 0u);
  CHECK_FALSE(s.particles[c].state.pending);
  apply_plan(s, plan);
  CHECK(model.log().breakages.size() == 2);
}

TEST_CASE("break_pending without a closer refuses a particle with open contacts") {
  model_type model({copper_ore()}, {.seed = 9, .family_table = {.families = 10}});
  vector_store s;
  const auto a = s.add(20e-3, density);
  model.on_particle_created(s, a, 3);
  model.on_contact_begin(s, against_steel(a, 0.0));
  model.on_contact_begin(s, against_steel(a, 0.0));
  hit(model, s, a, 2.0); // one contact ends and breaks it; the other is still open
  CHECK_THROWS_WITH_AS(model.break_pending(s), doctest::Contains("open contacts"),
                       std::logic_error);
}

TEST_CASE("on_particle_removed: the partners get their energies, the leaving particle none") {
  model_type model({copper_ore()}, {.seed = 9, .family_table = {.families = 10}});
  vector_store s;
  const auto a = s.add(20e-3, density), b = s.add(20e-3, density);
  model.on_particle_created(s, a, 1);
  model.on_particle_created(s, b, 2);
  const auto particle = contact_body<std::size_t>::particle;
  model.on_contact_begin(s, {.first = particle(a), .second = particle(b)});
  const double ef_a = s.particles[a].state.fracture_energy;
  const double ef_b = s.particles[b].state.fracture_energy;
  struct closer {
    double e;
    bool close(std::span<const std::size_t> ids, contact_sink<std::size_t> sink) {
      for (const auto i : ids)
        sink({.first = contact_body<std::size_t>::particle(i),
              .second = contact_body<std::size_t>::particle(1 - i),
              .e_norm = e});
      return !ids.empty();
    }
  } host{0.5 * ef_b * s.particles[b].mass};
  model.on_particle_removed(s, a, host);
  CHECK(s.particles[a].state.fracture_energy == ef_a);
  CHECK_FALSE(s.particles[a].state.pending);
  CHECK(s.particles[b].state.fracture_energy < ef_b);
  CHECK(s.particles[b].state.contacts == 0u);
  CHECK(model.pending() == 0u);
}

TEST_CASE("a contact that ends while the particle stays compressed does not damage it") {
  // Three contacts: the end of one leaves two, the particle still under compression (SPEC §10,
  // "no damage during continuous contact"): no damage, unless damage_under_compression, which
  // gives III.5's D for x = 0.3; the end that leaves one contact damages as §3–4 say.
  for (const bool literal : {false, true}) {
    CAPTURE(literal);
    model_type model(
        {copper_ore()},
        {.seed = 3, .family_table = {.families = 10}, .damage_under_compression = literal});
    vector_store s;
    const auto id = s.add(20e-3, density);
    model.on_particle_created(s, id, 79);
    const double ef = s.particles[id].state.fracture_energy;
    event e = against_steel(id, 0.0);
    for (int n = 0; n < 3; ++n)
      model.on_contact_begin(s, e);
    e.e_norm = 0.3 * ef * s.particles[id].mass;
    model.on_contact_end(s, e);
    const double d = damage::tavares({.gamma = 5.0}).solve(0.3);
    const double after = literal ? ef * (1 - d) : ef;
    CHECK(s.particles[id].state.fracture_energy == doctest::Approx(after).epsilon(1e-14));
    e.e_norm = 0.3 * after * s.particles[id].mass;
    model.on_contact_end(s, e); // one contact left: §3–4
    CHECK(s.particles[id].state.fracture_energy == doctest::Approx(after * (1 - d)).epsilon(1e-14));
  }
}
