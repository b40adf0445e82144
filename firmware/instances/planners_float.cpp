// The float planners of fmp/planner_instances.hpp that the tests use (see planners_float_tools.cpp).
#include "fmp/planner_instances.hpp"

namespace fmp {

template class FootstepPlanner<float, 3>;
template class FootstepPlanner<float, 4>;

}  // namespace fmp
