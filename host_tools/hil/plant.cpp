#include "hil/plant.hpp"

#include <net/if.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <random>

#include "fmp/can/can.hpp"
#include "fmp/platform/socketcan.hpp"
#include "sim/aslip.hpp"

namespace fmp::hil {

using namespace fmp::can;
using fmp::platform::CanIoStatus;
using fmp::platform::RxMeta;
using fmp::platform::SocketCan;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct Row {
  long step = 0;
  double t = 0, x = 0, y = 0, xd = 0, y_meas = 0, xd_meas = 0, goal_y = 0, goal_xd = 0;
  double alpha = 0, dL = 0;
  int answered = 0, source = -1, fallback = 0, status = -1, iterations = -1, solve_us = -1;
  double min_margin = 0, latency_us = -1;
  int step_status = 0, fall = 0, deadline_miss = 0;
  long goal_id = 0;
};

// Injects faults into the plant's own frames; delayed frames wait in a queue, released by time
// (real time) or after so many later frames (lockstep). Every draw comes from the seeded
// generator in the order the plant sends, so in lockstep the faults are a function of the seed.
class FaultyBus {
 public:
  FaultyBus(SocketCan& bus, const FaultConfig& fc, bool by_frames, unsigned seed, PlantSummary& s)
      : bus_(bus), fc_(fc), by_frames_(by_frames), rng_(seed * 7919u + 17u), s_(s) {}
  // A frame of message `kind` (kFaultApex, ...), subject to the configured faults.
  void send(const Frame& f, int kind) {
    FaultCounts& c = s_.faults[kind];
    ++c.sent;
    if (silent_) {
      ++c.dropped;
      ++s_.faults_drop;
      ++s_.silenced_frames;
      return;
    }
    const double r = u_(rng_) * 100.0;
    double acc = fc_.drop_pct;
    if (r < acc) { ++c.dropped; ++s_.faults_drop; return; }
    acc += fc_.corrupt_pct;
    if (r < acc) {
      Frame bad = f;
      const unsigned bit = static_cast<unsigned>(rng_() % (8u * f.dlc));
      bad.data[bit / 8] = static_cast<std::uint8_t>(bad.data[bit / 8] ^ (1u << (bit % 8)));
      ++c.corrupted;
      ++s_.faults_corrupt;
      raw(bad);
      return;
    }
    acc += fc_.duplicate_pct;
    if (r < acc) { ++c.duplicated; ++s_.faults_duplicate; raw(f); raw(f); return; }
    acc += fc_.delay_pct;
    if (r < acc) {
      ++c.delayed;
      ++s_.faults_delay;
      const std::uint64_t release =
          by_frames_ ? static_cast<std::uint64_t>(std::max(0, fc_.delay_frames))
                     : SocketCan::monotonic_us() + static_cast<std::uint64_t>(fc_.delay_ms * 1000.0);
      delayed_.push_back({release, f});
      return;
    }
    raw(f);
  }
  // A frame outside the fault model (junk, lockstep clock frames).
  void send_unfaulted(const Frame& f) { raw(f); }
  // Real time: releases the delayed frames that are due.
  void flush(std::uint64_t now) {
    while (!by_frames_ && !delayed_.empty() && delayed_.front().first <= now) {
      const Frame f = delayed_.front().second;
      delayed_.pop_front();
      raw(f);
    }
  }
  // Lockstep: the end of a step's burst releases whatever is still held back.
  void release_all() {
    while (!delayed_.empty()) {
      const Frame f = delayed_.front().second;
      delayed_.pop_front();
      put(f);
    }
  }
  std::uint64_t next_release() const { return by_frames_ || delayed_.empty() ? ~0ull : delayed_.front().first; }
  std::mt19937& rng() { return rng_; }
  void set_silent(bool on) { silent_ = on; }

