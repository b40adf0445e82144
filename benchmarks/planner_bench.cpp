// Whole footstep-planner solves (cold start) for N = 3 and N = 4, margin constraints on and
// off, state objective or none, the planner's default epsilon, double and float, exact
// Hessian (the default) and the BFGS baseline in the same run, on a fixed seeded set of 200
// random tasks (s0 and goal uniform in the state box; about half are infeasible, most of them
// declared by the first-step pre-check). Each benchmark iteration is one solve; the task set
// is cycled. BM_replan: the receding-horizon case, a warm replan from the planned s_1 of a
// solved cold plan (what runs at every apex).
// The sizeof of the planners is printed first. Medians:
//   bench_planner --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Per-solve median / p99 over the task set are reported as counters (median_us, p99_us).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "fmp/planner_instances.hpp"

namespace {

constexpr int kTasks = 200;

struct Task {
  double y0, xd0, yg, xdg;
};

const std::vector<Task>& tasks() {
  static const std::vector<Task> t = [] {
    std::vector<Task> v;
    std::mt19937_64 rng(20240601);
    std::uniform_real_distribution<double> Y(0.8, 1.2), X(-1.0, 1.0);
    for (int k = 0; k < kTasks; ++k) {
      Task q{};
      q.y0 = Y(rng);
      q.xd0 = X(rng);
      q.yg = Y(rng);
      q.xdg = X(rng);
      v.push_back(q);
    }
    return v;
  }();
  return t;
}

template <typename S, int N>
void BM_plan(benchmark::State& state) {
  static fmp::FootstepPlanner<S, N> planner;  // static: large object
  fmp::PlannerSettings<S> s;
  s.margin_constraints = state.range(0) != 0;
  s.objective = state.range(1) != 0 ? fmp::PlannerObjective::state : fmp::PlannerObjective::none;
  s.sqp.hessian = state.range(2) != 0 ? fmp::SqpHessian::exact : fmp::SqpHessian::bfgs;
  s.restart_on_infeasible = state.range(3) != 0;
  s.cold_start_newton_steps = static_cast<int>(state.range(4));
  if (planner.setup(s) != fmp::Status::solved) {
    state.SkipWithError("setup failed");
    return;
  }
  using V = Eigen::Matrix<S, 2, 1>;
  fmp::Plan<S, N> out;
  const auto& T = tasks();
  std::vector<double> times;
  times.reserve(4096);
  std::size_t k = 0;
  long solved = 0, infeasible = 0, other = 0;
  for (auto _ : state) {
    const Task& q = T[k++ % T.size()];
    const auto t0 = std::chrono::steady_clock::now();
    const fmp::Status st = planner.plan(V(S(q.y0), S(q.xd0)), V(S(q.yg), S(q.xdg)), out);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(out);
    if (times.size() < 100000) times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (st == fmp::Status::solved) ++solved;
    else if (st == fmp::Status::infeasible) ++infeasible;
    else ++other;
  }
  if (!times.empty()) {
    std::sort(times.begin(), times.end());
    state.counters["median_us"] = times[times.size() / 2];
    state.counters["p99_us"] = times[std::min(times.size() - 1, times.size() * 99 / 100)];
  }
  const double n = double(solved + infeasible + other);
  if (n > 0) {
    state.counters["solved_pct"] = 100.0 * double(solved) / n;
    state.counters["infeasible_pct"] = 100.0 * double(infeasible) / n;
    state.counters["other_pct"] = 100.0 * double(other) / n;
  }
}

template <typename S, int N>
void BM_replan(benchmark::State& state) {
  static fmp::FootstepPlanner<S, N> planner;
  fmp::PlannerSettings<S> s;
  if (planner.setup(s) != fmp::Status::solved) {
    state.SkipWithError("setup failed");
    return;
  }
  using V = Eigen::Matrix<S, 2, 1>;
  fmp::Plan<S, N> cold, warm;
  std::vector<double> times;
  std::size_t k = 0;
  long solved = 0, total = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const Task& q = tasks()[k++ % kTasks];
    const V goal(S(q.yg), S(q.xdg));
    const bool ok = planner.plan(V(S(q.y0), S(q.xd0)), goal, cold) == fmp::Status::solved;
    const V next = cold.states.col(1);
    state.ResumeTiming();
    if (!ok) continue;
    const auto t0 = std::chrono::steady_clock::now();
    const fmp::Status st = planner.replan(next, goal, warm);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(warm);
    times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    ++total;
    if (st == fmp::Status::solved) ++solved;
  }
  if (!times.empty()) {
    std::sort(times.begin(), times.end());
    state.counters["median_us"] = times[times.size() / 2];
    state.counters["p99_us"] = times[std::min(times.size() - 1, times.size() * 99 / 100)];
    state.counters["solved_pct"] = 100.0 * double(solved) / double(total);
  }
}

// Args: margin (1 on, 0 off), objective (1 state, 0 none), Hessian (1 exact, 0 BFGS),
// restart on infeasible (1 on, the default; 0 off), Newton steps of the cold guess (0, the
// default; 2 beside it).
#define FMP_PLAN_BENCH(S, N)                                                                              \
  BENCHMARK_TEMPLATE(BM_plan, S, N)                                                                       \
      ->ArgNames({"margin", "state_obj", "exact", "restart", "newton"})                                   \
      ->Args({1, 1, 1, 1, 0})->Args({1, 1, 1, 1, 2})->Args({1, 1, 1, 0, 0})->Args({1, 1, 0, 0, 0})        \
      ->Args({1, 0, 1, 1, 0})->Args({1, 0, 1, 1, 2})->Args({1, 0, 1, 0, 0})->Args({1, 0, 0, 0, 0})        \
      ->Args({0, 1, 1, 0, 0})                                                                             \
      ->Unit(benchmark::kMicrosecond);                                                                    \
  BENCHMARK_TEMPLATE(BM_replan, S, N)->Unit(benchmark::kMicrosecond);
FMP_PLAN_BENCH(double, 3)
FMP_PLAN_BENCH(double, 4)
FMP_PLAN_BENCH(float, 3)
FMP_PLAN_BENCH(float, 4)

}  // namespace

int main(int argc, char** argv) {
  std::printf("sizeof FootstepPlanner<double,3> = %zu, <double,4> = %zu, <float,3> = %zu, <float,4> = %zu bytes\n",
              sizeof(fmp::FootstepPlanner<double, 3>), sizeof(fmp::FootstepPlanner<double, 4>),
              sizeof(fmp::FootstepPlanner<float, 3>), sizeof(fmp::FootstepPlanner<float, 4>));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
