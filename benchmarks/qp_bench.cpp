// QP of the N = 4 planner's size (12 variables, 10 equalities, 4 two-sided rows, bounds;
// random, seeded, strictly convex), cold and warm, double and float; and SQP solves of HS71
// and HS100. Run with --benchmark_repetitions=N --benchmark_report_aggregates_only=true to
// get medians.
#include <benchmark/benchmark.h>

#include <random>

#include "fmp/qp.hpp"
#include "hs_problems.hpp"

namespace {

template <typename S>
using Planner = fmp::QpSolver<S, 12, 10, 4>;

template <typename S>
typename Planner<S>::Problem planner_qp(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  typename Planner<S>::Problem p;
  Eigen::Matrix<double, 12, 12> M;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) M(i, j) = U(rng);
  const Eigen::Matrix<double, 12, 12> H = M * M.transpose() + Eigen::Matrix<double, 12, 12>::Identity();
  Eigen::Matrix<double, 12, 1> x0;
  for (int i = 0; i < 12; ++i) x0(i) = U(rng);
  for (int i = 0; i < 12; ++i) {
    p.g(i) = S(5 * U(rng));
    for (int j = 0; j < 12; ++j) p.H(i, j) = S(H(i, j));
    p.xl(i) = S(x0(i) - 0.3);
    p.xu(i) = S(x0(i) + 0.3);
  }
  for (int e = 0; e < 10; ++e) {
    double b = 0;
    for (int j = 0; j < 12; ++j) {
      p.A_eq(e, j) = S(U(rng));
      b += double(p.A_eq(e, j)) * x0(j);
    }
    p.b_eq(e) = S(b);
  }
  for (int c = 0; c < 4; ++c) {
    double ax = 0;
    for (int j = 0; j < 12; ++j) {
      p.C(c, j) = S(U(rng));
      ax += double(p.C(c, j)) * x0(j);
    }
    p.l(c) = S(ax - 0.05);
    p.u(c) = S(ax + 0.05);
  }
  return p;
}

template <typename S>
void BM_PlannerQp(benchmark::State& state) {
  static Planner<S> solver;
  const auto p = planner_qp<S>(1234);
  typename Planner<S>::Result r;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.setup(p, {}));
    benchmark::DoNotOptimize(solver.solve(r));
  }
  state.counters["iterations"] = r.iterations;
  if (r.status != fmp::Status::solved) state.SkipWithError("not solved");
}

template <typename S>
void BM_PlannerQpWarm(benchmark::State& state) {
  static Planner<S> solver;
  const auto p = planner_qp<S>(1234);
  typename Planner<S>::Result r0, r;
  if (solver.setup(p, {}) != fmp::Status::solved || solver.solve(r0) != fmp::Status::solved) {
    state.SkipWithError("the cold solve failed");
    return;
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.setup(p, {}));
    benchmark::DoNotOptimize(solver.solve(r, r0.active));
  }
  state.counters["iterations"] = r.iterations;
}

template <typename S, class Def>
void BM_SqpHs(benchmark::State& state) {
  using P = hs::Nlp<S, Def>;
  using Solver = fmp::SqpSolver<P>;
  static typename Solver::Workspace ws;
  typename Solver::Result r;
  const P prob;
  for (auto _ : state) benchmark::DoNotOptimize(Solver::solve(prob, fmp::SqpSettings<S>{}, P::x0(), ws, r));
  state.counters["iterations"] = r.iterations;
  if (r.status != fmp::Status::solved) state.SkipWithError("not solved");
}

}  // namespace

BENCHMARK_TEMPLATE(BM_PlannerQp, double);
BENCHMARK_TEMPLATE(BM_PlannerQp, float);
BENCHMARK_TEMPLATE(BM_PlannerQpWarm, double);
BENCHMARK_TEMPLATE(BM_PlannerQpWarm, float);
BENCHMARK_TEMPLATE(BM_SqpHs, double, hs::HS71);
BENCHMARK_TEMPLATE(BM_SqpHs, float, hs::HS71);
BENCHMARK_TEMPLATE(BM_SqpHs, double, hs::HS100);
BENCHMARK_MAIN();