 private:
  void raw(const Frame& f) {
    put(f);
    if (!by_frames_) return;
    // Each frame sent counts down the frames held back; those at zero follow it, in order.
    for (auto& d : delayed_)
      if (d.first > 0) --d.first;
    while (!delayed_.empty() && delayed_.front().first == 0) {
      const Frame g = delayed_.front().second;
      delayed_.pop_front();
      put(g);
    }
  }
  void put(const Frame& f) {
    const CanIoStatus st = bus_.send(f, 20);
    if (st == CanIoStatus::interface_down) {  // an outage the scenario made: never on the bus
      ++s_.sends_while_down;
      return;
    }
    ++s_.frames_sent;
    if (st != CanIoStatus::ok) ++s_.send_failures;
  }
  SocketCan& bus_;
  FaultConfig fc_;
  bool by_frames_;
  std::mt19937 rng_;
  std::uniform_real_distribution<double> u_{0.0, 1.0};
  PlantSummary& s_;
  std::deque<std::pair<std::uint64_t, Frame>> delayed_;
  bool silent_ = false;
};

// Lockstep junk: random standard frames off the protocol's identifiers, or (a given share) on
// an identifier the node reads, with a payload whose CRC is wrong for that message.
Frame make_junk(std::mt19937& rng, double protocol_pct, PlantSummary& S) {
  Frame f;
  std::uniform_real_distribution<double> u(0.0, 100.0);
  if (u(rng) < protocol_pct) {
    static constexpr std::uint32_t ids[] = {kApexStateId, kGoalCommandId, kPlantHeartbeatId};
    static constexpr std::uint16_t data_ids[] = {kApexStateDataId, kGoalCommandDataId, kPlantHeartbeatDataId};
    const unsigned which = static_cast<unsigned>(rng() % 3u);
    f.id = ids[which];
    f.dlc = 8;
    for (auto& b : f.data) b = static_cast<std::uint8_t>(rng() & 0xFFu);
    if (e2e_crc_ok(f.data, data_ids[which])) f.data[0] = static_cast<std::uint8_t>(f.data[0] ^ 0x01u);
    ++(which == 0 ? S.junk_apex : which == 1 ? S.junk_goal : S.junk_heartbeat);
    return f;
  }
  do {
    f.id = static_cast<std::uint32_t>(rng() % 0x800u);
  } while (find_message(f) != nullptr);
  f.dlc = static_cast<std::uint8_t>(rng() % 9u);
  for (auto& b : f.data) b = static_cast<std::uint8_t>(rng() & 0xFFu);
  for (int i = f.dlc; i < 8; ++i) f.data[i] = 0;
  ++S.junk_foreign;
  return f;
}

void sleep_ms(long ms) {
  timespec ts{ms / 1000, (ms % 1000) * 1000000L};
  ::nanosleep(&ts, nullptr);
}

// Sets an interface administratively up or down (as `ip link set IF up|down`), through any
// socket: the request goes to the device, not to the socket's protocol.
bool set_interface_up(int fd, const std::string& name, bool up) {
  ifreq ifr{};
  std::snprintf(ifr.ifr_name, IFNAMSIZ, "%s", name.c_str());
  if (::ioctl(fd, SIOCGIFFLAGS, &ifr) < 0) return false;
  ifr.ifr_flags = static_cast<short>(up ? (ifr.ifr_flags | IFF_UP) : (ifr.ifr_flags & ~IFF_UP));
  return ::ioctl(fd, SIOCSIFFLAGS, &ifr) == 0;
}

// SIGKILLs the process whose pid is in `pid_file` and waits, at most guard_us, until it is gone
// (its parent, the harness, reaps it). Returns an empty string on success, else why not.
std::string kill_node(const std::string& pid_file, std::uint64_t guard_us) {
  std::FILE* f = std::fopen(pid_file.c_str(), "r");
  if (f == nullptr) return "cannot read the node's pid file " + pid_file + ": " + std::strerror(errno);
  long pid = 0;
  const int n = std::fscanf(f, "%ld", &pid);
  std::fclose(f);
  if (n != 1 || pid <= 1) return pid_file + ": no process id in it";
  if (::kill(static_cast<pid_t>(pid), SIGKILL) != 0) return "kill " + std::to_string(pid) + ": " + std::strerror(errno);
  const std::uint64_t give_up = SocketCan::monotonic_us() + guard_us;
  while (::kill(static_cast<pid_t>(pid), 0) == 0) {
    if (SocketCan::monotonic_us() > give_up) return "the node (pid " + std::to_string(pid) + ") did not go away";
    sleep_ms(5);
  }
  return {};
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())));
  return v[i];
}

}  // namespace

