// Host-side helpers around the firmware planner: a steady clock, run-time dispatch over the
// compile-time horizon, and plan rows as text. Shared by `plan`, the evaluation and the HIL.
#pragma once
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "fmp/footstep_planner.hpp"

namespace fmp::host {

struct SteadyClock {
  std::uint64_t now_us() const noexcept {
    return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                          std::chrono::steady_clock::now().time_since_epoch())
                                          .count());
  }
};

constexpr int kMaxHorizon = 6;

// A plan with the horizon erased (for tools that choose N at run time).
struct PlanRecord {
  Status status = Status::bad_input;
  int horizon = 0;
  std::vector<double> y, xd;          // s_0..s_N
  std::vector<double> alpha, dL;      // a_0..a_{N-1}
  std::vector<double> margins, footsteps;
  double min_margin = 0, max_violation = 0, objective = 0;
  int iterations = 0;
  std::uint64_t solve_us = 0;
  bool first_action_safe = false;     // Plan::first_action_safe
  bool goal_relaxed = false;          // Plan::goal_relaxed
};

template <typename Scalar, int N>
PlanRecord to_record(const Plan<Scalar, N>& p) {
  PlanRecord r;
  r.status = p.status;
  r.horizon = N;
  for (int n = 0; n <= N; ++n) {
    r.y.push_back(double(p.states(0, n)));
    r.xd.push_back(double(p.states(1, n)));
  }
  for (int n = 0; n < N; ++n) {
    r.alpha.push_back(double(p.actions(0, n)));
    r.dL.push_back(double(p.actions(1, n)));
    r.margins.push_back(double(p.margins(n)));
    r.footsteps.push_back(double(p.footsteps(n)));
  }
  r.min_margin = double(p.min_margin);
  r.max_violation = double(p.max_violation);
  r.objective = double(p.objective);
  r.iterations = p.iterations;
  r.solve_us = p.solve_us;
  r.first_action_safe = p.first_action_safe;
  r.goal_relaxed = p.goal_relaxed;
  return r;
}

// Plans one task with a per-thread planner of horizon N (1..kMaxHorizon) and Scalar.
// `warm` replans from the thread's previous solution (receding horizon). Settings with a goal
// tolerance (PlannerSettings::goal_tolerance_y, _xd) are planned by a GoalMode::box planner.
template <typename Scalar>
PlanRecord plan_task(int horizon, const PlannerSettings<Scalar>& settings, double y0, double xd0, double yg,
                     double xdg, bool warm = false);
// The same with a GoalMode::box planner whatever the settings (plan_task's dispatch target).
// Double only: the float version throws std::invalid_argument.
template <typename Scalar>
PlanRecord plan_task_goal_box(int horizon, const PlannerSettings<Scalar>& settings, double y0, double xd0,
                              double yg, double xdg, bool warm = false);
template <>
PlanRecord plan_task_goal_box<float>(int horizon, const PlannerSettings<float>& settings, double y0, double xd0,
                                     double yg, double xdg, bool warm);

// Header and row of the `plan` tool's CSV.
std::string plan_csv_header(int horizon);
std::string plan_csv_row(const PlanRecord& r);

}  // namespace fmp::host
