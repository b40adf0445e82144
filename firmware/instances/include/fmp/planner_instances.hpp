// Explicit instantiation declarations of the planners in fmp::planner_instances
// (firmware/instances): a unit that includes this header before it uses one of them links the
// library's compiled solve instead of compiling its own.
#pragma once
#include "fmp/footstep_planner.hpp"

namespace fmp {

extern template class FootstepPlanner<double, 1>;
extern template class FootstepPlanner<double, 2>;
extern template class FootstepPlanner<double, 3>;
extern template class FootstepPlanner<double, 4>;
extern template class FootstepPlanner<double, 5>;
extern template class FootstepPlanner<double, 6>;
extern template class FootstepPlanner<float, 1>;
extern template class FootstepPlanner<float, 2>;
extern template class FootstepPlanner<float, 3>;
extern template class FootstepPlanner<float, 4>;
extern template class FootstepPlanner<float, 5>;
extern template class FootstepPlanner<float, 6>;

}  // namespace fmp
