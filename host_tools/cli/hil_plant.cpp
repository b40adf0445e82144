// hil_plant: the aSLIP plant on a CAN bus, against the planner node (planner_node).
//   hil_plant [--iface vcan0] [--steps N] [--clock lockstep|realtime] [--timeout-ms T]
//             [--leg-length-m L] [--seed S] [--goal-every K] [--goal-box ymin,ymax,xdmin,xdmax]
//             [--noise-y SD] [--noise-xd SD] [--push STEP:DXD[,STEP:DXD...]]
//             [--drop-pct P] [--corrupt-pct P] [--duplicate-pct P] [--delay-pct P] [--delay-ms D]
//             [--delay-frames K] [--period-ms P] [--deadline-ms D] [--junk-per-step J]
//             [--junk-protocol-pct P] [--silence STEP:COUNT[,STEP:COUNT...]]
//             [--node-restart STEP:COUNT[,...] --node-pid-file FILE] [--iface-down STEP:COUNT[,...]]
//             [--clock-step STEP:MS[,STEP:MS...]]
//             [--horizon N] [--csv FILE] [--json FILE] [--no-stop] [--verbose]
// Prints the summary; exit 0 after a completed run (the test scripts judge the numbers), 2 on a
// bus error or when a lockstep node stopped acknowledging the bus clock, 64 on a usage error.
// See host_tools/hil/plant.hpp for the clocks and definitions.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli/args.hpp"
#include "cli/robot_option.hpp"
#include "cli/tool.hpp"
#include "hil/plant.hpp"

namespace {
// "STEP:VALUE,STEP:VALUE,...": STEP >= 0; VALUE >= 1 for windows (a count), nonzero for steps.
std::vector<std::pair<long, long>> parse_pairs(const fmp::host::Args& args, const char* flag, bool signed_value) {
  std::vector<std::pair<long, long>> out;
  std::stringstream ss(args.str(flag));
  std::string item;
  while (std::getline(ss, item, ',')) {
    long step = -1, value = 0;
    char tail = 0;
    const bool ok = std::sscanf(item.c_str(), "%ld:%ld%c", &step, &value, &tail) == 2 && step >= 0 &&
                    (signed_value ? value != 0 : value >= 1);
    if (!ok)
      throw fmp::host::UsageError(std::string("--") + flag + (signed_value ? " needs STEP:MS with STEP >= 0 and MS != 0"
                                                                           : " needs STEP:COUNT with STEP >= 0 and COUNT >= 1") +
                                  ", got '" + item + "'");
    out.emplace_back(step, value);
  }
  return out;
}

const char* kUsage =
    "usage: hil_plant [--iface vcan0] [--steps N] [--clock lockstep|realtime] [--timeout-ms T]\n"
    "                 [--robot FILE] [--leg-length-m L] [--seed S] [--goal-every K] [--goal-box ymin,ymax,xdmin,xdmax]\n"
    "                 [--y0 Y] [--xd0 XD] [--noise-y SD] [--noise-xd SD] [--push STEP:DXD[,STEP:DXD...]]\n"
    "                 [--drop-pct P] [--corrupt-pct P] [--duplicate-pct P] [--delay-pct P] [--delay-ms D]\n"
    "                 [--delay-frames K] [--period-ms P] [--deadline-ms D] [--junk-per-step J]\n"
    "                 [--junk-protocol-pct P] [--horizon N] [--track-last K] [--csv FILE] [--json FILE]\n"
    "                 [--silence STEP:COUNT[,STEP:COUNT...]] [--no-stop] [--verbose]\n"
    "                 [--node-restart STEP:COUNT[,...] --node-pid-file FILE] [--iface-down STEP:COUNT[,...]]\n"
    "                 [--clock-step STEP:MS[,STEP:MS...]]\n"
    "The aSLIP plant on a CAN bus against planner_node; host_tools/hil/plant.hpp defines the options.\n";
}

