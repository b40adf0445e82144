// evaluate: the planning evaluation of spec §7 (paper Table I) with the true simulator as judge.
//   evaluate [--tasks T] [--seed S] [--solver sqp|ipopt|both] [--epsilon E] [--threads K]
//            [--out DIR] [--plot on|off] [--ipopt-max-cpu SECONDS] [--closed-loop on|off]
//            [--ground-truth on|off] [--goal-tolerance DY,DXD] [--fallback-epsilon E] [--quiet]
// Writes DIR/table1.md, DIR/tasks.csv, DIR/summary.json and DIR/fig5.png; prints the tables and
// per-cell solve times (mean, median, 99th percentile). --closed-loop also executes every task
// hop by hop with a shrinking horizon; --ground-truth decides every task with the simulator
// alone (host_tools/feasibility) and reports the planner against it (tables in table1.md).
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli/args.hpp"
#include "cli/tool.hpp"
#include "eval/report.hpp"
#include "eval/run.hpp"
#include "cli/robot_option.hpp"

using namespace fmp;

namespace {
const char* kUsage =
    "usage: evaluate [--tasks T (1000)] [--seed S (1)] [--solver sqp|ipopt|both (sqp)]\n"
    "                [--epsilon E (planner default)] [--threads K (2; processes with Ipopt)] [--out DIR (eval)]\n"
    "                [--plot on|off (on)] [--ipopt-max-cpu SECONDS (Ipopt default)] [--ipopt-print-level L]\n"
    "                [--closed-loop on|off (on)] [--ground-truth on|off (on)]\n"
    "                [--goal-tolerance DY,DXD (none: exact goals)] [--fallback-epsilon E (epsilon)]\n"
    "                [--robot FILE] [--quiet]\n"
    "Table I: every planner variant on the same seeded tasks, each plan judged by the true simulator.\n"
    "--robot FILE: the robot description; it must be the one this build's models were trained for\n"
    "(default: the paper's, robots/aslip-paper.json).\n"
    "--fallback-epsilon E: in the closed loop, a failed replan executes the last plan's next action\n"
    "only if its learned margin at the true apex is >= E (the planner node's fallback_epsilon),\n"
    "else the node's max-margin action.\n";
}

int main(int argc, char** argv) {
  return host::run_tool("evaluate", kUsage, argc, argv, [&] {
    host::Args args(argc, argv, 1,
                    {"tasks", "seed", "solver", "epsilon", "threads", "out", "plot", "ipopt-max-cpu", "ipopt-print-level",
                     "closed-loop", "ground-truth", "goal-tolerance", "fallback-epsilon", "robot"},
                    {"quiet"});
    eval::EvalConfig cfg;
    cfg.robot = robot::nondimensional(host::robot_option(args, models::FailureMarginModel::robot));
    cfg.tasks = static_cast<std::size_t>(args.integer("tasks", 1000, 1, 10000000));
    cfg.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, 0x7fffffffffffffffL));
    cfg.epsilon = args.number("epsilon", cfg.epsilon);
    if (!(cfg.epsilon >= -1 && cfg.epsilon <= 1)) throw host::UsageError("--epsilon must be within [-1, 1]");
    cfg.fallback_epsilon = args.number("fallback-epsilon", cfg.epsilon);
    if (!(cfg.fallback_epsilon >= -1 && cfg.fallback_epsilon <= 1))
      throw host::UsageError("--fallback-epsilon must be within [-1, 1]");
    cfg.threads = static_cast<unsigned>(args.integer("threads", 2, 0, 256));
    const std::array<double, 2> goal_tolerance = args.goal_tolerance();
    for (auto& c : cfg.cells) {
      c.goal_tolerance_y = goal_tolerance[0];
      c.goal_tolerance_xd = goal_tolerance[1];
    }
    cfg.ipopt.max_cpu_time = args.number("ipopt-max-cpu", 0);
    cfg.ipopt.print_level = static_cast<int>(args.integer("ipopt-print-level", 0, 0, 12));
    const std::string solver = args.str("solver", "sqp");
    if (solver == "sqp")
      cfg.solvers = {eval::SolverKind::sqp};
    else if (solver == "ipopt")
      cfg.solvers = {eval::SolverKind::ipopt};
    else if (solver == "both")
      cfg.solvers = {eval::SolverKind::sqp, eval::SolverKind::ipopt};
    else
      throw host::UsageError("--solver must be 'sqp', 'ipopt' or 'both'");
    for (auto s : cfg.solvers)
      if (s == eval::SolverKind::ipopt && !eval::ipopt_available())
        throw host::UsageError("this build has no Ipopt (FMP_WITH_IPOPT=OFF or Ipopt not found); use --solver sqp");
    for (auto s : cfg.solvers)
      if (s == eval::SolverKind::ipopt && args.has("goal-tolerance"))
        throw host::UsageError("--goal-tolerance: the Ipopt reference plans to exact goals only; use --solver sqp");
    const std::string loop = args.str("closed-loop", "on");
    if (loop != "on" && loop != "off") throw host::UsageError("--closed-loop must be 'on' or 'off'");
    cfg.closed_loop = loop == "on";
    const std::string truth = args.str("ground-truth", "on");
    if (truth != "on" && truth != "off") throw host::UsageError("--ground-truth must be 'on' or 'off'");
    cfg.ground_truth = truth == "on";
    const std::string plot = args.str("plot", "on");
    if (plot != "on" && plot != "off") throw host::UsageError("--plot must be 'on' or 'off'");
    const bool quiet = args.has("quiet");
    const std::string out = args.str("out", "eval");
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) throw host::JobError("--out " + out + ": " + ec.message());

    if (!quiet) {
      std::cerr << "evaluate: " << cfg.tasks << " tasks x " << cfg.cells.size() << " cells, solver " << solver
                << ", epsilon " << cfg.epsilon << ", " << cfg.threads << " threads\n";
      const std::size_t step = cfg.tasks >= 10 ? cfg.tasks / 10 : 1;
      cfg.progress = [step, total = cfg.tasks](std::size_t done) {
        if (done % step == 0 || done == total) std::cerr << "  " << done << "/" << total << " tasks\n";
      };
    }
    const eval::EvalRun run = eval::run_evaluation(cfg);

    const std::string tables = eval::tables_markdown(run);
    {
      std::ofstream f(out + "/table1.md");
      if (!f) throw host::JobError("cannot write " + out + "/table1.md");
      f << tables;
    }
    eval::write_tasks_csv(run, out + "/tasks.csv");
    eval::write_summary_json(run, out + "/summary.json");
    std::cout << tables << "\n" << eval::timing_text(run);
    std::cout << "wall time " << run.wall_seconds << " s\n";

    if (plot == "on") {
      int mc = -1, pc = -1;
      const int task = eval::find_fig5_task(run, 0, 3, mc, pc);
      if (task < 0) {
        std::cout << "fig5: no task with a valid margin plan and an invalid no-margin plan (N = 3)\n";
      } else {
        const std::string err = eval::write_fig5(run, 0, task, mc, pc, out);
        if (err.empty())
          std::cout << "fig5: task " << run.tasks[std::size_t(task)].id << " -> " << out << "/fig5.png\n";
        else
          std::cerr << "evaluate: fig5: " << err << '\n';
      }
    }
    std::cout << "results in " << out << "/ (table1.md, tasks.csv, summary.json)\n";
    return host::kExitOk;
  });
}
