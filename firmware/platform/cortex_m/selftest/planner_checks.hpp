// The planner's checks and measurements on the target, shared by the self-test image
// (checks_planner.cpp: N = 3, 4, float and double, planners on the stack) and the
// planner-only image (planner_image/: float N = 4, one static planner).
// The caller owns the planner object, so each image decides where it lives (and hence
// whether it shows in .bss or in the stack high-water mark).
#pragma once
#include "selftest.hpp"
#include "splitmix.hpp"

#if __has_include("fmp/footstep_planner.hpp")
#include <cmath>

#include "fmp/footstep_planner.hpp"

namespace fmp::selftest {

struct PlannerTask {
  double y0, xd0, y_goal, xd_goal;
};
// Start (y, xd) -> goal (y, xd), inside the state box.
inline constexpr PlannerTask kPlannerTasks[] = {
    {1.0, 0.2, 1.1, 0.6},   // the documented example: speed up and rise
    {1.0, 0.5, 1.0, 0.5},   // hold a running gait
    {1.05, 0.6, 0.95, 0.1}, // slow down and drop
};
inline constexpr int kPlannerTaskCount = static_cast<int>(sizeof kPlannerTasks / sizeof kPlannerTasks[0]);

// Formerly a known defect, float N = 4: one task ended at the iteration limit because the
// line search "accepted" a step that rounded back to x (phi == phi0 meets the Armijo test),
// repeating the same iteration until max_iter. The SQP now treats such a step as a failed
// search (fmp/sqp/solver.hpp). The checks allow this many unsolved tasks (with a defined
// verdict and finite outputs): none.
inline constexpr int kFloatN4Unsolved = 0;

// One line per plan: status, iterations, final state, min margin, violation, first action.
template <typename T, int N>
void print_plan(const char* what, int task, const Plan<T, N>& plan) {
  cortex_m::Line line;
  line << "    " << what << " task " << task << ": " << to_string(plan.status) << ", " << plan.iterations
       << " it, s_N (";
  line.fixed(static_cast<double>(plan.states(0, N)), 4) << ", ";
  line.fixed(static_cast<double>(plan.states(1, N)), 4) << "), min M ";
  line.fixed(static_cast<double>(plan.min_margin), 4) << ", viol ";
  line.sci(static_cast<double>(plan.max_violation), 1) << ", a_0 (";
  line.fixed(static_cast<double>(plan.actions(0, 0)), 4) << ", ";
  line.fixed(static_cast<double>(plan.actions(1, 0)), 4) << ")";
  line.flush();
}

// The fixed tasks on `planner` (default settings: margin on, state objective): status, the
// constraints at the solution, states in the box.
// allowed_unsolved: the number of tasks that may end unsolved with a defined verdict
// (iteration_limit or infeasible) and finite outputs; every other task must be solved.
template <typename T, int N>
void check_planner(Checker& c, FootstepPlanner<T, N>& planner, int allowed_unsolved = 0) {
  using Planner = FootstepPlanner<T, N>;
  PlannerSettings<T> settings;
  c.status(planner.setup(settings), Status::solved, "setup");
  const double tol = sizeof(T) == 8 ? 1e-6 : 2e-3;
  int unsolved = 0;
  for (int k = 0; k < kPlannerTaskCount; ++k) {
    const PlannerTask& task = kPlannerTasks[k];
    Plan<T, N> plan;
    const typename Planner::Vec2 s0(static_cast<T>(task.y0), static_cast<T>(task.xd0));
    const typename Planner::Vec2 goal(static_cast<T>(task.y_goal), static_cast<T>(task.xd_goal));
    const Status st = planner.plan(s0, goal, plan);
    print_plan("plan", k, plan);
    if (st != Status::solved && unsolved < allowed_unsolved) {
      ++unsolved;
      c.expect(st == Status::iteration_limit || st == Status::infeasible, "a defined verdict");
      c.expect(plan.states.allFinite() && plan.actions.allFinite(), "finite outputs");
      cortex_m::Line line;
      line << "    allowed unsolved: " << to_string(st) << " after " << plan.iterations << " iterations";
      line.flush();
      continue;
    }
    if (!c.status(st, Status::solved, "plan")) continue;
    c.near(static_cast<double>(plan.states(0, N)), task.y_goal, tol, "final y = goal");
    c.near(static_cast<double>(plan.states(1, N)), task.xd_goal, tol, "final xd = goal");
    c.expect(static_cast<double>(plan.max_violation) <= tol, "max violation");
    c.expect(static_cast<double>(plan.min_margin) >= static_cast<double>(settings.epsilon) - tol,
             "margin >= epsilon");
    for (int n = 1; n <= N; ++n) {
      c.expect(HopperBox<double>::contains_state(static_cast<double>(plan.states(0, n)),
                                                 static_cast<double>(plan.states(1, n))),
               "states in the box");
    }
  }
}

// Instructions per cold plan() and warm replan() (from the plan's s_1, same goal) for the
// first `tasks` tasks. Prints the count against `target` instructions (0: no target) as a
// note; the count is reported, not checked.
template <typename T, int N>
void measure_planner(Meter& m, FootstepPlanner<T, N>& planner, int tasks = 1,
                     std::uint64_t target = 0) {
  using Planner = FootstepPlanner<T, N>;
  PlannerSettings<T> settings;
  if (planner.setup(settings) != Status::solved) {
    m.fail("planner setup refused the default settings");
    return;
  }
  for (int k = 0; k < tasks && k < kPlannerTaskCount; ++k) {
    const PlannerTask& task = kPlannerTasks[k];
    Plan<T, N> plan;
    const typename Planner::Vec2 s0(static_cast<T>(task.y0), static_cast<T>(task.xd0));
    const typename Planner::Vec2 goal(static_cast<T>(task.y_goal), static_cast<T>(task.xd_goal));
    Status st = Status::numerical_failure;
    static constexpr const char* kCold[] = {"plan (cold), task 0", "plan (cold), task 1", "plan (cold), task 2"};
    static constexpr const char* kWarm[] = {"replan (warm), task 0", "replan (warm), task 1", "replan (warm), task 2"};
    static_assert(sizeof kCold / sizeof kCold[0] == kPlannerTaskCount, "one label per task");
    const std::uint64_t cold = m.measure(kCold[k], [&] { st = planner.plan(s0, goal, plan); });
    keep(plan);
    cortex_m::Line line;
    line << "    " << to_string(st) << ", " << plan.iterations << " SQP iterations, sizeof(planner) "
         << static_cast<unsigned>(sizeof(planner)) << " B";
    if (target > 0 && cold > 0) line << "; target " << target << ": " << (cold <= target ? "within" : "OVER");
    line.flush();
    const typename Planner::Vec2 s1 = plan.states.col(1);
    const std::uint64_t warm = m.measure(kWarm[k], [&] { st = planner.replan(s1, goal, plan); });
    keep(plan);
    line << "    " << to_string(st) << ", " << plan.iterations << " SQP iterations";
    if (target > 0 && warm > 0) line << "; target " << target << ": " << (warm <= target ? "within" : "OVER");
    line.flush();
  }
}

// Instructions per solve over `tasks` random tasks (s_0 and goal uniform in the state box,
// splitmix64 from a fixed seed, so every run draws the same tasks): for the cold plan() of
// each task and, when it is solved, the warm replan() from its s_1. Prints the median, 90th
// percentile and maximum of each, and how many are within `target`. Sorting needs the counts
// in memory: at most kMaxRandomTasks tasks (static storage, no heap).
inline constexpr int kMaxRandomTasks = 256;  // issue 18 measures its tails over >= 256

// The random tasks' stream: every run, and every measurement, draws the same tasks.
inline constexpr std::uint64_t kRandomTaskSeed = 0x5EED0007ull;

// The next task of the stream: start and goal uniform in the state box.
template <typename Vec2>
void draw_random_task(std::uint64_t& rng, Vec2& s0, Vec2& goal) {
  using Box = HopperBox<double>;
  using T = typename Vec2::Scalar;
  double v[4];
  for (double& x : v) x = splitmix_uniform(rng);
  s0 << static_cast<T>(Box::y_min() + v[0] * (Box::y_max() - Box::y_min())),
      static_cast<T>(Box::xd_min() + v[1] * (Box::xd_max() - Box::xd_min()));
  goal << static_cast<T>(Box::y_min() + v[2] * (Box::y_max() - Box::y_min())),
      static_cast<T>(Box::xd_min() + v[3] * (Box::xd_max() - Box::xd_min()));
}

inline void sort_counts(std::uint64_t* v, int n) {  // insertion sort: n is at most a few thousand
  for (int i = 1; i < n; ++i)
    for (int j = i; j > 0 && v[j - 1] > v[j]; --j) {
      const std::uint64_t t = v[j];
      v[j] = v[j - 1];
      v[j - 1] = t;
    }
}

inline void print_counts(Meter& m, const char* what, std::uint64_t* v, int n, std::uint64_t target) {
  cortex_m::Line line;
  line << "  measure " << m.name() << '/' << what << ": " << static_cast<unsigned>(n) << " solves";
  if (n > 0) {
    sort_counts(v, n);
    int within = 0;
    for (int i = 0; i < n; ++i) within += v[i] <= target ? 1 : 0;
    line << ", median " << v[n / 2] << ", p90 " << v[(9 * n) / 10 < n ? (9 * n) / 10 : n - 1] << ", max "
         << v[n - 1] << (m.icount() ? " instructions" : " ticks") << "; within " << target << ": "
         << static_cast<unsigned>(within) << " of " << static_cast<unsigned>(n);
  }
  line.flush();
}

template <typename T, int N>
void measure_planner_random(Meter& m, FootstepPlanner<T, N>& planner, int tasks, std::uint64_t target) {
  using Planner = FootstepPlanner<T, N>;
  static std::uint64_t cold_solved[kMaxRandomTasks], cold_unsolved[kMaxRandomTasks], warm[kMaxRandomTasks];
  int ns = 0, nu = 0, nw = 0;
  PlannerSettings<T> settings;
  if (planner.setup(settings) != Status::solved) {
    m.fail("planner setup refused the default settings");
    return;
  }
  std::uint64_t rng = kRandomTaskSeed;
  for (int k = 0; k < tasks && k < kMaxRandomTasks; ++k) {
    typename Planner::Vec2 s0, goal;
    draw_random_task(rng, s0, goal);
    Plan<T, N> plan;
    Status st = Status::numerical_failure;
    const std::uint64_t cold = m.count([&] { st = planner.plan(s0, goal, plan); });
    keep(plan);
    if (st == Status::solved) {
      cold_solved[ns++] = cold;
      const typename Planner::Vec2 s1 = plan.states.col(1);
      warm[nw++] = m.count([&] { st = planner.replan(s1, goal, plan); });
      keep(plan);
    } else {
      cold_unsolved[nu++] = cold;
    }
  }
  print_counts(m, "random tasks, plan (cold), solved", cold_solved, ns, target);
  print_counts(m, "random tasks, plan (cold), not solved (infeasible verdicts)", cold_unsolved, nu, target);
  print_counts(m, "random tasks, replan (warm) from s_1 of the solved", warm, nw, target);
}

// Deadlines on the instruction clock: cold plans of `tasks` random tasks (the same draw as
// measure_planner_random, continued past its kMaxRandomTasks) with time budgets of 0.5, 1, 2 and 4
// million instructions (cortex_m::InstructionClock). For each budget: the worst overshoot
// (instructions spent beyond the budget, entry to return), which must be at most 10 % of the
// budget + 50 000 (a failure otherwise), how many plans the budget cut short (time_limit) and how
// many of those have a first action the planner calls safe (in the box, margin >= epsilon).
template <typename T, int N>
void measure_planner_deadline(Meter& m, FootstepPlanner<T, N>& planner, int tasks) {
  using Planner = FootstepPlanner<T, N>;
  static constexpr std::uint64_t kBudgets[] = {500000, 1000000, 2000000, 4000000};
  if (!m.icount()) return;  // budgets in instructions need -icount
  const cortex_m::InstructionClock clock(m.icount_shift());
  for (const std::uint64_t budget : kBudgets) {
    PlannerSettings<T> settings;
    settings.sqp.time_budget_us = budget;  // in the clock's units: instructions
    if (planner.setup(settings) != Status::solved) {
      m.fail("planner setup refused a time budget");
      return;
    }
    std::uint64_t rng = kRandomTaskSeed;
    std::uint64_t worst = 0, total = 0;
    int worst_task = -1, cut = 0, cut_safe = 0, solved = 0;
    for (int k = 0; k < tasks; ++k) {
      typename Planner::Vec2 s0, goal;
      draw_random_task(rng, s0, goal);
      Plan<T, N> plan;
      Status st = Status::numerical_failure;
      const std::uint64_t spent = m.count([&] { st = planner.plan(s0, goal, plan, clock); });
      keep(plan);
      total += spent;
      const std::uint64_t over = spent > budget ? spent - budget : 0;
      if (over > worst || worst_task < 0) {
        worst = over;
        worst_task = k;
      }
      solved += st == Status::solved ? 1 : 0;
      if (st == Status::time_limit) {
        ++cut;
        cut_safe += plan.first_action_safe ? 1 : 0;
      }
    }
    const std::uint64_t target = budget / 10 + 50000;
    cortex_m::Line line;
    line << "  measure " << m.name() << ", budget " << budget << " instructions: " << static_cast<unsigned>(tasks)
         << " cold plans, " << static_cast<unsigned>(solved) << " solved, " << static_cast<unsigned>(cut)
         << " cut short (time_limit), " << static_cast<unsigned>(cut_safe) << " of them with a safe first action";
    line.flush();
    line << "    mean " << (tasks > 0 ? total / static_cast<unsigned>(tasks) : 0) << ", worst overshoot " << worst
         << " (task " << worst_task << "); target 10 % + 50000 = " << target << ": "
         << (worst <= target ? "within" : "MISSED");
    line.flush();
    if (worst > target) m.fail("a plan overran its instruction budget by more than 10 % + 50 000");
  }
  // Leave the planner as the other measurements expect it: default settings, no budget.
  if (planner.setup(PlannerSettings<T>{}) != Status::solved) m.fail("planner setup refused the default settings");
}

}  // namespace fmp::selftest
#endif
