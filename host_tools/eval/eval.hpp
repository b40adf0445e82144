// The planning evaluation of spec §7 (paper §V-B, Table I): random tasks, the eight planner
// variants, the true-simulator judge, per-cell statistics and the Table I writer.
//
//   tasks     s_0 and s_goal uniform in the state box; task i depends only on (seed, i), so
//             the draw is deterministic and independent of the task count and thread count
//   cells     N = 3, 4  x  state objective / none  x  margin / no margin (Table I's columns)
//   judge     declared infeasible (solver status != solved), invalid solution (a planned pair
//             (s_n, a_n) fails in the simulator), valid solution; plus the stricter open-loop
//             replay of a_0..a_{N-1} from s_0 and, when it succeeds, the goal error it reaches
//             in the H-norm sqrt(d' H d), H = the robot's objective weights (the paper's:
//             diag(6.25, 0.25))
//   closed    the closed loop with a shrinking horizon (run_closed_loop): the plan is executed
//             hop by hop in the simulator, replanned from the true apex each time
#pragma once
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "feasibility/feasibility.hpp"
#include "fmp/footstep_planner.hpp"
#include "planning/planning.hpp"
#include "robot/description.hpp"
#include "sim/aslip.hpp"

namespace fmp::eval {

struct Task {
  int id = 0;
  double y0 = 0, xd0 = 0, yg = 0, xdg = 0;
};

// Task i of `seed`: its own splitmix64 stream, so the draw is reproducible and does not depend
// on `count` or on the thread count. s_0 and the goal are uniform in the robot's state box.
Task draw_task(std::uint64_t seed, int id, const robot::Model& robot = robot::builtin_model());
std::vector<Task> draw_tasks(std::size_t count, std::uint64_t seed, const robot::Model& robot = robot::builtin_model());

enum class SolverKind : std::uint8_t { sqp = 0, ipopt = 1 };
const char* to_string(SolverKind s);

struct Cell {
  int horizon = 3;
  PlannerObjective objective = PlannerObjective::state;
  bool margin = true;
  // Both > 0: the SQP plans to a goal box (GoalMode::box, PlannerSettings::goal_tolerance_y,
  // _xd); 0: to the exact goal. Not part of the cell's name: a run uses one for all cells.
  double goal_tolerance_y = 0, goal_tolerance_xd = 0;
};
// Table I's eight cells, in the paper's order: N = 3 then 4; state objective then none;
// margin then no margin.
std::vector<Cell> table1_cells();
std::string cell_name(const Cell& c);          // "N3/state/margin"
std::string cell_row_name(const Cell& c);      // "3 steps, state objective"
PlannerSettings<double> cell_settings(const Cell& c, double epsilon);

// The paper's Table I entry for a cell (percentages and mean seconds).
struct PaperEntry {
  double infeasible, invalid, valid, mean_s;
};
PaperEntry paper_entry(const Cell& c);

enum class Outcome : std::uint8_t { infeasible = 0, invalid = 1, valid = 2 };
const char* to_string(Outcome o);

struct Judgement {
  Outcome outcome = Outcome::infeasible;
  // Pairwise check of the planned (s_n, a_n): the first failing pair (any plan, also declared
  // infeasible ones, for diagnostics); -1 if every pair is valid.
  int pair_fail_step = -1;
  sim::StepStatus pair_fail_status = sim::StepStatus::valid;
  // Open-loop replay of a_0..a_{N-1} from s_0 in the simulator.
  bool replay_ok = false;
  int replay_fail_step = -1;
  sim::StepStatus replay_fail_status = sim::StepStatus::valid;
  double replay_y = std::numeric_limits<double>::quiet_NaN();   // s_N reached by the replay
  double replay_xd = std::numeric_limits<double>::quiet_NaN();
  // H-norm of (replayed s_N - goal); NaN unless the replay succeeded.
  double goal_error = std::numeric_limits<double>::quiet_NaN();
};

// H-norm sqrt(H_y dy^2 + H_xd dxd^2) with the robot's objective weights (the paper's: 6.25, 0.25).
double goal_norm(double dy, double dxd, const robot::Model& robot = robot::builtin_model());

// Judges a plan with the true simulator. `solved` is whether the solver reported success.
Judgement judge(const host::PlanRecord& plan, bool solved, double yg, double xdg,
                const robot::Model& robot = robot::builtin_model());

// Hops at horizon 1 allowed after the goal was due, when it was not reached at hop N.
inline constexpr int kClosedLoopExtraHops = 2;

// The closed loop's test: the apex lands within the robot's goal tolerance (the paper's:
// |dy| <= 0.01, |dxd| <= 0.02).
bool within_goal_tolerance(double y, double xd, double yg, double xdg,
                           const robot::Model& robot = robot::builtin_model());

// reached: within the goal tolerance at hop N or one of the extra hops; fell: a hop failed in
// the simulator; gave_up: the planner declared the task infeasible before hop N; missed: the
// hops ran out (or the planner gave up in the extra hops) away from the goal.
enum class LoopOutcome : std::uint8_t { not_run = 0, reached = 1, missed = 2, fell = 3, gave_up = 4 };
const char* to_string(LoopOutcome o);

struct ClosedLoop {
  LoopOutcome outcome = LoopOutcome::not_run;
  int hops = 0;  // hops executed
  int previous_plan_hops = 0;  // hops that executed the last solved plan's next action (replan failed)
  int max_margin_hops = 0;     // hops that executed the node's max-margin fallback (margin cells)
  sim::StepStatus fall_status = sim::StepStatus::valid;
  double y = std::numeric_limits<double>::quiet_NaN();  // the last apex reached
  double xd = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> alpha, dL;  // the actions executed, hop by hop
};

// Executes a task closed loop with the firmware SQP: at hop k (k = 0..N-1) it plans N - k hops
// from the true apex, executes the first action in the simulator, and repeats; the goal is due
// at hop N, then up to kClosedLoopExtraHops hops at horizon 1 follow while it is not reached.
// When a replan fails under way, the hop does what the planner node does (fmp/node.hpp): the
// next action of the last plan that solved if its learned margin at the true apex is >= epsilon
// and its predicted apex stays in the box, else the action of greatest margin. A first plan
// that fails gives the task up. The no-margin cells have no margin to check with: they take the
// last plan's next action unchecked, and give up without one. fallback_epsilon is that check's
// threshold (the node's NodeConfig::fallback_epsilon); NaN: epsilon, the node's default.
ClosedLoop run_closed_loop(const Task& t, const Cell& c, double epsilon,
                           const robot::Model& robot = robot::builtin_model(),
                           double fallback_epsilon = std::numeric_limits<double>::quiet_NaN());

// Why a truly feasible task has no valid plan (the ground truth's witness W tells them apart):
//   margin      the learned margin rules W out: M(s_n, a_n) < epsilon at a true state of W
//               (margin cells only): the margin's conservatism
//   return_map  the learned return map, rolled out from s_0 with W's actions, ends outside the
//               goal tolerance: the model's dynamics do not admit W
//   local       the models admit W, yet the solver declared the task infeasible: a local verdict
//   invalid     the solver returned a plan that fails in the simulator
enum class LossCause : std::uint8_t { none = 0, margin, return_map, local, invalid };
const char* to_string(LossCause c);
LossCause classify_loss(const Judgement& j, const feasibility::Result& truth, const Cell& c, double epsilon,
                        double y0, double xd0, double yg, double xdg,
                        const robot::Model& robot = robot::builtin_model());

// One solve of one task in one cell by one solver.
struct Result {
  host::PlanRecord plan;
  std::string solver_status;  // the solver's own status name
  Judgement judgement;
  double solve_us = 0;
  ClosedLoop loop;  // SQP only, when the evaluation runs the closed loop
  LossCause loss = LossCause::none;  // with the ground truth: why a feasible task was lost
};

// Runs fn(i) for i in [0, n) on `threads` workers taking one index at a time (results go in
// per-index slots, so the outcome does not depend on the thread count).
void parallel_tasks(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& fn);

// Statistics of one cell for one solver.
struct CellStats {
  Cell cell;
  SolverKind solver = SolverKind::sqp;
  int tasks = 0;
  int infeasible = 0, invalid = 0, valid = 0;
  int valid_replay_failed = 0;   // valid plans whose open-loop replay fails
  int iteration_limit = 0;       // declared infeasible because the iteration cap was hit
  double mean_ms = 0, median_ms = 0, p99_ms = 0;
  double median_iterations = 0;
  double median_goal_error = std::numeric_limits<double>::quiet_NaN();  // valid, replay ok
  // Closed loop (tasks where it ran): outcomes.
  int loop_run = 0, loop_reached = 0, loop_missed = 0, loop_fell = 0, loop_gave_up = 0;
  int loop_previous_plan_hops = 0;
  int loop_max_margin_hops = 0;
  // Against the ground truth (tasks where it ran): feasible tasks, and what became of them.
  int truth_run = 0, truly_feasible = 0, valid_and_feasible = 0, reached_and_feasible = 0;
  int lost_margin = 0, lost_return_map = 0, lost_local = 0, lost_invalid = 0;
  int valid_not_found = 0;  // valid plans on tasks the search found no witness for (its misses)
};
// `truth` (optional, one per result, same order): the ground truth of each result's task.
CellStats summarize(const Cell& c, SolverKind s, const std::vector<const Result*>& results,
                    const std::vector<const feasibility::Result*>& truth = {});

// Percentages of (a, b, c) out of a + b + c in tenths of a percent, rounded by largest
// remainder so that they add up to exactly 1000 (100.0 %).
void percent_tenths(int a, int b, int c, int out[3]);
std::string tenths_text(int tenths);  // 254 -> "25.4"

// Table I in the paper's layout: rows horizon x objective, columns margin / no margin, each
// infeasible / invalid / valid % and mean solve time, with the paper's numbers beside.
// `stats` holds the eight cells of one solver (any order).
std::string table1_markdown(const std::vector<CellStats>& stats, const std::string& title);

// Quantile (linear interpolation) of a copy of `v`; NaN if empty.
double quantile(std::vector<double> v, double q);

}  // namespace fmp::eval
