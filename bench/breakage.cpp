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
#include "reference_materials.hpp" // tests/: the copper ore of Table IV.5
#include "vector_store.hpp"        // tests/: a std::vector host

namespace {

using namespace dembreak;
using test::copper_ore;
using store = test::vector_store;

contact_event<std::size_t> against_steel(double e_norm) {
  return {.first = contact_body<std::size_t>::particle(0),
          .second = contact_body<std::size_t>::geometry(236e9),
          .e_norm = e_norm};
}

// A contact end that damages (x = E_ef/(Ef·m_p) = range(0)/1e4): energy split, test, damage.
void contact_end_damage(benchmark::State& state) {
  breakage_model<store> model({copper_ore()}, {.seed = 1, .log_events = false});
  store s;
  auto& p = s.particles[s.add(20e-3, 2700.0)];
  model.on_particle_created(s, 0, 1);
  const double ef = p.state.fracture_energy;
  const auto hit = against_steel(double(state.range(0)) / 1e4 * ef * p.mass);
  const std::size_t before = dembreak::bench::allocation_count();
  for (auto _ : state) {
    p.state.fracture_energy = ef; // undo the damage so every event is the same
    model.on_contact_end(s, hit);
    benchmark::DoNotOptimize(p.state.fracture_energy);
  }
  state.counters["allocations_per_event"] =
      double(dembreak::bench::allocation_count() - before) / double(state.iterations());
  state.SetLabel("x=" + std::to_string(double(state.range(0)) / 1e4));
}
BENCHMARK(contact_end_damage)->Arg(10)->Arg(1000);

// A whole breakage: the contact end that breaks a 20.6 mm copper particle at range(1) J/kg and
// apply_pending. 3600 J/kg (1 kWh/t): t10 ≈ 20.6 %, about 24 fragments; 2880 J/kg (0.8 kWh/t):
// t10 ≈ 17.1 %, about 20 (with the fines bank trimming a family's surplus). The fragments are
// dropped and the parent restored after each event, so the store and the model are in steady
// state.
void breakage_event(benchmark::State& state) {
  breakage_model<store> model({copper_ore()}, {.seed = 1, .log_events = state.range(0) != 0});
  store s;
  s.particles.reserve(1000);
  s.add(20.6e-3, 2700.0);
  model.on_particle_created(s, 0, 1);
  const auto parent = s.particles[0];
  const auto hit = against_steel(double(state.range(1)) * parent.mass);
  double fragments = 0.0;
  std::uint64_t uid = 1;
  const std::size_t before = dembreak::bench::allocation_count();
  for (auto _ : state) {
    model.on_contact_end(s, hit);
    model.apply_pending(s);
    fragments += double(s.particles.size() - 1);
    s.particles.resize(1);
    s.particles[0] = parent;
    s.particles[0].state.uid = ++uid; // a new particle each time: new streams, new families
  }
  state.counters["allocations_per_event"] =
      double(dembreak::bench::allocation_count() - before) / double(state.iterations());
  state.counters["fragments_per_event"] = fragments / double(state.iterations());
  state.SetLabel(state.range(0) ? "with event log" : "without event log");
}
BENCHMARK(breakage_event)->ArgsProduct({{0, 1}, {3600, 2880}});

} // namespace

BENCHMARK_MAIN();
