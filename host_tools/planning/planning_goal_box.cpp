// The GoalMode::box dispatch of plan_task (the planners are in fmp::planner_instances). Double
// only: six more planners cost about a minute of compile time per build, and the float
// goal-box planner is tested in the firmware's own tests (tests/planner/test_goal_box.cpp).
#include <stdexcept>
#include <string>

#include "fmp/planner_instances.hpp"
#include "planning/plan_one.hpp"
#include "planning/planning.hpp"

namespace fmp::host {

template <typename Scalar>
PlanRecord plan_task_goal_box(int horizon, const PlannerSettings<Scalar>& settings, double y0, double xd0,
                              double yg, double xdg, bool warm) {
  constexpr GoalMode box = GoalMode::box;
  switch (horizon) {
    case 1: return plan_n<Scalar, 1, box>(settings, y0, xd0, yg, xdg, warm);
    case 2: return plan_n<Scalar, 2, box>(settings, y0, xd0, yg, xdg, warm);
    case 3: return plan_n<Scalar, 3, box>(settings, y0, xd0, yg, xdg, warm);
    case 4: return plan_n<Scalar, 4, box>(settings, y0, xd0, yg, xdg, warm);
    case 5: return plan_n<Scalar, 5, box>(settings, y0, xd0, yg, xdg, warm);
    case 6: return plan_n<Scalar, 6, box>(settings, y0, xd0, yg, xdg, warm);
    default: throw std::invalid_argument("horizon must be 1.." + std::to_string(kMaxHorizon));
  }
}
template PlanRecord plan_task_goal_box<double>(int, const PlannerSettings<double>&, double, double, double, double,
                                               bool);
template <>
PlanRecord plan_task_goal_box<float>(int, const PlannerSettings<float>&, double, double, double, double, bool) {
  throw std::invalid_argument("goal-box planning in the host tools is double only (no --precision float)");
}

}  // namespace fmp::host
