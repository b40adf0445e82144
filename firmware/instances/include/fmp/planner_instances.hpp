// Explicit instantiation declarations of the planners in fmp::planner_instances
// (firmware/instances): a unit that includes this header before it uses one of them links the
// library's compiled solve instead of compiling its own. The ones marked "tools" are compiled
// only in builds with the host tools (FMP_BUILD_HOST_TOOLS), which alone use them; "tools,
// untested" ones not in the sanitizer build either.
#pragma once
#include "fmp/footstep_planner.hpp"

namespace fmp {

extern template class FootstepPlanner<double, 1>;
extern template class FootstepPlanner<double, 2>;
extern template class FootstepPlanner<double, 3>;
extern template class FootstepPlanner<double, 4>;
extern template class FootstepPlanner<double, 5>;
extern template class FootstepPlanner<double, 6>;
extern template class FootstepPlanner<float, 1>;  // tools, untested
extern template class FootstepPlanner<float, 2>;  // tools, untested
extern template class FootstepPlanner<float, 3>;
extern template class FootstepPlanner<float, 4>;
extern template class FootstepPlanner<float, 5>;  // tools, untested
extern template class FootstepPlanner<float, 6>;  // tools, untested

// Goal-box planners (GoalMode::box).
extern template class FootstepPlanner<double, 1, models::ReturnMapModel, models::FailureMarginModel,
                                      GoalMode::box>;  // tools
extern template class FootstepPlanner<double, 2, models::ReturnMapModel, models::FailureMarginModel,
                                      GoalMode::box>;  // tools
extern template class FootstepPlanner<double, 3, models::ReturnMapModel, models::FailureMarginModel, GoalMode::box>;
extern template class FootstepPlanner<double, 4, models::ReturnMapModel, models::FailureMarginModel,
                                      GoalMode::box>;  // tools
extern template class FootstepPlanner<double, 5, models::ReturnMapModel, models::FailureMarginModel,
                                      GoalMode::box>;  // tools, untested
extern template class FootstepPlanner<double, 6, models::ReturnMapModel, models::FailureMarginModel,
                                      GoalMode::box>;  // tools, untested
extern template class FootstepPlanner<float, 3, models::ReturnMapModel, models::FailureMarginModel, GoalMode::box>;

}  // namespace fmp
