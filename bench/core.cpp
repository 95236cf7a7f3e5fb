// Per-function costs of the single-particle model (issue: core, SPEC §2-6).
// Run: build/bench/bench_core --benchmark_out=bench/results/core.json (see bench/README.md).
#include <dembreak/dembreak.hpp>

#include <benchmark/benchmark.h>

#include <cstdint>

using namespace dembreak;

namespace {

const fracture_energy::lognormal copper({.e_inf = 60.0, .d0 = 0.4, .phi = 0.45, .sigma_inf = 0.8});
const auto copper_20mm = copper.at(20.6e-3);

void fracture_energy_sample(benchmark::State& state) {
  random::stream rng(1, 2, 3);
  for (auto _ : state)
    benchmark::DoNotOptimize(copper_20mm.sample(rng.uniform()));
}
BENCHMARK(fracture_energy_sample);

// The distribution at a new size (a fragment's), then one sample.
void fracture_energy_at_size_and_sample(benchmark::State& state) {
  random::stream rng(1, 2, 3);
  double d = 20e-3;
  for (auto _ : state) {
    d = d * 0.999 + 1e-5;
    benchmark::DoNotOptimize(copper.at(d).sample(rng.uniform()));
  }
}
BENCHMARK(fracture_energy_at_size_and_sample);

void damage_solve(benchmark::State& state) {
  const damage::tavares model({.gamma = double(state.range(0)) / 10.0});
  const double x = double(state.range(1)) / 1e4;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.solve(x));
    benchmark::ClobberMemory();
  }
  state.SetLabel("gamma=" + std::to_string(model.parameters().gamma) + " x=" + std::to_string(x));
}
BENCHMARK(damage_solve)->ArgsProduct({{50, 60, 75}, {1, 1000, 9000, 9990}}); // γ = 6: std::pow path

void t10_tavares(benchmark::State& state) {
  const t10::tavares model({.A = 67.7, .b_prime = 0.029});
  double e = 3600.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.t10(e, copper_20mm));
    e = e == 3600.0 ? 900.0 : 3600.0;
  }
}
BENCHMARK(t10_tavares);

void appearance_t_n(benchmark::State& state) {
  const appearance::incomplete_beta model;
  double t10 = 20.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.t_n(t10));
    t10 = t10 == 20.0 ? 10.0 : 20.0;
  }
}
BENCHMARK(appearance_t_n);

void passing_curve_build(benchmark::State& state) {
  const auto t = appearance::incomplete_beta().t_n(20.0);
  for (auto _ : state)
    benchmark::DoNotOptimize(appearance::passing_curve(t));
}
BENCHMARK(passing_curve_build);

void passing_curve_evaluate(benchmark::State& state) {
  const auto curve = appearance::incomplete_beta().passing(20.0);
  double x = 0.3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(curve(x));
    x = x * 0.97 + 0.003;
  }
}
BENCHMARK(passing_curve_evaluate);

void random_uniform(benchmark::State& state) {
  random::stream rng(1, 2, 3);
  for (auto _ : state)
    benchmark::DoNotOptimize(rng.uniform());
}
BENCHMARK(random_uniform);

} // namespace

BENCHMARK_MAIN();
