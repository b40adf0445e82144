// bench_deadline: how well the planner honours its time budget. For budgets of 100 us to
// 2 ms, FootstepPlanner<S, 4> with default settings plans 1000 seeded random tasks (start
// and goal uniform in the state box) cold on the steady clock; the wall time of each call is
// measured around it. Reported per budget: the share that ran out of time, the median, p99
// and max wall time, and the worst overshoot (wall time beyond the budget) against the target
// 10 % of the budget + 20 us. With R repeats, also the worst over the tasks of each task's
// median overshoot: a preemption of the process hits one run, not the median of three. The
// same tasks without a budget are the baseline, run first in the same process. Wall-clock
// figures depend on the machine and its load: this is a measurement, not a test.
//   bench_deadline [--tasks K] [--repeat R]     (each task solved R times per budget; default 3)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "fmp/planner_instances.hpp"

namespace {

struct SteadyClock {
  std::uint64_t now_us() const noexcept {
    return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                          std::chrono::steady_clock::now().time_since_epoch())
                                          .count());
  }
};

struct Task {
  double y0, xd0, yg, xdg;
};

std::vector<Task> make_tasks(int n) {
  std::vector<Task> v;
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> Y(0.8, 1.2), X(-1.0, 1.0);
  for (int k = 0; k < n; ++k) v.push_back({Y(rng), X(rng), Y(rng), X(rng)});
  return v;
}

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * double(v.size())))];
}

template <typename S>
bool run(const char* name, const std::vector<Task>& tasks, int repeat) {
  static fmp::FootstepPlanner<S, 4> planner;
  using V = Eigen::Matrix<S, 2, 1>;
  fmp::Plan<S, 4> out;
  const SteadyClock clock;
  bool all_met = true;
  std::printf("%s, N = 4, default settings, %zu tasks x %d\n", name, tasks.size(), repeat);
  std::printf("  %-9s %9s %10s %10s %10s %12s %12s %10s\n", "budget", "time_limit", "median", "p99", "max",
              "overshoot", "of medians", "target");
  for (std::uint64_t budget : {std::uint64_t(0), std::uint64_t(100), std::uint64_t(200), std::uint64_t(500),
                               std::uint64_t(1000), std::uint64_t(2000)}) {
    fmp::PlannerSettings<S> s;
    s.sqp.time_budget_us = budget;
    if (planner.setup(s) != fmp::Status::solved) {
      std::fprintf(stderr, "bench_deadline: setup failed\n");
      std::exit(70);
    }
    std::vector<double> wall;
    long limited = 0;
    double worst = 0;
    std::size_t worst_task = 0;
    std::vector<std::vector<double>> per_task(tasks.size());
    for (int r = 0; r < repeat; ++r) {
      for (std::size_t k = 0; k < tasks.size(); ++k) {
        const Task& q = tasks[k];
        const auto t0 = std::chrono::steady_clock::now();
        const fmp::Status st = planner.plan(V(S(q.y0), S(q.xd0)), V(S(q.yg), S(q.xdg)), out, clock);
        const auto t1 = std::chrono::steady_clock::now();
        const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
        wall.push_back(us);
        per_task[k].push_back(us - double(budget));
        limited += st == fmp::Status::time_limit;
        if (budget > 0 && us - double(budget) > worst) {
          worst = us - double(budget);
          worst_task = k;
        }
      }
    }
    // The worst task again, 5 times: an overshoot that does not come back was the machine
    // (a preemption), one that does is the solver's.
    double again = 1e300;
    if (budget > 0 && worst > 0) {
      const Task& q = tasks[worst_task];
      for (int r = 0; r < 5; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        static_cast<void>(planner.plan(V(S(q.y0), S(q.xd0)), V(S(q.yg), S(q.xdg)), out, clock));
        const auto t1 = std::chrono::steady_clock::now();
        again = std::min(again, std::chrono::duration<double, std::micro>(t1 - t0).count() - double(budget));
      }
    }
    double worst_median = 0;
    for (auto& o : per_task) worst_median = std::max(worst_median, pct(o, 0.5));
    const double target = 0.1 * double(budget) + 20.0;
    const bool met = budget == 0 || worst_median <= target;
    all_met = all_met && met;
    char b[32];
    std::snprintf(b, sizeof b, "%llu us", static_cast<unsigned long long>(budget));
    if (budget == 0)
      std::printf("  %-9s %9ld %8.0f us %8.0f us %8.0f us %12s %12s %10s  baseline\n", "none", limited,
                  pct(wall, 0.5), pct(wall, 0.99), pct(wall, 1.0), "-", "-", "-");
    else
      std::printf("  %-9s %9ld %8.0f us %8.0f us %8.0f us %9.1f us %9.1f us %7.0f us  %-6s (worst run's task "
                  "%zu again, best of 5: %.1f us)\n",
                  b, limited, pct(wall, 0.5), pct(wall, 0.99), pct(wall, 1.0), std::max(0.0, worst),
                  std::max(0.0, worst_median), target, met ? "met" : "MISSED", worst_task, std::max(0.0, again));
  }
  return all_met;
}

}  // namespace

int main(int argc, char** argv) {
  int n = 1000, repeat = 3;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--tasks") == 0 && has_value) n = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--repeat") == 0 && has_value) repeat = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_deadline [--tasks K] [--repeat R]\n");
      return 64;
    }
  }
  if (n < 1 || repeat < 1) {
    std::fprintf(stderr, "bench_deadline: --tasks and --repeat must be >= 1\n");
    return 64;
  }
  const auto tasks = make_tasks(n);
  const bool d = run<double>("double", tasks, repeat);
  const bool f = run<float>("float", tasks, repeat);
  std::printf("overshoot target (10 %% of the budget + 20 us) on the per-task medians: %s\n", d && f ? "met" : "missed");
  return 0;
}
