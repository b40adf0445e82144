// The README's example: plan four hops from one apex state to a goal apex state.
#include <cstdio>

#include <fmp/footstep_planner.hpp>
#include <fmp/version.hpp>

int main() {
  static fmp::FootstepPlanner<double, 4> planner;  // all memory is inside; static: ~32 kB
  if (planner.setup(fmp::PlannerSettings<double>{}) != fmp::Status::solved) return 2;

  const Eigen::Vector2d start(1.05, 0.3), goal(1.08, 0.6);  // apex (height, forward speed)
  fmp::Plan<double, 4> plan;
  const fmp::Status status = planner.plan(start, goal, plan);
  std::printf("fmp %s: %s in %d iterations\n", fmp::version_string, fmp::to_string(status), plan.iterations);
  if (status != fmp::Status::solved) return 1;
  for (int n = 0; n < 4; ++n)
    std::printf("hop %d: leg angle %.4f, extension %.4f, margin %.4f\n", n, plan.actions(0, n), plan.actions(1, n),
                plan.margins(n));
  // The last apex is the goal, within the planner's tolerance.
  return (plan.states.col(4) - goal).cwiseAbs().maxCoeff() <= 1e-6 ? 0 : 3;
}
