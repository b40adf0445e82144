// The float planners of fmp/planner_instances.hpp that only the host tools use (plan
// --precision float at any horizon): compiled in builds with FMP_BUILD_HOST_TOOLS, but not in
// the sanitizer build, whose tests do not run them.
#include "fmp/planner_instances.hpp"

namespace fmp {

template class FootstepPlanner<float, 1>;
template class FootstepPlanner<float, 2>;
template class FootstepPlanner<float, 5>;
template class FootstepPlanner<float, 6>;

}  // namespace fmp
