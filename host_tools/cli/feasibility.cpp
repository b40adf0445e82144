// feasibility: the ground truth of planning tasks from the true simulator alone.
//   feasibility [--horizon 1..6] [--seeds K] [--lm-iterations I] [--grid-alpha A] [--grid-dl D]
//               [--no-planner-seeds] [--robot FILE] [--threads T]
// CSV tasks y0,xd0,yg,xdg on stdin -> per row: the verdict (host_tools/feasibility/feasibility.hpp),
// the search's cost, and for feasible tasks the witness: its actions and the apex it ends at.
#include <iostream>

#include "cli/args.hpp"
#include "cli/robot_option.hpp"
#include "cli/tool.hpp"
#include "common/csv.hpp"
#include "feasibility/feasibility.hpp"
#include "fmp/models/failure_margin.hpp"

using namespace fmp;

namespace {

const char* kUsage =
    "usage: feasibility [--horizon 1..6 (4)] [--seeds K (256)] [--lm-iterations I (30)]\n"
    "                   [--grid-alpha A (49)] [--grid-dl D (21)] [--no-planner-seeds] [--robot FILE]\n"
    "                   [--threads T] < tasks.csv\n"
    "Reads CSV tasks y0,xd0,yg,xdg (optional header, model units). For each: does an N-step action\n"
    "sequence exist that is valid in the true simulator at every step, keeps to the robot's box and\n"
    "ends within its goal tolerance (the paper's robot: |dy| <= 0.01, |dxd| <= 0.02)?\n"
    "Verdicts: feasible (with a witness), below_touchdown_height, no_valid_first_action, not_found.\n"
    "--robot FILE: the robot description (default: the paper's). The planner's seeds need this\n"
    "build's models to be that robot's; for another robot, add --no-planner-seeds.\n";

std::string header(int horizon) {
  std::string h = "verdict,seeds_tried,found_by,simulator_steps,yN,xdN";
  for (int n = 0; n < horizon; ++n) h += ",a" + std::to_string(n) + "_alpha,a" + std::to_string(n) + "_dL";
  return h;
}

std::string row(const feasibility::Result& r, int horizon) {
  const bool ok = r.verdict == feasibility::Verdict::feasible;
  std::string s = std::string(to_string(r.verdict)) + ',' + std::to_string(r.seeds_tried) + ',' +
                  (ok ? (r.found_by_planner ? "planner" : "random") : "") + ',' + std::to_string(r.simulator_steps) +
                  ',' + (ok ? host::format_double(r.y) : "") + ',' + (ok ? host::format_double(r.xd) : "");
  for (int n = 0; n < horizon; ++n)
    s += ok ? ',' + host::format_double(r.alpha[std::size_t(n)]) + ',' + host::format_double(r.dL[std::size_t(n)])
            : std::string(",,");
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  return host::run_tool("feasibility", kUsage, argc, argv, [&] {
    const host::Args args(argc, argv, 1, {"horizon", "seeds", "lm-iterations", "grid-alpha", "grid-dl", "threads", "robot"},
                          {"no-planner-seeds"});
    const int horizon = static_cast<int>(args.integer("horizon", 4, 1, 6));
    feasibility::Settings s;
    s.random_seeds = static_cast<int>(args.integer("seeds", s.random_seeds, 0, 100000));
    s.lm_iterations = static_cast<int>(args.integer("lm-iterations", s.lm_iterations, 1, 10000));
    s.first_step_grid_alpha = static_cast<int>(args.integer("grid-alpha", s.first_step_grid_alpha, 2, 100000));
    s.first_step_grid_dl = static_cast<int>(args.integer("grid-dl", s.first_step_grid_dl, 2, 100000));
    s.planner_seeds = !args.has("no-planner-seeds");
    s.robot = robot::nondimensional(s.planner_seeds ? host::robot_option(args, models::FailureMarginModel::robot)
                                                    : host::robot_option(args));
    const unsigned threads = static_cast<unsigned>(args.integer("threads", 0, 0, 256));
    return host::run_csv_filter(std::cin, std::cout, std::cerr, "feasibility", {"y0", "xd0", "yg", "xdg"},
                                header(horizon),
                                [&](const std::vector<double>& t) {
                                  return row(feasibility::decide(t[0], t[1], t[2], t[3], horizon, s), horizon);
                                },
                                threads);
  });
}
