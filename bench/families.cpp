// Costs of the fragment families and the mass balance (issue: families, SPEC §7-8).
// Run: build/bench/bench_families --benchmark_out=bench/results/families.json (bench/README.md).
//
// Targets: building the copper ore's default table (t10 = 1..67 %, 100 families each) ≤ 50 ms,
// one family draw ≤ 30 ns, one ledger update ≤ 50 ns; the settle of one breakage is reported.
#include <dembreak/appearance.hpp>
#include <dembreak/families.hpp>
#include <dembreak/mass_balance.hpp>
#include <dembreak/random.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

using namespace dembreak;

namespace {

const appearance::incomplete_beta beta_model;
constexpr double copper_A = 67.7; // %, Table IV.5

// Arg 0: nearest grid value, 1: stochastic rounding (rule::batch, the SPEC); 2: rule::weighted.
const families::family_table& copper_table(std::int64_t kind) {
  static const families::family_table nearest(beta_model, copper_A, {}, {}, 1);
  static const families::family_table stochastic(
      beta_model, copper_A, {}, {.select = families::selection::stochastic_rounding}, 1);
  static const families::family_table weighted(beta_model, copper_A,
                                               {.rule = families::rule::weighted}, {}, 1);
  return kind == 0 ? nearest : kind == 1 ? stochastic : weighted;
}

// (a) The default table of the copper ore: 67 family sets of 100 families, from a fresh seed.
void family_table_build(benchmark::State& state) {
  std::uint64_t seed = 0;
  for (auto _ : state) {
    const families::family_table table(beta_model, copper_A, {}, {}, ++seed);
    benchmark::DoNotOptimize(table.sets().data());
    benchmark::ClobberMemory();
  }
  state.SetLabel("t10 = 1..67 %, 100 families each");
}
BENCHMARK(family_table_build)->Unit(benchmark::kMillisecond);

// One family set (t10 = 20 %, 100 families): the unit of work of the table.
void family_set_generate(benchmark::State& state) {
  const auto passing = beta_model.passing(20.0);
  std::uint64_t seed = 0;
  for (auto _ : state) {
    random::stream rng(++seed, 0, 0);
    const auto set = families::generate(20.0, passing, {}, 100, rng);
    benchmark::DoNotOptimize(set.all_counts().data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(family_set_generate)->Unit(benchmark::kMicrosecond);

// (b) One draw from the table for a breakage of intensity t10, with a fresh stream per breakage
// (keyed by particle uid and event counter, as the model does).
void family_select(benchmark::State& state) {
  const auto& table = copper_table(state.range(0));
  double t10 = 20.3;
  std::uint64_t uid = 0;
  for (auto _ : state) {
    random::stream rng(7, ++uid, 0);
    const auto choice = table.select(t10, rng);
    benchmark::DoNotOptimize(choice.set);
    benchmark::DoNotOptimize(choice.family);
    t10 = t10 > 60.0 ? 1.7 : t10 + 3.1;
  }
  const char* labels[] = {"nearest", "stochastic rounding", "weighted, nearest"};
  state.SetLabel(labels[state.range(0)]);
}
BENCHMARK(family_select)->Arg(0)->Arg(1)->Arg(2);

// (c) One ledger update (four compensated sums and a counter).
void ledger_record(benchmark::State& state) {
  mass_balance::ledger ledger;
  mass_balance::entry e{.parent = 0.0123, .fragments = 0.0101, .banked = 0.0021, .lost = 1e-4};
  for (auto _ : state) {
    ledger.record(e);
    benchmark::DoNotOptimize(ledger);
    e.parent *= 1.0000001; // vary the input a little: no loop-invariant work
  }
  benchmark::DoNotOptimize(ledger.totals());
}
BENCHMARK(ledger_record);

// (d) The mass balance of one breakage: a copper-ore particle of 20.6 mm (2700 kg/m³) broken at
// t10 = 20 % into one of the table's families, fragments below 25 % of the parent size removed
// (the DWT's minimum), under each policy. Report only.
template <class Policy> void settle(benchmark::State& state) {
  const double d = 20.6e-3;
  const double mass = 2700.0 * std::numbers::pi / 6.0 * d * d * d;
  const auto& set = copper_table(0).sets()[19];
  mass_balance::bank bank(1, families::params{}.ratio, {});
  std::vector<double> fragments;
  fragments.reserve(1024);
  std::size_t f = 0;
  const Policy policy{};
  for (auto _ : state) {
    const mass_balance::breakage b{.parent_mass = mass,
                                   .parent_size = d,
                                   .material = 0,
                                   .classes = &set.size_classes(),
                                   .counts = set.counts(f),
                                   .min_size = 0.25 * d};
    fragments.clear();
    const auto entry = policy.settle(b, fragments, bank);
    benchmark::DoNotOptimize(entry);
    benchmark::DoNotOptimize(fragments.data());
    benchmark::ClobberMemory();
    f = f + 1 == set.size() ? 0 : f + 1;
  }
  benchmark::DoNotOptimize(bank.mass(0).data());
  state.SetLabel("t10 = 20 %, d = 20.6 mm, minimum 25 % of d");
}
BENCHMARK(settle<mass_balance::discard>)->Name("settle/discard");
BENCHMARK(settle<mass_balance::to_finest>)->Name("settle/to_finest");
BENCHMARK(settle<mass_balance::fines_bank>)->Name("settle/fines_bank");

} // namespace

BENCHMARK_MAIN();
