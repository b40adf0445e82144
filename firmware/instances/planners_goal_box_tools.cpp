// The goal-box planners of fmp/planner_instances.hpp that only the host tools use (plan and
// evaluate --goal-tolerance, double; evaluate's closed loop plans horizons 1 to 4): compiled in
// builds with FMP_BUILD_HOST_TOOLS.
#include "fmp/planner_instances.hpp"

namespace fmp {

template class FootstepPlanner<double, 1, models::ReturnMapModel, models::FailureMarginModel, GoalMode::box>;
template class FootstepPlanner<double, 2, models::ReturnMapModel, models::FailureMarginModel, GoalMode::box>;
template class FootstepPlanner<double, 4, models::ReturnMapModel, models::FailureMarginModel, GoalMode::box>;

}  // namespace fmp
