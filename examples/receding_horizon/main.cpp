// Receding horizon against the true aSLIP simulator: plan the hops left to the goal, execute
// the first action, replan from the apex where the hopper really landed, one hop fewer each
// time. Replanning absorbs the learned models' error; the goal is due at the fourth apex.
#include <cmath>
#include <cstdio>

#include <fmp/footstep_planner.hpp>

#include "sim/aslip.hpp"

// One pass of the loop with N hops left. False if the planner finds no plan or the hop fails.
template <int N>
bool hop(Eigen::Vector2d& apex, const Eigen::Vector2d& goal) {
  static fmp::FootstepPlanner<double, N> planner;  // one per horizon; static: large
  static fmp::Plan<double, N> plan;
  if (planner.setup(fmp::PlannerSettings<double>{}) != fmp::Status::solved) return false;
  const fmp::Status status = planner.plan(apex, goal, plan);
  if (status != fmp::Status::solved) {
    std::printf("%d hops left: %s\n", N, fmp::to_string(status));
    return false;
  }
  const double alpha = plan.actions(0, 0), dL = plan.actions(1, 0);
  const fmp::sim::StepResult step = fmp::sim::step(fmp::sim::Params{}, apex.x(), apex.y(), alpha, dL);
  if (step.status != fmp::sim::StepStatus::valid) {
    std::printf("%d hops left: the hop failed (%s)\n", N, fmp::sim::to_string(step.status));
    return false;
  }
  std::printf("%d hops left: alpha %.4f dL %.4f -> apex (%.4f, %.4f), planned (%.4f, %.4f)\n", N, alpha, dL,
              step.y1, step.xd1, plan.states(0, 1), plan.states(1, 1));
  apex = Eigen::Vector2d(step.y1, step.xd1);
  return true;
}

int main() {
  Eigen::Vector2d apex(1.05, 0.3);  // (height, forward speed), nondimensional
  const Eigen::Vector2d goal(1.08, 0.6);
  const bool hopped = hop<4>(apex, goal) && hop<3>(apex, goal) && hop<2>(apex, goal) && hop<1>(apex, goal);
  // Reached: within 0.01 of the goal height and 0.02 of its speed.
  const bool reached = hopped && std::abs(apex.x() - goal.x()) <= 0.01 && std::abs(apex.y() - goal.y()) <= 0.02;
  std::printf("final apex (%.4f, %.4f), goal (%.4f, %.4f): %s\n", apex.x(), apex.y(), goal.x(), goal.y(),
              reached ? "reached" : "missed");
  return reached ? 0 : 1;
}
