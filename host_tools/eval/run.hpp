// Runs the evaluation: every task in every cell with the chosen solvers, judged by the
// simulator. Parallel over tasks; every result lands in its own slot, so everything but the
// timings is independent of the thread count.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "eval/eval.hpp"
#include "eval/ipopt_planner.hpp"

namespace fmp::eval {

struct EvalConfig {
  std::size_t tasks = 1000;
  std::uint64_t seed = 1;
  double epsilon = PlannerSettings<double>{}.epsilon;
  std::vector<SolverKind> solvers{SolverKind::sqp};
  unsigned threads = 2;
  IpoptOptions ipopt{};
  std::vector<Cell> cells = table1_cells();
  bool closed_loop = true;  // also run every task closed loop (SQP only; run_closed_loop)
  // The closed loop's check of a previous plan's action (run_closed_loop); NaN: epsilon.
  double fallback_epsilon = std::numeric_limits<double>::quiet_NaN();
  bool ground_truth = true;  // decide every task's feasibility with the simulator alone
  feasibility::Settings feasibility{};  // its robot is replaced by `robot` when the run starts
  // The robot: tasks are drawn from its state box, plans judged by its simulator and goal
  // tolerance. The planners are the build's: their models must be this robot's.
  robot::Model robot = robot::builtin_model();
  // Called (from a worker, serialised) after each finished task with the count done so far.
  std::function<void(std::size_t)> progress;
};

// Solves one task in one cell with one solver and judges the plan.
// With `closed_loop` (SQP only) the task is also run closed loop (run_closed_loop).
Result solve_and_judge(const Task& t, const Cell& c, SolverKind s, double epsilon, const IpoptOptions& ipopt,
                       const robot::Model& robot = robot::builtin_model(), bool closed_loop = false,
                       double fallback_epsilon = std::numeric_limits<double>::quiet_NaN());

struct EvalRun {
  EvalConfig config;
  std::vector<Task> tasks;
  std::vector<Result> results;  // [(task * cells + cell) * solvers + solver]
  // With config.ground_truth: [task * (kMaxHorizon + 1) + horizon], for the cells' horizons.
  std::vector<feasibility::Result> truth;
  std::vector<bool> truth_done;
  double wall_seconds = 0, truth_seconds = 0;

  // The ground truth of a task for a horizon, or nullptr when it was not decided.
  const feasibility::Result* truth_of(std::size_t task, int horizon) const {
    const std::size_t i = task * std::size_t(host::kMaxHorizon + 1) + std::size_t(horizon);
    return i < truth_done.size() && truth_done[i] ? &truth[i] : nullptr;
  }

  std::size_t index(std::size_t task, std::size_t cell, std::size_t solver) const {
    return (task * config.cells.size() + cell) * config.solvers.size() + solver;
  }
  const Result& at(std::size_t task, std::size_t cell, std::size_t solver) const {
    return results[index(task, cell, solver)];
  }
  // Position of a solver / cell in the config, or -1.
  int solver_slot(SolverKind s) const;
  int cell_slot(const Cell& c) const;
  // Statistics of every cell for one solver slot.
  std::vector<CellStats> stats(std::size_t solver) const;
};

// Runs the evaluation on tasks drawn from (config.tasks, config.seed).
EvalRun run_evaluation(const EvalConfig& config);
// Runs it on given tasks.
EvalRun run_evaluation(const EvalConfig& config, const std::vector<Task>& tasks);

}  // namespace fmp::eval
