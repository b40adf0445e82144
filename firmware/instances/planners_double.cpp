// The double planners of fmp/planner_instances.hpp.
#include "fmp/planner_instances.hpp"

namespace fmp {

template class FootstepPlanner<double, 1>;
template class FootstepPlanner<double, 2>;
template class FootstepPlanner<double, 3>;
template class FootstepPlanner<double, 4>;
template class FootstepPlanner<double, 5>;
template class FootstepPlanner<double, 6>;

}  // namespace fmp
