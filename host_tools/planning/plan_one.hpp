// One plan by a per-thread planner, shared by the exact-goal and goal-box dispatchers.
#pragma once
#include <memory>
#include <stdexcept>
#include <type_traits>

#include "fmp/clock.hpp"
#include "fmp/footstep_planner.hpp"
#include "planning/planning.hpp"

namespace fmp::host {

// The sanitizer build (FMP_TESTED_PLANNERS_ONLY) has only the planners its tests run
// (firmware/instances/CMakeLists.txt): float at horizons 3 and 4, goal boxes up to horizon 4.
template <typename Scalar, int N, GoalMode Goal>
constexpr bool planner_built() {
#if FMP_TESTED_PLANNERS_ONLY
  if (Goal == GoalMode::box) return N <= 4;
  return std::is_same<Scalar, double>::value || N == 3 || N == 4;
#else
  return true;
#endif
}

template <typename Scalar, int N, GoalMode Goal = GoalMode::exact>
PlanRecord plan_n(const PlannerSettings<Scalar>& settings, double y0, double xd0, double yg, double xdg,
                  bool warm) {
  if constexpr (!planner_built<Scalar, N, Goal>()) {
    throw std::invalid_argument("this build (FMP_TESTED_PLANNERS_ONLY, the sanitizer build) has no planner for "
                                "this precision, horizon and goal mode");
  } else {
    using Planner = FootstepPlanner<Scalar, N, models::ReturnMapModel, models::FailureMarginModel, Goal>;
    // One planner per thread and horizon: the planner holds the SQP workspace (and the warm
    // start), and is far too large for a stack frame.
    thread_local std::unique_ptr<Planner> planner;
    if (!planner) planner = std::make_unique<Planner>();
    Plan<Scalar, N> out;
    const Status s = planner->setup(settings);
    if (s != Status::solved) {
      out.status = s;
      return to_record(out);
    }
    const typename Planner::Vec2 s0{Scalar(y0), Scalar(xd0)}, g{Scalar(yg), Scalar(xdg)};
    // The status is also in out.status, which to_record reports.
    if (warm)
      static_cast<void>(planner->replan(s0, g, out, SteadyClock{}));
    else
      static_cast<void>(planner->plan(s0, g, out, SteadyClock{}));
    return to_record(out);
  }
}

}  // namespace fmp::host
