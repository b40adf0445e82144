// planner_node: the firmware planner node (fmp/node.hpp) as a Linux process on SocketCAN.
//   planner_node [--iface vcan0] [--horizon 3|4] [--margin on|off] [--epsilon E]
//                [--budget-us B] [--deadline-us D] [--missing-timeout-ms M]
//                [--heartbeat-ms H] [--max-iter K] [--precision double|float]
//                [--duration-s S] [--no-exit-on-stop] [--no-filter] [--summary FILE]
//                [--clock wall|plant] [--goal-tolerance DY,DXD]
// --goal-tolerance: a goal-box node (fmp::GoalMode::box, double only): each plan aims at the
// exact goal first and, when that is declared infeasible, at an end within goal +- (DY, DXD).
// Poll loop with bounded waits (<= 5 ms), every frame handed to the node with its reception
// time, the outbox drained after each call.
// Clocks: `wall` (default) is CLOCK_MONOTONIC. `plant` is the lockstep bus time: the node's
// clock is the Uptime of the last PlantHeartbeat that decoded, so nothing the node decides
// depends on how fast this machine runs (a solve takes no bus time: only --max-iter bounds
// it). The heartbeat period is then 1 us of bus time: the node sends a PlannerHeartbeat
// whenever the plant advances the clock, after any answer due by then, and the plant takes
// it as the acknowledgement that every frame before that clock frame has been handled. The
// node's time starts at bus time 0 (so its heartbeat Uptime is the bus time, also after a
// restart mid-run) and follows the plant's clock backward too: a step back, like one forward
// by more than a second, is a clock step the node re-bases its timers on (fmp/node.hpp).
// An interface that goes down (ENETDOWN) is waited out, counted, not an error: the socket
// stays bound and works again once it is up. Stops on SIGTERM/SIGINT,
// after --duration-s (0: no limit), or when the plant sends ApexState Mode = stopped; prints
// the node's counters. Exit 0 on a clean stop, 2 on bus errors, send failures or an unwritable
// --summary, 64 on usage errors.
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>

#include "cli/args.hpp"
#include "cli/robot_option.hpp"
#include "cli/tool.hpp"
#include "fmp/node.hpp"
#include "fmp/planner_instances.hpp"
#include "fmp/platform/socketcan.hpp"

using namespace fmp;
using fmp::platform::CanIoStatus;
using fmp::platform::RxMeta;
using fmp::platform::SocketCan;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

// Wall time, or the plant's lockstep bus time (see the header).
struct NodeClock {
  bool plant = false;
  std::uint64_t plant_us = 0;
  std::uint64_t now_us() const noexcept { return plant ? plant_us : SocketCan::monotonic_us(); }
  // A PlantHeartbeat that decodes sets the bus time. The plant's clock frames are outside its
  // fault model, so one that goes back is the plant's clock stepping, not a reordered frame.
  void observe(const can::Frame& f) noexcept {
    can::PlantHeartbeat hb{};
    if (!plant || f.id != can::PlantHeartbeat::kId || can::decode(f, hb) != can::DecodeStatus::ok) return;
    plant_us = static_cast<std::uint64_t>(hb.uptime_ms) * 1000u;
  }
};

struct Options {
  std::string iface = "vcan0", summary;
  bool plant_clock = false;
  double duration_s = 0;
  bool exit_on_stop = true;
  bool filter = true;
};

