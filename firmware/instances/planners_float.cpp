// The float planners of fmp/planner_instances.hpp.
#include "fmp/planner_instances.hpp"

namespace fmp {

template class FootstepPlanner<float, 1>;
template class FootstepPlanner<float, 2>;
template class FootstepPlanner<float, 3>;
template class FootstepPlanner<float, 4>;
template class FootstepPlanner<float, 5>;
template class FootstepPlanner<float, 6>;

}  // namespace fmp
