// plan: footstep plans for tasks y0,xd0,yg,xdg (CSV on stdin, optional header), one row each.
//   plan [--horizon N] [--objective state|none] [--margin on|off] [--epsilon E]
//        [--precision double|float] [--max-iter K] [--hessian exact|bfgs] [--threads T]
//        [--time-budget-us B] [--goal-tolerance DY,DXD] [--newton-steps K] [--robot FILE] [--si]
// --newton-steps: PlannerSettings::cold_start_newton_steps (0..8, default 0).
// --time-budget-us: each solve stops with status time_limit once B us of wall time are spent
// (solve_us shows the time each took); a0_safe says whether the first action of the plan, a
// time_limit one included, is in the box with M(s0, a0) >= epsilon. The plans then depend on
// the machine and its load; without it they are a function of the input only.
// --goal-tolerance: a goal-box planner (fmp::GoalMode::box): the exact goal first, and when that
// is declared infeasible a plan ending within +-DY, +-DXD of it; goal_relaxed says which.
#include <iostream>

#include "cli/args.hpp"
#include "cli/robot_option.hpp"
#include "cli/tool.hpp"
#include "common/csv.hpp"
#include "planning/planning.hpp"

using namespace fmp;

template <typename Scalar>
int run(const host::Args& args, int horizon, unsigned threads, const robot::SiScales& u) {
  PlannerSettings<Scalar> s;
  const std::string obj = args.str("objective", "state"), margin = args.str("margin", "on");
  if (obj != "state" && obj != "none") throw host::UsageError("--objective must be 'state' or 'none'");
  if (margin != "on" && margin != "off") throw host::UsageError("--margin must be 'on' or 'off'");
  s.objective = obj == "state" ? PlannerObjective::state : PlannerObjective::none;
  s.margin_constraints = margin == "on";
  s.epsilon = Scalar(args.number("epsilon", double(s.epsilon)));
  s.sqp.max_iter = static_cast<int>(args.integer("max-iter", s.sqp.max_iter, 1, 100000));
  const std::string hess = args.str("hessian", s.sqp.hessian == SqpHessian::exact ? "exact" : "bfgs");
  if (hess != "exact" && hess != "bfgs") throw host::UsageError("--hessian must be 'exact' or 'bfgs'");
  s.sqp.hessian = hess == "exact" ? SqpHessian::exact : SqpHessian::bfgs;
  s.sqp.time_budget_us = static_cast<std::uint64_t>(args.integer("time-budget-us", 0, 0, 100000000L));
  s.cold_start_newton_steps = static_cast<int>(args.integer("newton-steps", s.cold_start_newton_steps, 0, 8));
  const std::array<double, 2> goal_tolerance = args.goal_tolerance();
  s.goal_tolerance_y = Scalar(goal_tolerance[0]);
  s.goal_tolerance_xd = Scalar(goal_tolerance[1]);
  if (goal_tolerance[0] > 0 && sizeof(Scalar) < sizeof(double))
    throw host::UsageError("--goal-tolerance: goal-box planning here is double only (no --precision float)");
  if (validate(s) != Status::solved) throw host::UsageError("invalid settings (is --epsilon within [-1, 1]?)");
  return host::run_csv_filter(std::cin, std::cout, std::cerr, "plan", {"y0", "xd0", "yg", "xdg"},
                              host::plan_csv_header(horizon),
                              [&](const std::vector<double>& r) {
                                host::PlanRecord p = host::plan_task<Scalar>(horizon, s, r[0] / u.length, r[1] / u.speed,
                                                                            r[2] / u.length, r[3] / u.speed);
                                for (double& v : p.dL) v *= u.length;
                                for (double& v : p.y) v *= u.length;
                                for (double& v : p.xd) v *= u.speed;
                                return host::plan_csv_row(p);
                              },
                              threads);
}

const char* kUsage =
    "usage: plan [--horizon 1..6] [--objective state|none] [--margin on|off] [--epsilon E]\n"
    "            [--precision double|float] [--max-iter K] [--hessian exact|bfgs] [--threads T]\n"
    "            [--time-budget-us B] [--goal-tolerance DY,DXD] [--newton-steps K (0..8, 0)]\n"
    "            [--robot FILE] [--si] < tasks.csv\n"
    "Reads CSV rows y0,xd0,yg,xdg (optional header) and writes one plan per row, in model units\n"
    "(lengths / L0, speeds / sqrt(g L0)), or with --si in m and m/s (angles in rad throughout;\n"
    "min_margin and --goal-tolerance stay in model units).\n"
    "--robot FILE: the robot description; it must be the one this build's models were trained for\n"
    "(default: the paper's, robots/aslip-paper.json).\n";

int main(int argc, char** argv) {
  return host::run_tool("plan", kUsage, argc, argv, [&] {
    host::Args args(argc, argv, 1, {"horizon", "objective", "margin", "epsilon", "precision", "max-iter", "hessian", "threads",
                                    "time-budget-us", "goal-tolerance", "newton-steps", "robot"},
                    {"si"});
    const robot::Description d = host::robot_option(args, models::FailureMarginModel::robot);
    const robot::SiScales u = robot::SiScales::of(d, args.has("si"));
    const int horizon = static_cast<int>(args.integer("horizon", 4, 1, host::kMaxHorizon));
    const unsigned threads = static_cast<unsigned>(args.integer("threads", 0, 0, 256));
    const std::string prec = args.str("precision", "double");
    if (prec == "double") return run<double>(args, horizon, threads, u);
    if (prec == "float") return run<float>(args, horizon, threads, u);
    throw host::UsageError("--precision must be 'double' or 'float'");
  });
}