int run_plant(const PlantConfig& cfg, PlantSummary& S) {
  S = PlantSummary{};
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  SocketCan bus;
  fmp::platform::SocketCanOptions opt;
  opt.rcvbuf_bytes = 1 << 21;
  opt.sndbuf_bytes = 1 << 20;
  // The plant is test infrastructure: a kernel filter keeps junk traffic on other identifiers
  // from waking it (junk on the protocol's identifiers still arrives and is rejected). The node
  // under test takes no filter and sees everything.
  static const std::uint32_t ids[] = {PlannedAction::kId, PlannerStatus::kId, PlannerHeartbeat::kId};
  opt.filter_ids = ids;
  opt.filter_count = 3;
  if (bus.open(cfg.iface.c_str(), opt) != CanIoStatus::ok) {
    std::fprintf(stderr, "hil_plant: cannot open %s: %s\n", cfg.iface.c_str(), std::strerror(bus.last_errno()));
    return 2;
  }
  FaultyBus fbus(bus, cfg.faults, cfg.lockstep, cfg.seed, S);
  std::mt19937 rng(cfg.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double time_unit_s = std::sqrt(cfg.leg_length_m / 9.80665);
  const sim::Params& params = cfg.robot.params;

  TxChannel<ApexState> tx_apex;
  TxChannel<GoalCommand> tx_goal;
  TxChannel<PlantHeartbeat> tx_hb;
  RxChannel<PlannedAction> rx_action{E2EConfig{14, 0, 0}};
  RxChannel<PlannerStatus> rx_status{E2EConfig{14, 0, 0}};
  RxChannel<PlannerHeartbeat> rx_hb{E2EConfig{14, 0, 0}};

  std::vector<Row> rows;
  rows.reserve(static_cast<std::size_t>(std::max(0L, cfg.steps)));
  std::vector<double> latencies;
  std::vector<long> goal_starts;
  const std::uint64_t t0 = SocketCan::monotonic_us();
  std::uint64_t last_hb = 0;

  double y = cfg.y0, xd = cfg.xd0, x = 0, t = 0;
  ApexMode mode = ApexMode::running;
  double held_alpha = 0.0, held_dL = 0.034;
  GoalCommand goal;
  goal.horizon = static_cast<std::uint8_t>(cfg.horizon);

  // Reads the bus until `until_us` or (want >= 0) the answer for seq `want` arrived.
  // Returns true with the action in `got` if it did.
  // Lockstep: with ack_ms >= 0 it returns once the node acknowledged bus time ack_ms (true if
  // the answer arrived before that); `acked` tells an acknowledgement from the wall-time guard.
  long cur_step = -1;
  std::uint64_t cur_sent_us = 0;
  Row row;                 // the step being run
  Row* pending = nullptr;  // &row while its answer may arrive
  long long ack_ms = -1;
  bool acked = false, got_want = false, node_booting = false;
  auto pump = [&](std::uint64_t until_us, long want, PlannedAction* got) -> bool {
    got_want = false;
    acked = false;
    for (;;) {
      const std::uint64_t now = SocketCan::monotonic_us();
      fbus.flush(now);
      if (!cfg.lockstep && now - last_hb >= 100000) {  // real time: 10 Hz plant heartbeat
        last_hb = now;
        PlantHeartbeat hb;
        hb.state = NodeState::operational;
        hb.uptime_ms = static_cast<std::uint32_t>((now - t0) / 1000);
        const long rej = S.rx_rejected;
        hb.rx_errors = static_cast<std::uint16_t>(std::min(rej, 65535L));
        fbus.send(tx_hb.make(hb), kFaultHeartbeat);
      }
      if (now >= until_us || g_stop) return got_want;
      std::uint64_t wait_until = std::min(until_us, fbus.next_release());
      if (!cfg.lockstep) wait_until = std::min(wait_until, last_hb + 100000);
      const int wait_ms = wait_until > now ? static_cast<int>(std::min<std::uint64_t>((wait_until - now + 999) / 1000, 50)) : 0;
      Frame f;
      RxMeta meta;
      const CanIoStatus st = bus.receive(f, meta, wait_ms);
      if (st != CanIoStatus::ok) continue;
      const std::uint64_t rx = meta.mono_time_us;
      if (f.extended || f.remote || find_message(f) == nullptr) { ++S.rx_foreign; continue; }  // (filtered)
      if (f.id == PlannedAction::kId) {
        const RxResult r = rx_action.on_frame(f, rx, rx);
        if (!r.usable()) { if (r.decode != DecodeStatus::wrong_id) ++S.rx_rejected; continue; }
        const PlannedAction& a = rx_action.latest();
        if (want >= 0 && !got_want && a.apex_seq == static_cast<std::uint16_t>(want)) {
          *got = a;
          got_want = true;
          latencies.push_back(static_cast<double>(rx - cur_sent_us));
          if (ack_ms < 0) return true;  // lockstep: the step ends with the acknowledgement
          continue;
        }
        const long back = static_cast<long>(static_cast<std::uint16_t>(static_cast<std::uint16_t>(cur_step) - a.apex_seq));
        if (back > 0 && back < 1000) ++S.late_answers;
        else ++S.early_answers;
      } else if (f.id == PlannerStatus::kId) {
        const RxResult r = rx_status.on_frame(f, rx, rx);
        if (!r.usable()) { if (r.decode != DecodeStatus::wrong_id) ++S.rx_rejected; continue; }
        ++S.status_frames;
        const PlannerStatus& ps = rx_status.latest();
        if (pending && (pending->step & 0xFF) == ps.apex_seq_lo && pending->status < 0) {
          pending->status = static_cast<int>(ps.status);
          pending->iterations = ps.iterations;
          pending->solve_us = ps.solve_time_us;
          pending->min_margin = ps.min_margin;
          continue;
        }
        for (long i = static_cast<long>(rows.size()) - 1; i >= 0 && i >= static_cast<long>(rows.size()) - 4; --i) {
          Row& past = rows[static_cast<std::size_t>(i)];
          if ((past.step & 0xFF) == ps.apex_seq_lo && past.status < 0) {
            past.status = static_cast<int>(ps.status);
            past.iterations = ps.iterations;
            past.solve_us = ps.solve_time_us;
            past.min_margin = ps.min_margin;
            break;
          }
        }
      } else if (f.id == PlannerHeartbeat::kId) {
        PlannerHeartbeat hb;
        // A node that reports booting has (re)started: its counters start afresh.
        const bool booting = decode(f, hb) == DecodeStatus::ok && hb.state == NodeState::booting;
        if (booting && !node_booting) {
          ++S.node_reboots_seen;
          rx_action.restart_sequence();
          rx_status.restart_sequence();
          rx_hb.restart_sequence();
        }
        if (decode(f, hb) == DecodeStatus::ok) node_booting = booting;
        const RxResult r = rx_hb.on_frame(f, rx, rx);
        if (r.usable()) S.planner_rx_errors = rx_hb.latest().rx_errors;
        else if (r.decode != DecodeStatus::wrong_id) ++S.rx_rejected;
        // Lockstep acknowledgement: the node has handled everything sent before bus time ack_ms.
        if (ack_ms >= 0 && decode(f, hb) == DecodeStatus::ok && static_cast<long long>(hb.uptime_ms) >= ack_ms) {
          acked = true;
          if (want < 0 || got_want) return got_want;
        }
      }
    }
  };

  // Lockstep bus time: announced in PlantHeartbeat.Uptime, outside the fault model.
  std::mt19937 junk_rng(cfg.seed * 2654435761u + 3u);
  long long bus_ms = 0;
  auto send_clock = [&](long long ms) {
    PlantHeartbeat hb;
    hb.state = NodeState::operational;
    hb.uptime_ms = static_cast<std::uint32_t>(ms);
    hb.rx_errors = static_cast<std::uint16_t>(std::min(S.rx_rejected, 65535L));
    fbus.send_unfaulted(tx_hb.make(hb));
    ++S.clock_frames;
  };
  const std::uint64_t guard_us = static_cast<std::uint64_t>(cfg.lockstep_timeout_ms * 1000.0);
  int rc = 0;
  // Handshake: advance the bus clock by 1 ms until the node acknowledges it (it may still be
  // opening its socket).
  auto handshake = [&]() -> bool {
    const std::uint64_t give_up = SocketCan::monotonic_us() + guard_us;
    bool up = false;
    while (!up && !g_stop && SocketCan::monotonic_us() < give_up) {
      send_clock(++bus_ms);
      ack_ms = bus_ms;
      pump(SocketCan::monotonic_us() + 200000, -1, nullptr);
      up = acked;
    }
    ack_ms = -1;
    return up;
  };
  if (cfg.lockstep && !handshake()) {
    std::fprintf(stderr, "hil_plant: the node never acknowledged the bus clock (planner_node --clock plant?)\n");
    ++S.ack_timeouts;
    rc = 3;
  }
  auto in_window = [](const std::vector<std::pair<long, long>>& ws, long k) {
    for (const auto& w : ws)
      if (k >= w.first && k < w.first + w.second) return true;
    return false;
  };
  auto starts_at = [](const std::vector<std::pair<long, long>>& ws, long k) {
    for (const auto& w : ws)
      if (w.first == k) return true;
    return false;
  };
  auto ends_at = [](const std::vector<std::pair<long, long>>& ws, long k) {
    for (const auto& w : ws)
      if (w.first + w.second == k) return true;
    return false;
  };
  // Begins and ends the outages at the start of step k (lockstep). Returns 0, or the run's rc.
  auto outages_at = [&](long k) -> int {
    const bool node_back = ends_at(cfg.faults.node_restarts, k), iface_back = ends_at(cfg.faults.iface_downs, k);
    if (node_back) {
      const std::string flag = cfg.faults.node_pid_file + ".restart";
      std::FILE* f = std::fopen(flag.c_str(), "w");
      if (f == nullptr) {
        std::fprintf(stderr, "hil_plant: step %ld: cannot create %s: %s\n", k, flag.c_str(), std::strerror(errno));
        return 2;
      }
      std::fclose(f);
    }
    if (iface_back && !set_interface_up(bus.fd(), cfg.iface, true)) {
      std::fprintf(stderr, "hil_plant: step %ld: cannot set %s up: %s\n", k, cfg.iface.c_str(), std::strerror(errno));
      return 2;
    }
    if ((node_back || iface_back) && !handshake()) {
      std::fprintf(stderr, "hil_plant: step %ld: the node did not acknowledge the bus clock after the outage\n", k);
      ++S.ack_timeouts;
      return 3;
    }
    if (starts_at(cfg.faults.node_restarts, k)) {
      const std::string why = kill_node(cfg.faults.node_pid_file, guard_us);
      if (!why.empty()) {
        std::fprintf(stderr, "hil_plant: step %ld: %s\n", k, why.c_str());
        return 2;
      }
      ++S.node_restarts;
    }
    if (starts_at(cfg.faults.iface_downs, k)) {
      if (!set_interface_up(bus.fd(), cfg.iface, false)) {
        std::fprintf(stderr, "hil_plant: step %ld: cannot set %s down: %s\n", k, cfg.iface.c_str(), std::strerror(errno));
        return 2;
      }
      ++S.iface_downs;
    }
    for (const auto& c : cfg.faults.clock_steps) {
      if (c.first != k) continue;
      if (bus_ms + c.second < 1) {
        std::fprintf(stderr, "hil_plant: step %ld: a clock step of %ld ms would take the bus clock (%lld ms) below 1 ms\n",
                     k, c.second, bus_ms);
        return 2;
      }
      bus_ms += c.second;
      ++S.clock_steps_applied;
    }
    return 0;
  };

  std::uint64_t apex_wall = SocketCan::monotonic_us();
  for (long k = 0; k < cfg.steps && !g_stop && rc == 0; ++k) {
    if (cfg.lockstep && (rc = outages_at(k)) != 0) break;
    const bool outage = in_window(cfg.faults.node_restarts, k) || in_window(cfg.faults.iface_downs, k);
    if (cfg.lockstep) {
      bus_ms += cfg.lockstep_period_ms;
      send_clock(bus_ms);
    }
    if (k % std::max(1L, cfg.goal_every) == 0) {
      goal.goal_id = static_cast<std::uint16_t>(goal.goal_id + 1);
      goal.y_goal = cfg.goal_y_min + (cfg.goal_y_max - cfg.goal_y_min) * uni(rng);
      goal.xd_goal = cfg.goal_xd_min + (cfg.goal_xd_max - cfg.goal_xd_min) * uni(rng);
      goal_starts.push_back(k);
      ++S.goals;
    }
    bool silent = false;
    for (const auto& w : cfg.faults.silences) silent = silent || (k >= w.first && k < w.first + w.second);
    fbus.set_silent(silent);
    S.silenced_steps += silent;
    GoalCommand gq;  // what the node decodes (quantised)
    decode(encode(goal, 0), gq);
    fbus.send(tx_goal.make(goal), kFaultGoal);  // refreshed every step (the node ignores repeats)

    row = Row{};
    pending = &row;
    row.step = k;
    row.t = t;
    row.x = x;
    row.y = y;
    row.xd = xd;
    row.y_meas = y + cfg.noise_y * gauss(rng);
    row.xd_meas = xd + cfg.noise_xd * gauss(rng);
    row.goal_y = gq.y_goal;
    row.goal_xd = gq.xd_goal;
    row.goal_id = goal.goal_id;
    ApexState as;
    as.mode = mode;
    as.apex_seq = static_cast<std::uint16_t>(k);
    as.y = row.y_meas;
    as.xd = row.xd_meas;
    cur_step = k;
    cur_sent_us = SocketCan::monotonic_us();
    fbus.send(tx_apex.make(as), kFaultApex);

    std::uint64_t due;
    if (cfg.lockstep) {
      for (long j = 0; j < cfg.junk_per_step; ++j) fbus.send_unfaulted(make_junk(junk_rng, cfg.junk_protocol_pct, S));
      fbus.release_all();
      bus_ms += cfg.lockstep_deadline_ms;
      send_clock(bus_ms);
      ack_ms = bus_ms;
      due = SocketCan::monotonic_us() + guard_us;
    } else {
      double drop = y - std::cos(held_alpha);
      if (drop <= 0) drop = y - std::cos(0.4);
      const double t_td = drop > 0 ? std::sqrt(2.0 * drop) : 0.0;
      due = apex_wall + static_cast<std::uint64_t>(t_td * time_unit_s * 1e6);
    }
    PlannedAction a;
    // In an outage nothing can answer or acknowledge: the step is a miss.
    const bool got = outage ? (acked = true, false) : pump(due, k, &a);
    if (cfg.lockstep) {
      ack_ms = -1;
      if (!acked) {
        std::fprintf(stderr, "hil_plant: step %ld: no acknowledgement of bus time %lld ms within %.0f ms of wall time\n",
                     k, bus_ms, cfg.lockstep_timeout_ms);
        ++S.ack_timeouts;
        rc = 3;
        break;
      }
    }
    if (got) {
      ++S.answered;
      row.answered = 1;
      row.source = static_cast<int>(a.source);
      row.fallback = a.fallback ? 1 : 0;
      row.latency_us = latencies.back();
      if (a.fallback) {
        ++S.fallbacks;
        ++S.fallback_source[static_cast<int>(a.source) & 3];
      } else {
        ++S.plans;
      }
      held_alpha = a.alpha;
      held_dL = a.delta_l;
    } else {
      ++S.deadline_misses;
      row.deadline_miss = 1;
    }
    row.alpha = held_alpha;
    row.dL = held_dL;
    rows.push_back(row);
    pending = nullptr;

    const sim::StepResult r = sim::step(params, y, xd, held_alpha, held_dL);
    rows.back().step_status = static_cast<int>(r.status);
    double step_time;
    if (r.status != sim::StepStatus::valid) {
      ++S.falls;
      ++S.falls_by_status[static_cast<int>(r.status) & 7];
      rows.back().fall = 1;
      if (cfg.verbose)
        std::fprintf(stderr, "hil_plant: fall at step %ld: %s (y %.4f xd %.4f alpha %.4f dL %.4f)\n", k,
                     sim::to_string(r.status), y, xd, held_alpha, held_dL);
      y = cfg.y0;
      xd = cfg.xd0;
      mode = ApexMode::reset_after_fall;
      step_time = 1.0;  // the reset takes a nominal time unit
    } else {
      x += r.dx;
      y = r.y1;
      xd = r.xd1;
      mode = ApexMode::running;
      step_time = r.t_touchdown + r.t_stance + r.t_apex;
    }
    for (const auto& p : cfg.pushes)
      if (p.first == k) xd += p.second;
    t += step_time;
    if (!cfg.lockstep) {
      apex_wall += static_cast<std::uint64_t>(step_time * time_unit_s * 1e6);
      pump(apex_wall, -1, nullptr);
    }
  }
  S.steps = static_cast<long>(rows.size());
  for (const auto& w : cfg.faults.silences) {
    const long end = w.first + w.second;
    for (long k = w.first; k < end && k < S.steps; ++k) S.silenced_fallbacks += rows[k].answered && rows[k].fallback;
    long k = end;
    while (k < S.steps && !(rows[k].answered && !rows[k].fallback)) ++k;
    S.handback_max_steps = std::max(S.handback_max_steps, k - end);
  }
  for (const auto* ws : {&cfg.faults.node_restarts, &cfg.faults.iface_downs}) {
    for (const auto& w : *ws) {
      const long end = w.first + w.second;
      ++S.outage_windows;
      for (long k = w.first; k < end && k < S.steps; ++k) {
        ++S.outage_steps;
        S.outage_misses += rows[k].deadline_miss;
        S.outage_falls += rows[k].fall;
      }
      long k = end;
      while (k < S.steps && !rows[k].answered) ++k;
      S.outage_answer_max_steps = std::max(S.outage_answer_max_steps, k - end);
      k = end;
      while (k < S.steps && !(rows[k].answered && !rows[k].fallback)) ++k;
      S.outage_plan_max_steps = std::max(S.outage_plan_max_steps, k - end);
    }
  }
  if (cfg.stop_node) {
    ApexState stop;
    stop.mode = ApexMode::stopped;
    stop.apex_seq = static_cast<std::uint16_t>(S.steps);
    stop.y = y;
    stop.xd = xd;
    for (int i = 0; i < 3; ++i) {  // not through the fault injector: the run is over
      ++S.frames_sent;
      if (bus.send(tx_apex.make(stop), 20) != CanIoStatus::ok) ++S.send_failures;
      pump(SocketCan::monotonic_us() + 20000, -1, nullptr);
    }
  } else {
    pump(SocketCan::monotonic_us() + 20000, -1, nullptr);
  }
  S.wall_s = static_cast<double>(SocketCan::monotonic_us() - t0) * 1e-6;
  S.kernel_drops = bus.rx_dropped();

  // Goal tracking: the last track_last apexes before each goal change (or the end).
  double sy = 0, sx = 0, sw = 0;
  long n = 0, segs = 0, reached = 0;
  goal_starts.push_back(S.steps);
  for (std::size_t g = 0; g + 1 < goal_starts.size(); ++g) {
    const long end = goal_starts[g + 1];  // first step of the next goal: its apex ends this segment
    const long begin = std::max(goal_starts[g] + 1, end - cfg.track_last + 1);
    if (end - goal_starts[g] < 2) continue;
    double seg_w = 0;
    long seg_n = 0;
    for (long k = begin; k <= end && k < S.steps; ++k) {
      // Apex k is the result of step k-1, which planned for the goal of row k-1.
      const Row& r = rows[static_cast<std::size_t>(k)];
      const Row& prev = rows[static_cast<std::size_t>(k - 1)];
      const double dy = std::fabs(r.y - prev.goal_y), dx = std::fabs(r.xd - prev.goal_xd);
      sy += dy;
      sx += dx;
      const double w = std::sqrt(cfg.robot.objective_y * dy * dy + cfg.robot.objective_xd * dx * dx);
      sw += w;
      seg_w += w;
      ++n;
      ++seg_n;
    }
    if (seg_n > 0) {
      ++segs;
      if (seg_w / double(seg_n) < 0.05) ++reached;
    }
  }
  if (n > 0) {
    S.track_y = sy / double(n);
    S.track_xd = sx / double(n);
    S.track_w = sw / double(n);
  }
  S.track_reached = segs > 0 ? double(reached) / double(segs) : 0.0;
  S.lat_median_us = percentile(latencies, 0.5);
  S.lat_p99_us = percentile(latencies, 0.99);
  S.lat_max_us = latencies.empty() ? 0 : *std::max_element(latencies.begin(), latencies.end());

  if (!cfg.csv_path.empty()) {
    std::FILE* f = std::fopen(cfg.csv_path.c_str(), "w");
    if (f) {
      std::fprintf(f, "step,time,x,y,xd,y_meas,xd_meas,goal_y,goal_xd,goal_id,alpha,dL,answered,source,fallback,"
                      "status,iterations,solve_us,min_margin,latency_us,deadline_miss,step_status,fall\n");
      for (const Row& r : rows)
        std::fprintf(f, "%ld,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.6f,%ld,%.6f,%.6f,%d,%d,%d,%d,%d,%d,%.4f,%.1f,%d,%d,%d\n",
                     r.step, r.t, r.x, r.y, r.xd, r.y_meas, r.xd_meas, r.goal_y, r.goal_xd, r.goal_id, r.alpha, r.dL,
                     r.answered, r.source, r.fallback, r.status, r.iterations, r.solve_us, r.min_margin,
                     r.latency_us, r.deadline_miss, r.step_status, r.fall);
      std::fclose(f);
    } else {
      std::fprintf(stderr, "hil_plant: cannot write %s\n", cfg.csv_path.c_str());
    }
  }
  if (!cfg.json_path.empty()) {
    std::FILE* f = std::fopen(cfg.json_path.c_str(), "w");
    if (f) {
      std::fputs(summary_json(cfg, S).c_str(), f);
      std::fputc('\n', f);
      std::fclose(f);
    }
  }
  return rc;
}

std::string summary_json(const PlantConfig& cfg, const PlantSummary& s) {
  char b[4096];
  std::string falls = "{";
  for (int i = 1; i < sim::kStepStatusCount; ++i) {
    char e[64];
    std::snprintf(e, sizeof e, "%s\"%s\": %ld", i > 1 ? ", " : "", sim::to_string(static_cast<sim::StepStatus>(i)),
                  s.falls_by_status[i]);
    falls += e;
  }
  falls += "}";
  std::snprintf(
      b, sizeof b,
      "{\"clock\": \"%s\", \"seed\": %u, \"steps\": %ld, \"answered\": %ld, \"deadline_misses\": %ld, "
      "\"late_answers\": %ld, \"early_answers\": %ld, \"falls\": %ld, \"falls_by_status\": %s, \"plans\": %ld, "
      "\"fallbacks\": %ld, \"fallbacks_by_source\": {\"previous_plan\": %ld, \"max_margin\": %ld, \"hold\": %ld}, "
      "\"status_frames\": %ld, \"goals\": %ld, \"goal_tracking\": {\"last_steps\": %d, \"mean_abs_y\": %.5f, "
      "\"mean_abs_xd\": %.5f, \"mean_weighted\": %.5f, \"reached_share\": %.4f}, "
      "\"latency_us\": {\"median\": %.0f, \"p99\": %.0f, \"max\": %.0f}, "
      "\"faults\": {\"drop_pct\": %.2f, \"corrupt_pct\": %.2f, \"duplicate_pct\": %.2f, \"delay_pct\": %.2f, "
      "\"delay_ms\": %.1f, \"dropped\": %ld, \"corrupted\": %ld, \"duplicated\": %ld, \"delayed\": %ld}, "
      "\"frames_sent\": %ld, \"send_failures\": %ld, \"rx_rejected\": %ld, \"rx_foreign\": %ld, "
      "\"kernel_drops\": %ld, \"planner_rx_errors\": %ld, \"wall_s\": %.2f}",
      cfg.lockstep ? "lockstep" : "realtime", cfg.seed, s.steps, s.answered, s.deadline_misses, s.late_answers,
      s.early_answers, s.falls, falls.c_str(), s.plans, s.fallbacks, s.fallback_source[1], s.fallback_source[2],
      s.fallback_source[3], s.status_frames, s.goals, cfg.track_last, s.track_y, s.track_xd, s.track_w,
      s.track_reached, s.lat_median_us, s.lat_p99_us, s.lat_max_us, cfg.faults.drop_pct, cfg.faults.corrupt_pct,
      cfg.faults.duplicate_pct, cfg.faults.delay_pct, cfg.faults.delay_ms, s.faults_drop, s.faults_corrupt,
      s.faults_duplicate, s.faults_delay, s.frames_sent, s.send_failures, s.rx_rejected, s.rx_foreign,
      s.kernel_drops, s.planner_rx_errors, s.wall_s);
  std::string out(b);
  out.pop_back();  // the closing brace: the per-message counts follow
  static const char* names[kFaultMessages] = {"ApexState", "GoalCommand", "PlantHeartbeat"};
  out += ", \"faults_by_message\": {";
  for (int i = 0; i < kFaultMessages; ++i) {
    const FaultCounts& c = s.faults[i];
    std::snprintf(b, sizeof b, "%s\"%s\": {\"sent\": %ld, \"dropped\": %ld, \"corrupted\": %ld, \"duplicated\": %ld, "
                  "\"delayed\": %ld}", i ? ", " : "", names[i], c.sent, c.dropped, c.corrupted, c.duplicated, c.delayed);
    out += b;
  }
  std::snprintf(b, sizeof b,
                "}, \"junk\": {\"per_step\": %ld, \"protocol_pct\": %.2f, \"foreign\": %ld, \"ApexState\": %ld, "
                "\"GoalCommand\": %ld, \"PlantHeartbeat\": %ld}, \"lockstep\": {\"period_ms\": %ld, "
                "\"deadline_ms\": %ld, \"delay_frames\": %d, \"clock_frames\": %ld, \"ack_timeouts\": %ld}, "
                "\"silence\": {\"windows\": %zu, \"steps\": %ld, \"frames\": %ld, \"fallback_answers\": %ld, "
                "\"handback_max_steps\": %ld}, \"outage\": {\"windows\": %ld, \"node_restarts\": %ld, "
                "\"iface_downs\": %ld, \"steps\": %ld, \"misses\": %ld, \"falls\": %ld, \"answer_after_max_steps\": %ld, "
                "\"plan_after_max_steps\": %ld, \"node_reboots_seen\": %ld, \"sends_while_down\": %ld}, "
                "\"clock_steps\": %ld}",
                cfg.junk_per_step, cfg.junk_protocol_pct, s.junk_foreign, s.junk_apex, s.junk_goal, s.junk_heartbeat,
                cfg.lockstep_period_ms, cfg.lockstep_deadline_ms, cfg.faults.delay_frames, s.clock_frames,
                s.ack_timeouts, cfg.faults.silences.size(), s.silenced_steps, s.silenced_frames, s.silenced_fallbacks,
                s.handback_max_steps, s.outage_windows, s.node_restarts, s.iface_downs, s.outage_steps,
                s.outage_misses, s.outage_falls, s.outage_answer_max_steps, s.outage_plan_max_steps,
                s.node_reboots_seen, s.sends_while_down, s.clock_steps_applied);
  out += b;
  return out;
}

void print_summary(const PlantSummary& s, std::FILE* out) {
  std::fprintf(out, "plant: %ld steps in %.1f s; answered %ld, deadline misses %ld (late %ld, early %ld)\n", s.steps,
               s.wall_s, s.answered, s.deadline_misses, s.late_answers, s.early_answers);
  std::fprintf(out, "plant: falls %ld (", s.falls);
  for (int i = 1; i < sim::kStepStatusCount; ++i)
    if (s.falls_by_status[i]) std::fprintf(out, " %s %ld", sim::to_string(static_cast<sim::StepStatus>(i)), s.falls_by_status[i]);
  std::fprintf(out, " )\n");
  std::fprintf(out, "plant: plans %ld, fallbacks %ld (previous_plan %ld, max_margin %ld, hold %ld)\n", s.plans,
               s.fallbacks, s.fallback_source[1], s.fallback_source[2], s.fallback_source[3]);
  std::fprintf(out, "plant: goals %ld, tracking over the last steps of each goal: mean |dy| %.4f, |dxd| %.4f, "
                    "weighted %.4f, reached (< 0.05) %.1f %%\n",
               s.goals, s.track_y, s.track_xd, s.track_w, 100.0 * s.track_reached);
  std::fprintf(out, "plant: planner latency over the bus: median %.0f us, p99 %.0f us, max %.0f us\n", s.lat_median_us,
               s.lat_p99_us, s.lat_max_us);
  std::fprintf(out, "plant: faults injected: dropped %ld, corrupted %ld, duplicated %ld, delayed %ld of %ld frames sent; "
                    "send failures %ld; rejected %ld, foreign %ld, kernel drops %ld; planner RxErrors %ld\n",
               s.faults_drop, s.faults_corrupt, s.faults_duplicate, s.faults_delay, s.frames_sent, s.send_failures,
               s.rx_rejected, s.rx_foreign, s.kernel_drops, s.planner_rx_errors);
  if (s.clock_frames > 0)
    std::fprintf(out, "plant: lockstep: %ld clock frames, %ld acknowledgement timeouts; junk sent: %ld foreign, "
                      "%ld ApexState, %ld GoalCommand, %ld PlantHeartbeat (bad CRC)\n",
                 s.clock_frames, s.ack_timeouts, s.junk_foreign, s.junk_apex, s.junk_goal, s.junk_heartbeat);
  if (s.outage_windows > 0)
    std::fprintf(out, "plant: outages: %ld node restarts, %ld interface downs, %ld steps without a node (%ld misses, "
                      "%ld falls); answered again at most %ld and planned again at most %ld steps after; %ld sends "
                      "refused while down; node (re)boots seen %ld\n",
                 s.node_restarts, s.iface_downs, s.outage_steps, s.outage_misses, s.outage_falls,
                 s.outage_answer_max_steps, s.outage_plan_max_steps, s.sends_while_down, s.node_reboots_seen);
  if (s.clock_steps_applied > 0) std::fprintf(out, "plant: bus clock steps applied: %ld\n", s.clock_steps_applied);
  if (s.silenced_steps > 0)
    std::fprintf(out, "plant: silences: %ld steps, %ld frames lost; %ld of those steps answered with a fallback; "
                      "a fresh plan at most %ld steps after a silence ended\n",
                 s.silenced_steps, s.silenced_frames, s.silenced_fallbacks, s.handback_max_steps);
}

}  // namespace fmp::hil
