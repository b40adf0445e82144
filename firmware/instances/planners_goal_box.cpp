// The goal-box planners of fmp/planner_instances.hpp that the tests use.
#include "fmp/planner_instances.hpp"

namespace fmp {

template class FootstepPlanner<double, 3, models::ReturnMapModel, models::FailureMarginModel, GoalMode::box>;
template class FootstepPlanner<float, 3, models::ReturnMapModel, models::FailureMarginModel, GoalMode::box>;

}  // namespace fmp
