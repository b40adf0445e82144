// The planner-only image: what the product would flash. One FootstepPlanner<float, 4>
// (committed models, default settings: margin constraints on, state objective) plans the
// self-test's fixed tasks (selftest/planner_checks.hpp), prints each plan, and under -icount
// measures instructions per cold plan() and warm replan() of each task; the runner prints the
// stack high-water mark; exit status = number of failures (semihosting).
//
// The planner object is STATIC (.bss): sizeof(planner) is then part of the image's static
// RAM that size(1) and the linker report, and the stack high-water mark is the call depth of
// plan() alone (the solver's temporaries). RAM needed = .data + .bss + stack high-water mark
// (cmake/fmp_size_report.cmake); a planner on the stack would move the same bytes from .bss
// into the high-water mark.
//
// Same command line as the self-test image (selftest/runner.cpp): icount=S, only=, skip=,
// nochecks, tasks=K (the deadline sweep's task count).
#include "fmp/cortex_m/text.hpp"
#include "planner_checks.hpp"
#include "runner.hpp"

namespace {

using namespace fmp::selftest;

using Planner = fmp::FootstepPlanner<float, 4>;
Planner planner;  // static: see the top of this file

// The target for a 4-step solve (reported by the measurement, not checked).
constexpr std::uint64_t kInstructionTarget = 3000000;

void check_n4_float(Checker& c) {
  fmp::cortex_m::Line line = c.note();
  line << "sizeof(FootstepPlanner<float, 4>) " << static_cast<unsigned>(sizeof(Planner))
       << " B (static, .bss), of which workspace + result "
       << static_cast<unsigned>(planner.workspace_bytes()) << " B";
  line.flush();
  check_planner(c, planner, kFloatN4Unsolved);  // 0: see planner_checks.hpp
}
void measure_n4_float(Meter& m) {
  measure_planner(m, planner, kPlannerTaskCount, kInstructionTarget);
  measure_planner_random(m, planner, kMaxRandomTasks, kInstructionTarget);
}

constexpr Check kChecks[] = {
    {"planner.n4.float", check_n4_float},
};
// Deadlines: 64 tasks per budget by default, tasks=K on the command line for more.
void measure_n4_float_deadline(Meter& m) { measure_planner_deadline(m, planner, m.tasks_or(64)); }

constexpr Measurement kMeasurements[] = {
    {"planner.n4.float", measure_n4_float},
    {"deadline.n4.float", measure_n4_float_deadline},
};

}  // namespace

int main() {
  return run_image("fmp planner image: FootstepPlanner<float, 4>, Cortex-M7 (mps2-an500), fpv5-d16, no heap",
                   kChecks, kMeasurements);
}