void print_counters(const NodeCounters& c, std::FILE* out, std::uint64_t sends, std::uint64_t send_fail,
                    std::uint64_t bus_errors, std::uint32_t kernel_drops, double secs) {
  auto rx = [&](const char* name, const RxCounters& r) {
    std::fprintf(out,
                 "node: %-14s accepted %u rejected %u (wrong_length %u crc %u range %u | repeated %u "
                 "wrong_sequence %u stale %u; initial %u ok_some_lost %u)\n",
                 name, r.accepted, r.rejected(), r.decode[2], r.decode[3], r.decode[4], r.e2e[3], r.e2e[4], r.e2e[5],
                 r.e2e[2], r.e2e[1]);
  };
  std::fprintf(out, "node: ran %.1f s; answered %u: plans %u (cold %u warm %u; cut short by the budget %u), "
                    "fallbacks %u (previous_plan %u max_margin %u hold %u)\n",
               secs, c.answered, c.plans, c.cold_starts, c.warm_starts, c.anytime, c.fallbacks(), c.fallback_source[1],
               c.fallback_source[2], c.fallback_source[3]);
  std::fprintf(out, "node: fallback reasons:");
  for (int i = 1; i < kFallbackReasonCount; ++i)
    std::fprintf(out, " %s %u", to_string(static_cast<FallbackReason>(i)), c.fallback_reason[i]);
  std::fprintf(out, "\nnode: planner status:");
  for (int i = 0; i < 9; ++i)
    if (c.planner_status[i]) std::fprintf(out, " %s %u", to_string(static_cast<Status>(i)), c.planner_status[i]);
  std::fprintf(out, "; max solve %llu us\n", (unsigned long long)c.solve_us_max);
  rx("ApexState", c.apex);
  rx("GoalCommand", c.goal);
  rx("PlantHeartbeat", c.plant_heartbeat);
  std::fprintf(out, "node: foreign %u unexpected %u goals refused (horizon) %u heartbeats %u outbox overflow %u; "
                    "sent %llu, send failures %llu, bus errors %llu, kernel drops %u\n",
               c.foreign, c.unexpected, c.goal_horizon_refused, c.heartbeats, c.outbox_overflow, (unsigned long long)sends,
               (unsigned long long)send_fail, (unsigned long long)bus_errors, kernel_drops);
}

