// Writers for an EvalRun: Table I markdown (per solver, and side by side with time ratios),
// tasks.csv, summary.json, the console timing lines, and the Fig. 5-style plot.
#pragma once
#include <string>

#include "eval/run.hpp"

namespace fmp::eval {

// Table I for every solver of the run; with two solvers also the side-by-side comparison
// with the median-time ratio per cell.
std::string tables_markdown(const EvalRun& run);
// The side-by-side comparison alone (empty unless the run has both solvers).
std::string side_by_side_markdown(const EvalRun& run);
// The closed-loop outcomes per cell (empty unless the run has the SQP and ran the closed loop).
std::string closed_loop_markdown(const EvalRun& run);
// Valid plans against the simulator-only ground truth, and the lost tasks by cause (empty
// unless the run has the SQP and decided the ground truth).
std::string ground_truth_markdown(const EvalRun& run);
// Per solver and cell: outcome counts and solve time mean, median and 99th percentile.
std::string timing_text(const EvalRun& run);

void write_tasks_csv(const EvalRun& run, const std::string& path);
void write_summary_json(const EvalRun& run, const std::string& path);

// Fig. 5: a hard task whose margin plan is valid (and replays) while the no-margin plan is
// invalid, in horizon `horizon` with the state objective (falling back to no objective).
// Returns the task index or -1; `margin_cell` / `plain_cell` receive the cells used.
int find_fig5_task(const EvalRun& run, std::size_t solver, int horizon, int& margin_cell, int& plain_cell);
// Replays both plans in the simulator and writes DIR/fig5.png (+ data and script). Returns an
// empty string on success, otherwise what went wrong.
std::string write_fig5(const EvalRun& run, std::size_t solver, int task, int margin_cell, int plain_cell,
                       const std::string& dir, bool run_gnuplot = true);

}  // namespace fmp::eval
