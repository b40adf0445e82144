// The goal-box planners of fmp/planner_instances.hpp for plan --horizon 5 and 6 (host tools
// only, and not in the sanitizer build, whose tests do not run them).
#include "fmp/planner_instances.hpp"

namespace fmp {

template class FootstepPlanner<double, 5, models::ReturnMapModel, models::FailureMarginModel, GoalMode::box>;
template class FootstepPlanner<double, 6, models::ReturnMapModel, models::FailureMarginModel, GoalMode::box>;

}  // namespace fmp