template <typename Scalar, int N, GoalMode Goal = GoalMode::exact>
int run(const NodeConfig<Scalar>& cfg, const Options& o) {
  // Static storage: the node is large and lives for the run.
  static PlannerNode<Scalar, N, models::ReturnMapModel, models::FailureMarginModel, Goal> node;
  if (node.setup(cfg) != Status::solved) {
    std::fprintf(stderr, "planner_node: invalid settings\n");
    return host::kExitUsage;
  }
  SocketCan bus;
  fmp::platform::SocketCanOptions opt;
  opt.rcvbuf_bytes = 1 << 21;
  opt.sndbuf_bytes = 1 << 20;
  // Acceptance filter on the identifiers the node consumes, as a CAN controller's hardware
  // filter would be set: junk on other identifiers never reaches the node (on the protocol's
  // identifiers it does, and is rejected by decode/E2E). --no-filter: receive everything.
  static const std::uint32_t ids[] = {can::kApexStateId, can::kGoalCommandId, can::kPlantHeartbeatId,
                                      can::kPlannedActionId, can::kPlannerStatusId, can::kPlannerHeartbeatId};
  if (o.filter) {
    opt.filter_ids = ids;
    opt.filter_count = 6;
  }
  const CanIoStatus os = bus.open(o.iface.c_str(), opt);
  if (os != CanIoStatus::ok) {
    std::fprintf(stderr, "planner_node: cannot open %s: %s (%s)\n", o.iface.c_str(), fmp::platform::to_string(os),
                 std::strerror(bus.last_errno()));
    return host::kExitFailed;
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  NodeClock clock;
  clock.plant = o.plant_clock;
  const std::uint64_t t0 = SocketCan::monotonic_us();
  std::uint64_t sends = 0, send_fail = 0, send_iface_down = 0, bus_errors = 0, iface_down = 0;
  auto drain = [&] {
    can::Frame out;
    while (node.outbox().pop(out)) {
      ++sends;
      const CanIoStatus ss = bus.send(out, 5);
      if (ss == CanIoStatus::interface_down) ++send_iface_down;
      else if (ss != CanIoStatus::ok) ++send_fail;
    }
  };
  int rc = host::kExitOk;
  if (o.plant_clock) {  // bus time 0: the node's time base is the bus clock's
    node.tick(clock);
    drain();
  }
  while (!g_stop) {
    if (o.duration_s > 0 && static_cast<double>(SocketCan::monotonic_us() - t0) > o.duration_s * 1e6) break;
    if (o.exit_on_stop && node.counters().stopped > 0) break;
    can::Frame f;
    RxMeta meta;
    const CanIoStatus st = bus.receive(f, meta, 2);
    if (st == CanIoStatus::ok) {
      clock.observe(f);
      node.on_frame(f, o.plant_clock ? clock.now_us() : meta.mono_time_us, clock);
      drain();
    } else if (st == CanIoStatus::bus_error) {
      ++bus_errors;
    } else if (st == CanIoStatus::interface_down) {
      ++iface_down;
    } else if (st != CanIoStatus::timeout && st != CanIoStatus::unsupported_frame) {
      std::fprintf(stderr, "planner_node: receive: %s (%s)\n", fmp::platform::to_string(st),
                   std::strerror(bus.last_errno()));
      rc = host::kExitFailed;
      break;
    }
    node.tick(clock);
    drain();
  }
  const double secs = static_cast<double>(SocketCan::monotonic_us() - t0) * 1e-6;
  print_counters(node.counters(), stdout, sends, send_fail, bus_errors, bus.rx_dropped(), secs);
  std::printf("node: interface down %llu times (sends refused while down %llu); clock steps %u\n",
              (unsigned long long)iface_down, (unsigned long long)send_iface_down, node.counters().clock_steps);
  if (!o.summary.empty()) {
    std::FILE* f = std::fopen(o.summary.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "planner_node: cannot write --summary %s: %s\n", o.summary.c_str(), std::strerror(errno));
      rc = host::kExitFailed;
    } else {
      const NodeCounters& c = node.counters();
      auto rx = [&](const char* name, const RxCounters& r) {
        std::fprintf(f, "\"%s\": {\"accepted\": %u, \"rejected\": %u, \"wrong_length\": %u, \"crc\": %u, "
                        "\"out_of_range\": %u, \"ok\": %u, \"ok_some_lost\": %u, \"initial\": %u, \"repeated\": %u, "
                        "\"wrong_sequence\": %u, \"stale\": %u}, ",
                     name, r.accepted, r.rejected(), r.decode[2], r.decode[3], r.decode[4], r.e2e[0], r.e2e[1],
                     r.e2e[2], r.e2e[3], r.e2e[4], r.e2e[5]);
      };
      std::fputc('{', f);
      rx("apex", c.apex);
      rx("goal", c.goal);
      rx("plant_heartbeat", c.plant_heartbeat);
      std::fprintf(f, "\"fallback_reasons\": {");
      for (int i = 1; i < kFallbackReasonCount; ++i)
        std::fprintf(f, "%s\"%s\": %u", i > 1 ? ", " : "", to_string(static_cast<FallbackReason>(i)), c.fallback_reason[i]);
      std::fprintf(f, "}, \"answered\": %u, \"plans\": %u, \"cold_starts\": %u, \"warm_starts\": %u, "
                      "\"fallbacks\": %u, \"previous_plan\": %u, \"max_margin\": %u, \"hold\": %u, \"rx_errors\": %u, "
                      "\"foreign\": %u, \"unexpected\": %u, \"stopped\": %u, \"goal_horizon_refused\": %u, \"heartbeats\": %u, "
                      "\"outbox_overflow\": %u, \"sent\": %llu, \"send_failures\": %llu, \"bus_errors\": %llu, "
                      "\"kernel_drops\": %u, \"clock\": \"%s\", \"max_solve_us\": %llu, \"interface_down\": %llu, "
                      "\"sends_while_down\": %llu, \"clock_steps\": %u, \"anytime\": %u, \"goal_box\": %u}\n",
                   c.answered, c.plans, c.cold_starts, c.warm_starts, c.fallbacks(), c.fallback_source[1],
                   c.fallback_source[2], c.fallback_source[3], c.rx_errors(), c.foreign, c.unexpected, c.stopped,
                   c.goal_horizon_refused,
                   c.heartbeats, c.outbox_overflow, (unsigned long long)sends, (unsigned long long)send_fail,
                   (unsigned long long)bus_errors, bus.rx_dropped(), o.plant_clock ? "plant" : "wall",
                   (unsigned long long)c.solve_us_max, (unsigned long long)iface_down,
                   (unsigned long long)send_iface_down, c.clock_steps, c.anytime, c.goal_box);
      std::fclose(f);
    }
  }
  if (send_fail > 0) rc = host::kExitFailed;
  return rc;
}