int main(int argc, char** argv) {
  return fmp::host::run_tool("hil_plant", kUsage, argc, argv, [&] {
    fmp::host::Args args(argc, argv, 1,
                         {"iface", "steps", "clock", "timeout-ms", "leg-length-m", "seed", "goal-every", "goal-box",
                          "noise-y", "noise-xd", "push", "drop-pct", "corrupt-pct", "duplicate-pct", "delay-pct",
                          "delay-ms", "horizon", "csv", "json", "y0", "xd0", "track-last", "delay-frames", "period-ms",
                          "deadline-ms", "junk-per-step", "junk-protocol-pct", "silence", "node-restart",
                          "node-pid-file", "iface-down", "clock-step", "robot"},
                         {"no-stop", "verbose"});
    fmp::hil::PlantConfig c;
    c.iface = args.str("iface", c.iface);
    c.steps = args.integer("steps", 1000, 1, 10000000);
    const std::string clock = args.str("clock", "lockstep");
    if (clock != "lockstep" && clock != "realtime") throw fmp::host::UsageError("--clock must be lockstep or realtime");
    c.lockstep = clock == "lockstep";
    c.lockstep_timeout_ms = args.number("timeout-ms", c.lockstep_timeout_ms);
    if (args.has("robot")) {
      // Another robot: its simulator, its real-time unit sqrt(L0 / g), and start and goals at the
      // same places of its state box as the defaults are in the paper's.
      const fmp::robot::Description d = fmp::host::load_robot(args.str("robot"));
      c.robot = fmp::robot::nondimensional(d);
      c.leg_length_m = d.leg_rest_length * 9.80665 / d.gravity;
      const fmp::Range y = c.robot.y, xd = c.robot.xd;
      c.goal_y_min = y.lo + 0.375 * (y.hi - y.lo);
      c.goal_y_max = y.lo + 0.875 * (y.hi - y.lo);
      c.goal_xd_min = xd.mid() - 0.4 * (xd.hi - xd.lo);
      c.goal_xd_max = xd.mid() + 0.4 * (xd.hi - xd.lo);
      c.y0 = y.lo + 0.625 * (y.hi - y.lo);
      c.xd0 = xd.mid();
    }
    c.leg_length_m = args.number("leg-length-m", c.leg_length_m);
    if (!(c.leg_length_m > 0)) throw fmp::host::UsageError("--leg-length-m must be positive");
    c.seed = static_cast<unsigned>(args.integer("seed", 1, 0, 4294967295L));
    c.goal_every = args.integer("goal-every", c.goal_every, 1, 1000000);
    if (args.has("goal-box")) {
      double v[4];
      if (std::sscanf(args.str("goal-box").c_str(), "%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3]) != 4)
        throw fmp::host::UsageError("--goal-box needs ymin,ymax,xdmin,xdmax");
      c.goal_y_min = v[0], c.goal_y_max = v[1], c.goal_xd_min = v[2], c.goal_xd_max = v[3];
    }
    c.y0 = args.number("y0", c.y0);
    c.xd0 = args.number("xd0", c.xd0);
    if (!c.robot.contains_state(c.y0, c.xd0))
      throw fmp::host::UsageError("--y0, --xd0: the start must lie in the robot's state box");
    if (!c.robot.contains_state(c.goal_y_min, c.goal_xd_min) || !c.robot.contains_state(c.goal_y_max, c.goal_xd_max))
      throw fmp::host::UsageError("--goal-box must lie in the robot's state box");
    c.noise_y = args.number("noise-y", 0);
    c.noise_xd = args.number("noise-xd", 0);
    if (args.has("push")) {
      std::stringstream ss(args.str("push"));
      std::string item;
      while (std::getline(ss, item, ',')) {
        long step = 0;
        double dxd = 0;
        if (std::sscanf(item.c_str(), "%ld:%lf", &step, &dxd) != 2) throw fmp::host::UsageError("--push needs STEP:DXD");
        c.pushes.emplace_back(step, dxd);
      }
    }
    if (args.has("silence")) c.faults.silences = parse_pairs(args, "silence", false);
    if (args.has("node-restart")) c.faults.node_restarts = parse_pairs(args, "node-restart", false);
    if (args.has("iface-down")) c.faults.iface_downs = parse_pairs(args, "iface-down", false);
    if (args.has("clock-step")) c.faults.clock_steps = parse_pairs(args, "clock-step", true);
    c.faults.node_pid_file = args.str("node-pid-file");
    if (c.faults.node_restarts.empty() != c.faults.node_pid_file.empty())
      throw fmp::host::UsageError("--node-restart and --node-pid-file go together");
    {
      // Outage windows may not overlap or touch: each ends with a handshake before the next.
      std::vector<std::pair<long, long>> all = c.faults.node_restarts;
      all.insert(all.end(), c.faults.iface_downs.begin(), c.faults.iface_downs.end());
      std::sort(all.begin(), all.end());
      for (std::size_t i = 1; i < all.size(); ++i)
        if (all[i].first <= all[i - 1].first + all[i - 1].second)
          throw fmp::host::UsageError("--node-restart and --iface-down windows must not overlap or touch");
    }
    c.faults.drop_pct = args.number("drop-pct", 0);
    c.faults.corrupt_pct = args.number("corrupt-pct", 0);
    c.faults.duplicate_pct = args.number("duplicate-pct", 0);
    c.faults.delay_pct = args.number("delay-pct", 0);
    c.faults.delay_ms = args.number("delay-ms", c.faults.delay_ms);
    c.faults.delay_frames = static_cast<int>(args.integer("delay-frames", c.faults.delay_frames, 0, 1000));
    c.lockstep_period_ms = args.integer("period-ms", c.lockstep_period_ms, 1, 100000);
    c.lockstep_deadline_ms = args.integer("deadline-ms", c.lockstep_deadline_ms, 1, 100000);
    if (c.lockstep_deadline_ms >= c.lockstep_period_ms)
      throw fmp::host::UsageError("--deadline-ms must be shorter than --period-ms");
    c.junk_per_step = args.integer("junk-per-step", 0, 0, 100000);
    c.junk_protocol_pct = args.number("junk-protocol-pct", 0);
    if (!c.lockstep && (args.has("junk-per-step") || args.has("period-ms") || args.has("deadline-ms") ||
                        args.has("delay-frames") || args.has("node-restart") || args.has("iface-down") ||
                        args.has("clock-step")))
      throw fmp::host::UsageError("--junk-per-step, --period-ms, --deadline-ms, --delay-frames, --node-restart, "
                                  "--iface-down and --clock-step are lockstep options");
    for (double pct : {c.faults.drop_pct, c.faults.corrupt_pct, c.faults.duplicate_pct, c.faults.delay_pct, c.junk_protocol_pct})
      if (!(pct >= 0 && pct <= 100)) throw fmp::host::UsageError("fault and junk percentages must be within [0, 100]");
    if (c.faults.drop_pct + c.faults.corrupt_pct + c.faults.duplicate_pct + c.faults.delay_pct > 100)
      throw fmp::host::UsageError("the fault percentages add up to more than 100");
    c.horizon = static_cast<int>(args.integer("horizon", 0, 0, 15));
    c.track_last = static_cast<int>(args.integer("track-last", 3, 1, 1000));
    c.csv_path = args.str("csv");
    c.json_path = args.str("json");
    c.stop_node = !args.has("no-stop");
    c.verbose = args.has("verbose");
    fmp::hil::PlantSummary s;
    const int rc = fmp::hil::run_plant(c, s);  // 0 completed, 2 bus error, 3 lockstep node silent
    if (rc == 2) return fmp::host::kExitFailed;
    fmp::hil::print_summary(s, stdout);
    std::printf("plant-json: %s\n", fmp::hil::summary_json(c, s).c_str());
    return rc == 0 ? fmp::host::kExitOk : fmp::host::kExitFailed;
  });
}
