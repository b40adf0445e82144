// The ground truth of a planning task, from the true simulator alone: does an N-step action
// sequence exist that is valid at every step and ends within the goal tolerance?
//
//   feasible                a witness sequence was found; it is replayed and checked, so the
//                           verdict cannot be wrong
//   below_touchdown_height  y0 <= cos(widest alpha): the foot is already at the ground at the
//                           apex for every leg angle in the box, so no first step is valid
//   no_valid_first_action   no action of a grid over the action box gives a valid first step
//                           (with its apex in the state box when N > 1), nor of a grid five
//                           times finer; wrong only if a valid action hides between its points
//   not_found               the search found no witness; the goal may be unreachable, or the
//                           search may have missed it (see docs/design-notes.md for how often)
//
// Validity is the evaluation's: every step valid in the simulator and every intermediate apex
// s_1..s_{N-1} in the state box (the planner's own constraints); the goal tolerance is the
// robot's (the paper's: |y_N - y_g| <= 0.01, |xd_N - xd_g| <= 0.02).
//
// The search: seeds from the learned planner (with and without margins, both objectives) and
// from seeded random valid rollouts, each refined by Levenberg-Marquardt on the goal error of
// the simulated rollout, with finite-difference Jacobians through the simulator. Deterministic:
// the random seeds derive from the task's values, not from a global state.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "robot/description.hpp"
#include "sim/aslip.hpp"

namespace fmp::feasibility {

enum class Verdict : std::uint8_t { feasible = 0, below_touchdown_height, no_valid_first_action, not_found };
const char* to_string(Verdict v);

struct Settings {
  int random_seeds = 256;     // random seeds refined after the planner's (see docs/design-notes.md)
  int lm_iterations = 30;     // Levenberg-Marquardt iterations per seed
  int first_step_grid_alpha = 49, first_step_grid_dl = 21;  // the first-step grid (then 5x finer)
  bool planner_seeds = true;  // seed with the learned planner's plans (needs models of this robot)
  // The robot: its simulator, state-action box and goal tolerance.
  robot::Model robot = robot::builtin_model();
};
// Empty if valid, otherwise which field is wrong and why.
std::string validate(const Settings& s);

struct Result {
  Verdict verdict = Verdict::not_found;
  std::vector<double> alpha, dL;  // the witness (feasible only)
  double y = 0, xd = 0;           // s_N of the witness
  int seeds_tried = 0;            // seeds refined before the verdict
  int found_by_seed = -1;         // index of the seed that gave the witness (the planner's seeds first)
  bool found_by_planner = false;  // that seed was a learned planner's plan
  long simulator_steps = 0;       // cost of the verdict
};

// The verdict for reaching (yg, xdg) from apex (y0, xd0) in exactly `horizon` steps (1..6).
Result decide(double y0, double xd0, double yg, double xdg, int horizon, const Settings& settings = {});

// Replays `alpha`, `dL` from (y0, xd0): true if every step is valid and s_1..s_{N-1} are in the
// state box; the final apex goes to (y, xd).
bool rollout(const robot::Model& robot, double y0, double xd0, const std::vector<double>& alpha,
             const std::vector<double>& dL, double& y, double& xd, long* steps = nullptr);

}  // namespace fmp::feasibility