template <typename Scalar>
int run_scalar(const host::Args& args, const Options& o) {
  NodeConfig<Scalar> cfg;
  const std::string margin = args.str("margin", "on");
  if (margin != "on" && margin != "off") throw host::UsageError("--margin must be on or off");
  cfg.planner.margin_constraints = margin == "on";
  cfg.planner.epsilon = Scalar(args.number("epsilon", double(cfg.planner.epsilon)));
  cfg.planner.sqp.max_iter = static_cast<int>(args.integer("max-iter", cfg.planner.sqp.max_iter, 1, 100000));
  cfg.solve_budget_us = static_cast<std::uint64_t>(args.integer("budget-us", 20000, 0, 100000000L));
  cfg.action_deadline_us = static_cast<std::uint64_t>(args.integer("deadline-us", 0, 0, 100000000L));
  cfg.missing_state_timeout_us = static_cast<std::uint64_t>(args.integer("missing-timeout-ms", 0, 0, 100000)) * 1000u;
  cfg.heartbeat_period_us = static_cast<std::uint64_t>(args.integer("heartbeat-ms", 100, 0, 100000)) * 1000u;
  if (o.plant_clock) {
    if (args.has("heartbeat-ms")) throw host::UsageError("--heartbeat-ms does not apply to --clock plant");
    cfg.heartbeat_period_us = 1;  // one heartbeat per advance of the bus time: the acknowledgement
  }
  const std::array<double, 2> goal_tolerance = args.goal_tolerance();
  const bool goal_box = goal_tolerance[0] > 0;
  if (goal_box && sizeof(Scalar) < sizeof(double))
    throw host::UsageError("--goal-tolerance: the goal-box node is double only (no --precision float)");
  cfg.planner.goal_tolerance_y = Scalar(goal_tolerance[0]);
  cfg.planner.goal_tolerance_xd = Scalar(goal_tolerance[1]);
  if (validate(cfg) != Status::solved) throw host::UsageError("invalid settings (is --epsilon within [-1, 1]?)");
  const int h = static_cast<int>(args.integer("horizon", 4, 3, 4));
  if constexpr (sizeof(Scalar) >= sizeof(double)) {
    if (goal_box) return h == 3 ? run<Scalar, 3, GoalMode::box>(cfg, o) : run<Scalar, 4, GoalMode::box>(cfg, o);
  }
  return h == 3 ? run<Scalar, 3>(cfg, o) : run<Scalar, 4>(cfg, o);
}



const char* kUsage =
    "usage: planner_node [--iface vcan0] [--horizon 3|4] [--margin on|off] [--epsilon E]\n"
    "                    [--budget-us B] [--deadline-us D] [--missing-timeout-ms M]\n"
    "                    [--heartbeat-ms H] [--max-iter K] [--precision double|float]\n"
    "                    [--duration-s S] [--no-exit-on-stop] [--no-filter] [--summary FILE]\n"
    "                    [--clock wall|plant] [--goal-tolerance DY,DXD] [--robot FILE]\n"
    "The firmware planner node (fmp/node.hpp) on SocketCAN; the header of host_tools/cli/planner_node.cpp\n"
    "describes the clocks and when it stops. --robot FILE must describe the robot of this build's\n"
    "models (default: the build's, the paper's unless CMake's FMP_ROBOT says otherwise).\n"
    "--goal-tolerance DY,DXD: plan to the exact goal first and, when that is declared infeasible, to\n"
    "an end within goal +- (DY, DXD) (fmp::GoalMode::box; double only).\n";

}  // namespace

int main(int argc, char** argv) {
  return host::run_tool("planner_node", kUsage, argc, argv, [&] {
    host::Args args(argc, argv, 1,
                    {"iface", "horizon", "margin", "epsilon", "budget-us", "deadline-us", "missing-timeout-ms",
                     "heartbeat-ms", "max-iter", "precision", "duration-s", "summary", "clock", "goal-tolerance",
                     "robot"},
                    {"no-exit-on-stop", "no-filter"});
    (void)host::robot_option(args, models::FailureMarginModel::robot);  // refuses another robot's description
    Options o;
    o.iface = args.str("iface", "vcan0");
    o.duration_s = args.number("duration-s", 0);
    if (!(o.duration_s >= 0)) throw host::UsageError("--duration-s must be >= 0 (0: no limit)");
    o.exit_on_stop = !args.has("no-exit-on-stop");
    o.filter = !args.has("no-filter");
    o.summary = args.str("summary");
    const std::string clock = args.str("clock", "wall");
    if (clock != "wall" && clock != "plant") throw host::UsageError("--clock must be wall or plant");
    o.plant_clock = clock == "plant";
    const std::string prec = args.str("precision", "double");
    if (prec == "double") return run_scalar<double>(args, o);
    if (prec == "float") return run_scalar<float>(args, o);
    throw host::UsageError("--precision must be double or float");
  });
}
