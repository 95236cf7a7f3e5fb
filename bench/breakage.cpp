// Per-event costs of breakage_model (issue: the breakage model): a contact end on the damage
// path, and a whole breakage event (t10, family draw, mass balance, placement, insertion,
// ledger). Heap allocations are counted with a replaced operator new and reported per event.
// Run: build/bench/bench_breakage --benchmark_out=bench/results/breakage.json (bench/README.md).
#include <dembreak/breakage_model.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "allocation_counter.hpp"

namespace {

using namespace dembreak;

struct particle {
  Eigen::Vector3d position{0, 0, 0}, velocity{1, 0, 0}, angular_velocity{0, 0, 50};
  double diameter = 20e-3, mass = 0;
  bool alive = true;
  particle_state state{};
};
using store = std::vector<particle>;

} // namespace

template <> struct dembreak::particle_store_traits<store> {
  using id_type = std::size_t;
  static double diameter(const store& s, id_type i) { return s[i].diameter; }
  static double mass(const store& s, id_type i) { return s[i].mass; }
  static Eigen::Vector3d position(const store& s, id_type i) { return s[i].position; }
  static Eigen::Vector3d velocity(const store& s, id_type i) { return s[i].velocity; }
  static Eigen::Vector3d angular_velocity(const store& s, id_type i) {
    return s[i].angular_velocity;
  }
  static std::size_t material(const store&, id_type) { return 0; }
  static particle_state& state(store& s, id_type i) { return s[i].state; }
  static void remove(store& s, id_type i) { s[i].alive = false; }
  static id_type insert(store& s, const fragment& f) {
    s.push_back({f.position, f.velocity, f.angular_velocity, f.diameter, f.mass, true, f.state});
    return s.size() - 1;
  }
};

namespace {

material copper_ore() {
  return {.name = "copper ore",
          .fracture_energy = {.e_inf = 60.0, .d0 = 0.4, .phi = 0.45, .sigma_inf = 0.8},
          .damage = {.gamma = 5.0},
          .t10 = {.A = 67.7, .b_prime = 0.029},
          .elastic = elastic_params{.youngs_modulus = 7e10, .poisson_ratio = 0.25},
          .density = 2700.0};
}

contact_event<std::size_t> against_steel(double e_norm) {
  return {.first = contact_body<std::size_t>::particle(0),
          .second = contact_body<std::size_t>::geometry(236e9),
          .e_norm = e_norm};
}

// A contact end that damages (x = E_ef/(Ef·m_p) = range(0)/1e4): energy split, test, damage.
void contact_end_damage(benchmark::State& state) {
  breakage_model<store> model({copper_ore()}, {.seed = 1, .log_events = false});
  store s(1);
  s[0].mass = 2700.0 * std::numbers::pi / 6.0 * std::pow(20e-3, 3);
  model.on_particle_created(s, 0, 1);
  const double ef = s[0].state.fracture_energy;
  const auto hit = against_steel(double(state.range(0)) / 1e4 * ef * s[0].mass);
  const std::size_t before = dembreak::bench::allocation_count();
  for (auto _ : state) {
    s[0].state.fracture_energy = ef; // undo the damage so every event is the same
    model.on_contact_end(s, hit);
    benchmark::DoNotOptimize(s[0].state.fracture_energy);
  }
  state.counters["allocations_per_event"] =
      double(dembreak::bench::allocation_count() - before) / double(state.iterations());
  state.SetLabel("x=" + std::to_string(double(state.range(0)) / 1e4));
}
BENCHMARK(contact_end_damage)->Arg(10)->Arg(1000);

// A whole breakage: the contact end that breaks a 20.6 mm copper particle at 1 kWh/t
// (t10 ≈ 20.6 %) and apply_pending. The fragments are dropped and the parent restored after
// each event, so the store and the model are in steady state.
void breakage_event(benchmark::State& state) {
  breakage_model<store> model({copper_ore()}, {.seed = 1, .log_events = state.range(0) != 0});
  store s(1);
  s.reserve(1000);
  s[0].diameter = 20.6e-3;
  s[0].mass = 2700.0 * std::numbers::pi / 6.0 * std::pow(s[0].diameter, 3);
  model.on_particle_created(s, 0, 1);
  const particle parent = s[0];
  const auto hit = against_steel(3600.0 * s[0].mass);
  double fragments = 0.0;
  std::uint64_t uid = 1;
  const std::size_t before = dembreak::bench::allocation_count();
  for (auto _ : state) {
    model.on_contact_end(s, hit);
    model.apply_pending(s);
    fragments += double(s.size() - 1);
    s.resize(1);
    s[0] = parent;
    s[0].state.uid = ++uid; // a new particle each time: new streams, new families
  }
  state.counters["allocations_per_event"] =
      double(dembreak::bench::allocation_count() - before) / double(state.iterations());
  state.counters["fragments_per_event"] = fragments / double(state.iterations());
  state.SetLabel(state.range(0) ? "with event log" : "without event log");
}
BENCHMARK(breakage_event)->Arg(0)->Arg(1);

} // namespace

BENCHMARK_MAIN();
