// One apex-to-apex step of the simulator on valid samples of the box (issue target: median
// <= 10 us per step on one core). Baseline in the same process: the same steps at the
// spec-minimum accuracy setting (rel_tol 1e-9) and at a tenfold tighter one.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "sim/aslip.hpp"

using namespace fmp::sim;

namespace {
struct Sample {
  double y, xd, alpha, dL;
};
const std::vector<Sample>& valid_samples() {
  static const std::vector<Sample> samples = [] {
    std::mt19937_64 rng(42);
    auto u = [&](double lo, double hi) { return lo + (hi - lo) * double(rng() >> 11) * 0x1.0p-53; };
    std::vector<Sample> v;
    const Params p;
    while (v.size() < 1024) {
      Sample s{u(0.8, 1.2), u(-1, 1), u(-0.6, 0.6), u(-0.05, 0.15)};
      if (step(p, s.y, s.xd, s.alpha, s.dL).status == StepStatus::valid) v.push_back(s);
    }
    return v;
  }();
  return samples;
}

void run(benchmark::State& state, const Params& p) {
  const auto& v = valid_samples();
  std::size_t i = 0;
  long steps = 0;
  for (auto _ : state) {
    const Sample& s = v[i++ & 1023];
    const auto r = step(p, s.y, s.xd, s.alpha, s.dL);
    steps += r.integrator_steps;
    benchmark::DoNotOptimize(r);
  }
  state.counters["rk_steps"] = benchmark::Counter(double(steps) / double(state.iterations()));
}

void BM_StepValid_Default(benchmark::State& state) { run(state, Params{}); }
void BM_StepValid_Tol1e9(benchmark::State& state) {
  Params p;
  p.rel_tol = 1e-9, p.abs_tol = 1e-10;
  run(state, p);
}
void BM_StepValid_Tol1e11(benchmark::State& state) {
  Params p;
  p.rel_tol = 1e-11, p.abs_tol = 1e-12;
  run(state, p);
}
}  // namespace

BENCHMARK(BM_StepValid_Default);
BENCHMARK(BM_StepValid_Tol1e9);
BENCHMARK(BM_StepValid_Tol1e11);
BENCHMARK_MAIN();
