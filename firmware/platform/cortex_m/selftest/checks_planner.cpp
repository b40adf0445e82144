// The footstep planner (fmp/footstep_planner.hpp) on the target: a fixed set of tasks for
// N = 3 and 4, float and double; checks status, the constraints at the solution and the
// states' box, and measures instructions per cold plan() and warm replan()
// (planner_checks.hpp, shared with the planner-only image planner_image/).
// The planner objects live on the stack (their sizeof is printed): the stack high-water mark
// of the run is the RAM the largest of them needs.
#include "checks.hpp"

#ifdef FMP_SELFTEST_HAVE_PLANNER
#include "planner_checks.hpp"

namespace fmp::selftest {
namespace {

template <typename T, int N>
void check_on_stack(Checker& c, int allowed_unsolved = 0) {
  FootstepPlanner<T, N> planner;
  check_planner(c, planner, allowed_unsolved);
}
template <typename T, int N>
void measure_on_stack(Meter& m) {
  FootstepPlanner<T, N> planner;
  measure_planner(m, planner);
}

}  // namespace

void check_planner_n3_float(Checker& c) { check_on_stack<float, 3>(c); }
void check_planner_n3_double(Checker& c) { check_on_stack<double, 3>(c); }
// kFloatN4Unsolved (planner_checks.hpp): the former float N = 4 line-search defect, now 0.
void check_planner_n4_float(Checker& c) { check_on_stack<float, 4>(c, kFloatN4Unsolved); }
void check_planner_n4_double(Checker& c) { check_on_stack<double, 4>(c); }
void measure_planner_n3_float(Meter& m) { measure_on_stack<float, 3>(m); }
void measure_planner_n3_double(Meter& m) { measure_on_stack<double, 3>(m); }
void measure_planner_n4_float(Meter& m) { measure_on_stack<float, 4>(m); }
void measure_planner_n4_double(Meter& m) { measure_on_stack<double, 4>(m); }

}  // namespace fmp::selftest
#endif
