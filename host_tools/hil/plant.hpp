// The aSLIP plant on the hopper bus: the true simulator (host_tools/sim) stepping apex to
// apex, publishing ApexState (optionally noisy), applying the PlannedAction answering it at
// touchdown (or holding the previous action: a deadline miss), with scenarios (random goal
// sequences, pushes, sensor noise), faults injected into its own frames (drop, corrupt,
// duplicate, delay) and junk traffic. It logs every step (CSV) and writes a summary (JSON +
// text).
//
// Clocks:
//  - lockstep: the plant owns the clock, and nothing depends on how fast the machine runs.
//    Bus time is announced in PlantHeartbeat.Uptime (ms); the node runs on it
//    (planner_node --clock plant). Apex k is published at bus time V_k (one
//    `lockstep_period_ms` apart), its answer is due at V_k + `lockstep_deadline_ms`. Each
//    step sends, in this order: the clock frame V_k; GoalCommand and ApexState k (faults
//    drawn per frame from the seeded generator); `junk_per_step` junk frames; the clock frame
//    V_k + deadline. The node answers every frame as it reads it and heartbeats on every
//    clock advance, after any answer due by then (fmp/node.hpp), so its PlannerHeartbeat
//    with Uptime >= V_k + deadline is the acknowledgement that the step is complete: the
//    answer for k has arrived by then or it never will. Waiting for it is bounded by
//    `lockstep_timeout_ms` of wall time; a node that does not acknowledge ends the run with
//    an error (a hang, never a deadline miss). Delayed frames are held back behind
//    `delay_frames` later frames of the step (at the latest, to the step's end).
//  - real time: nondimensional time runs at sqrt(l0/g) s per unit (l0 = leg_length_m,
//    0.319 s for 1 m). The action for apex k is due at touchdown: the flight time from the
//    apex to touchdown with the action currently held (the one the plant would fall back on),
//    sqrt(2 (y - cos alpha_held)); if that leg would not reach the ground, with alpha = 0.4.
//    The next apex is published when the whole step (flight, stance, flight) has elapsed.
//    Delayed frames are held back `delay_ms`; heartbeats are 10 Hz and faulted like the rest.
//    This is the measurement mode (latency, misses under wall-clock load); lockstep is the
//    test mode.
//
// "Answered": an apex k is answered when a usable PlannedAction with ApexSeq = k arrives after
// ApexState k was published and before its deadline. An apex not answered is a deadline miss:
// the plant applies the previous action again (held) and counts it. Answers arriving later are
// counted as late and not used.
//
// Outages beyond the bus (lockstep only; each a window of steps [first, first + count)):
//  - node restart: at the window's start the plant SIGKILLs the node whose pid the harness
//    wrote to `node_pid_file` and waits until it is gone; at its end it creates
//    `node_pid_file`.restart, on which the harness starts a new node (tests/hil);
//  - interface down: at the window's start the plant sets its interface down (SIOCSIFFLAGS),
//    at its end up again; the sends in between are refused (counted, not failures).
//  During a window nothing can answer: its steps are misses (the plant holds its action), and
//  none waits for an acknowledgement. At its end the plant repeats the start-up handshake
//  (advance the bus clock 1 ms at a time until the node acknowledges), then goes on. A
//  PlannerHeartbeat in state `booting` tells the plant the node restarted: it restarts E2E
//  sequence tracking of the node's messages, whose counters start afresh.
// Clock steps (lockstep): before a given step the bus clock jumps by a signed number of ms
// (the plant's schedule moves with it); the node follows the bus clock (planner_node --clock
// plant), so this is a step of the node's clock.
//
// Junk (lockstep): standard frames of random identifier, length and payload off the
// protocol's identifiers, and a share `junk_protocol_pct` on the identifiers the node reads
// (ApexState, GoalCommand, PlantHeartbeat) with a payload whose CRC is made wrong, so the node
// must reject exactly those.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "robot/description.hpp"

namespace fmp::hil {

struct FaultConfig {
  double drop_pct = 0, corrupt_pct = 0, duplicate_pct = 0, delay_pct = 0;  // of plant frames
  double delay_ms = 5;   // real time: how long a delayed frame is held back
  int delay_frames = 3;  // lockstep: how many later frames of the step a delayed one waits for
  // Bus-off-like silences: in steps [first, first + count) every frame the plant sends under
  // the fault model (ApexState, GoalCommand) is lost; counted as dropped, and as silenced.
  std::vector<std::pair<long, long>> silences;
  std::vector<std::pair<long, long>> node_restarts;  // (first step, steps without a node)
  std::vector<std::pair<long, long>> iface_downs;    // (first step, steps with the interface down)
  std::string node_pid_file;                         // for node restarts (see the header)
  std::vector<std::pair<long, long>> clock_steps;    // (step, bus clock jump in ms, signed)
};

// Faults injected, per message the plant sends (index: kFaultApex, kFaultGoal, kFaultHeartbeat).
inline constexpr int kFaultApex = 0, kFaultGoal = 1, kFaultHeartbeat = 2, kFaultMessages = 3;
struct FaultCounts {
  long sent = 0;  // frames of this message handed to the injector
  long dropped = 0, corrupted = 0, duplicated = 0, delayed = 0;
};

struct PlantConfig {
  std::string iface = "vcan0";
  long steps = 1000;
  bool lockstep = true;
  double lockstep_timeout_ms = 10000;  // wall-time bound on one acknowledgement (a hang guard)
  long lockstep_period_ms = 100;       // bus time between apexes
  long lockstep_deadline_ms = 50;      // bus time from an apex to its answer's deadline
  long junk_per_step = 0;              // lockstep junk frames per step
  double junk_protocol_pct = 0;        // share of them on the node's identifiers (bad CRC)
  double leg_length_m = 1.0;  // real time: time unit sqrt(l0/g)
  unsigned seed = 1;
  long goal_every = 20;       // a new random goal every K steps
  double goal_y_min = 0.95, goal_y_max = 1.15, goal_xd_min = -0.8, goal_xd_max = 0.8;
  double y0 = 1.05, xd0 = 0.0;        // start, and the safe state a fall resets to
  double noise_y = 0, noise_xd = 0;   // sensor noise (std dev) on the published apex state
  std::vector<std::pair<long, double>> pushes;  // (step, change of xd after that step)
  FaultConfig faults{};
  int track_last = 3;                 // tracking error over the last steps of each goal
  int horizon = 0;                    // GoalCommand.Horizon (0: node default)
  std::string csv_path, json_path;
  bool stop_node = true;              // send Mode = stopped at the end
  // The simulated robot (its simulator parameters; its objective weights score the tracking).
  robot::Model robot = robot::builtin_model();
  bool verbose = false;
};

struct PlantSummary {
  long steps = 0, answered = 0, deadline_misses = 0, late_answers = 0, early_answers = 0;
  long falls = 0;
  long falls_by_status[8] = {};
  long plans = 0, fallbacks = 0;
  long fallback_source[4] = {};
  long status_frames = 0;
  long goals = 0;
  double track_y = 0, track_xd = 0, track_w = 0;  // mean |dy|, |dxd|, weighted norm
  double track_reached = 0;                       // share of goal segments within 0.05 (weighted)
  double lat_median_us = 0, lat_p99_us = 0, lat_max_us = 0;
  long faults_drop = 0, faults_corrupt = 0, faults_duplicate = 0, faults_delay = 0, frames_sent = 0;
  FaultCounts faults[kFaultMessages] = {};
  long junk_foreign = 0, junk_apex = 0, junk_goal = 0, junk_heartbeat = 0;  // lockstep junk sent
  long silenced_frames = 0, silenced_steps = 0;
  long silenced_fallbacks = 0;  // silenced steps the node answered anyway, with a fallback
  // After each silence, the steps from its end to the first answer from a fresh plan; the
  // largest over the silences (-1: no silence; the steps left when no plan came).
  long handback_max_steps = -1;
  long outage_windows = 0, outage_steps = 0, outage_misses = 0, outage_falls = 0;
  long node_restarts = 0, iface_downs = 0, node_reboots_seen = 0;
  long sends_while_down = 0;              // sends refused with the interface down (not failures)
  // After each outage, the steps from its end to the first answered apex and to the first
  // fresh plan; the largest over the outages (-1: none; the steps left when none came).
  long outage_answer_max_steps = -1, outage_plan_max_steps = -1;
  long clock_steps_applied = 0;
  long clock_frames = 0;                  // lockstep: PlantHeartbeats carrying bus time
  long ack_timeouts = 0;                  // lockstep: the node did not acknowledge in time
  long send_failures = 0;
  long rx_rejected = 0, rx_foreign = 0;  // frames the plant rejected / did not know
  long kernel_drops = 0;
  long planner_rx_errors = 0;             // last PlannerHeartbeat.RxErrors seen
  double wall_s = 0;
};

// Runs the scenario on the bus. Returns 0 on a completed run, 2 on a bus/setup error, 3 when
// a lockstep node stopped acknowledging (the summary holds the steps run until then).
int run_plant(const PlantConfig& cfg, PlantSummary& out);

std::string summary_json(const PlantConfig& cfg, const PlantSummary& s);
void print_summary(const PlantSummary& s, std::FILE* out);

}  // namespace fmp::hil
