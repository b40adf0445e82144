// Fuzzes the planner node (fmp/node.hpp) as a stateful machine: the input is a node
// configuration and then a stream of events (well-formed or mangled frames, clock advances,
// ticks); every frame the node sends is checked against the rules at the top of node.hpp.
//
// Input: 6 configuration bytes, then events of 12 bytes:
//   kind, time step, then up to 10 bytes of payload (unused bytes are ignored).
// Time is a manual clock, frozen during each call, so a run depends on the input only; the
// planner is kept cheap (N = 2, a few SQP iterations) so an input runs in milliseconds.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "fmp/node.hpp"
#include "fuzz_support.hpp"

using namespace fmp;
using namespace fmp::can;

namespace {

using Scalar = float;
constexpr int kHorizon = 2;
using Node = PlannerNode<Scalar, kHorizon>;
using Box = HopperBox<Scalar>;

constexpr std::size_t kConfigBytes = 6;
constexpr std::size_t kEventBytes = 12;
constexpr int kMaxEvents = 32;  // bounds the time per input (each answer may solve or search)

struct ManualClock {
  std::uint64_t t = 1000000;
  std::uint64_t now_us() const noexcept { return t; }
};

// The node is large and must start from its constructed state for every input (setup()
// alone keeps e.g. the transmit counters): re-construct it in static storage.
Node& fresh_node() {
  alignas(Node) static unsigned char storage[sizeof(Node)];
  static Node* node = nullptr;
  if (node) node->~Node();
  node = new (storage) Node();
  return *node;
}

NodeConfig<Scalar> read_config(fmp::fuzz::ByteCursor& in) {
  NodeConfig<Scalar> c;
  const std::uint8_t a = in.u8(), b = in.u8(), d = in.u8(), e = in.u8(), f = in.u8(), g = in.u8();
  c.heartbeat_period_us = (a & 3u) * 20000u;
  c.goal_timeout_us = ((a >> 2) & 7u) * 10000u;
  c.missing_state_timeout_us = ((a >> 5) & 7u) * 5000u;
  c.action_deadline_us = (b & 7u) * 5000u;
  static constexpr std::uint64_t kBudgets[4] = {20000, 1000, 0, 5000};
  c.solve_budget_us = kBudgets[(b >> 3) & 3u];
  c.state_max_age_us = ((b >> 5) & 3u) * 10000u;
  c.state_timeout_us = (1u + (d & 7u)) * 50000u;
  c.max_predicted = static_cast<std::uint8_t>((d >> 3) & 3u);
  c.max_delta_counter = static_cast<std::uint8_t>(1u + e % 14u);
  c.fallback_epsilon = (d & 0x20u) ? Scalar(0) : Scalar(-1);
  c.planner.margin_constraints = (f & 1u) == 0;
  c.planner.objective = (f & 2u) ? PlannerObjective::none : PlannerObjective::state;
  c.planner.restart_on_infeasible = (f & 4u) != 0;
  c.planner.sqp.max_iter = 1 + ((f >> 3) & 7);
  c.planner.restart_max_iter = 1 + ((f >> 6) & 3);
  c.planner.replan_max_iter = 1 + (g & 3);
  c.planner.precheck_slack = (g & 4u) ? Scalar(-1) : Scalar(0.02);
  c.clock_step_us = (g & 8u) ? 0u : 1000000u;
  return c;
}

// The harness's own record of what the node was told, to judge its answers.
struct World {
  NodeConfig<Scalar> cfg;
  ManualClock clock;
  std::uint64_t last_rx_us = 0;  // reception times handed in never run backwards (E2E contract)
  TxCounter apex_counter, goal_counter, plant_hb_counter;
  std::uint16_t apex_seq = 0, goal_id = 0;
  // The goal the node adopted last (a usable GoalCommand with an acceptable horizon).
  bool goal_known = false;
  std::uint64_t goal_rx_us = 0;
  // Transmit counters expected on each stream the node sends.
  std::uint8_t next_counter_action = 0, next_counter_status = 0, next_counter_hb = 0;

  // The node's clock-step rule (fmp/node.hpp): a forward jump of more than clock_step_us
  // between two calls is not elapsed time, so the goal's age does not grow by it. (The
  // harness's clock never runs backwards.) Call before every call into the node.
  bool clock_started = false;
  std::uint64_t last_now_us = 0;
  void observe_clock(std::uint64_t now) {
    if (clock_started && cfg.clock_step_us > 0 && now - last_now_us > cfg.clock_step_us)
      goal_rx_us += now - last_now_us;
    clock_started = true;
    last_now_us = now;
  }

  bool goal_fresh(std::uint64_t now) const {
    if (!goal_known) return false;
    return cfg.goal_timeout_us == 0 || now <= goal_rx_us || now - goal_rx_us <= cfg.goal_timeout_us;
  }
};

// What the call being checked handed to the node.
struct CallContext {
  bool is_tick = false;
  bool apex_decoded = false;  // an ApexState frame that decodes
  ApexState apex{};
  std::uint64_t rx_us = 0;
  bool apex_stale_by_age = false;
  bool apex_usable = false, apex_stale = false;  // the node's E2E verdicts (its counters)
};

struct Answers {
  int actions = 0;
  int plans = 0;
};

// FMP_FUZZ_TRACE=1 prints every answer (to see what a corpus input exercises).
bool trace_enabled() {
  static const bool on = std::getenv("FMP_FUZZ_TRACE") != nullptr;
  return on;
}

bool action_in_box(const PlannedAction& a) {
  // One quantisation step of slack (the bus rounds to it).
  const double da = layout::planned_action::alpha.factor, dl = layout::planned_action::delta_l.factor;
  return a.alpha >= double(Box::alpha_min()) - da && a.alpha <= double(Box::alpha_max()) + da &&
         a.delta_l >= double(Box::dL_min()) - dl && a.delta_l <= double(Box::dL_max()) + dl;
}

Answers drain_and_check(Node& node, World& w, const CallContext& call) {
  Answers ans;
  Frame f;
  bool expect_status = false;
  PlannedAction last_action{};
  const std::uint64_t now = w.clock.t;
  while (node.outbox().pop(f)) {
    FMP_FUZZ_CHECK(!f.extended && !f.remote && f.dlc == 8);
    std::uint8_t counter = 0;
    if (f.id == kPlannedActionId) {
      FMP_FUZZ_CHECK(!expect_status);
      PlannedAction a;
      FMP_FUZZ_CHECK(decode(f, a, counter) == DecodeStatus::ok);
      FMP_FUZZ_CHECK(counter == w.next_counter_action);
      w.next_counter_action = static_cast<std::uint8_t>((counter + 1u) % kCounterModulo);
      FMP_FUZZ_CHECK(action_in_box(a));
      FMP_FUZZ_CHECK(a.fallback == (a.source != ActionSource::plan));
      ++ans.actions;
      if (trace_enabled())
        std::fprintf(stderr, "t=%llu seq=%u %s source=%u alpha=%.5f dL=%.5f\n",
                     static_cast<unsigned long long>(now), a.apex_seq, a.fallback ? "fallback" : "plan",
                     static_cast<unsigned>(a.source), a.alpha, a.delta_l);
      if (!a.fallback) {
        ++ans.plans;
        // A fresh plan answers the ApexState of this very call, measured in time, inside the
        // state box, for a goal that has not expired, with the solve budget fitting.
        FMP_FUZZ_CHECK(!call.is_tick && call.apex_decoded && call.apex_usable);
        FMP_FUZZ_CHECK(!call.apex_stale_by_age);
        FMP_FUZZ_CHECK(a.apex_seq == call.apex.apex_seq);
        FMP_FUZZ_CHECK(Box::contains_state(Scalar(call.apex.y), Scalar(call.apex.xd)));
        FMP_FUZZ_CHECK(w.goal_fresh(now));
        FMP_FUZZ_CHECK(w.cfg.solve_budget_us > 0);
        if (w.cfg.action_deadline_us > 0)
          FMP_FUZZ_CHECK(now + w.cfg.solve_budget_us + w.cfg.fallback_reserve_us <=
                         call.rx_us + w.cfg.action_deadline_us);
      }
      last_action = a;
      expect_status = true;
    } else if (f.id == kPlannerStatusId) {
      // Right after its PlannedAction, about the same apex and the same kind of answer.
      FMP_FUZZ_CHECK(expect_status);
      PlannerStatus s;
      FMP_FUZZ_CHECK(decode(f, s, counter) == DecodeStatus::ok);
      FMP_FUZZ_CHECK(counter == w.next_counter_status);
      w.next_counter_status = static_cast<std::uint8_t>((counter + 1u) % kCounterModulo);
      FMP_FUZZ_CHECK(s.apex_seq_lo == (last_action.apex_seq & 0xFFu));
      FMP_FUZZ_CHECK(s.fallback == last_action.fallback);
      // A plan-sourced answer is a solved plan, or the safe first action of one cut short.
      if (!s.fallback) FMP_FUZZ_CHECK(s.status == Status::solved || s.status == Status::time_limit);
      expect_status = false;
    } else if (f.id == kPlannerHeartbeatId) {
      FMP_FUZZ_CHECK(call.is_tick && !expect_status);
      PlannerHeartbeat hb;
      FMP_FUZZ_CHECK(decode(f, hb, counter) == DecodeStatus::ok);
      FMP_FUZZ_CHECK(counter == w.next_counter_hb);
      w.next_counter_hb = static_cast<std::uint8_t>((counter + 1u) % kCounterModulo);
    } else {
      FMP_FUZZ_CHECK(false);  // the node sends nothing else
    }
  }
  FMP_FUZZ_CHECK(!expect_status);
  FMP_FUZZ_CHECK(node.counters().outbox_overflow == 0);
  return ans;
}

// A time step from one byte: fine steps and big jumps (timeouts, missing apexes).
std::uint64_t time_step(std::uint8_t b) {
  static constexpr std::uint64_t kScale[4] = {100, 1000, 5000, 50000};
  return (b & 0x3Fu) * kScale[b >> 6];
}

// The counter for a frame the harness sends: mostly in sequence, sometimes repeated or
// arbitrary (lost, duplicated, reordered frames).
std::uint8_t pick_counter(TxCounter& tx, std::uint8_t b) {
  if (b < 0xC0) return tx.next();
  const std::uint8_t c = static_cast<std::uint8_t>(b & 0x0Fu);
  tx.value = static_cast<std::uint8_t>((c + 1u) % kCounterModulo);
  return c;
}

Frame make_apex(World& w, fmp::fuzz::ByteCursor& in) {
  const std::uint8_t seq_b = in.u8(), mode_b = in.u8(), counter_b = in.u8();
  ApexState s;
  // Usually the next apex; sometimes the same, a jump, or an arbitrary one.
  if (seq_b < 0xB0) w.apex_seq = static_cast<std::uint16_t>(w.apex_seq + 1u);
  else if (seq_b < 0xD0) {
  } else w.apex_seq = static_cast<std::uint16_t>(w.apex_seq + (seq_b & 0x1Fu));
  s.apex_seq = w.apex_seq;
  s.mode = static_cast<ApexMode>(mode_b < 0xE0 ? 0 : (mode_b < 0xF0 ? 1 : 2));
  // Mostly around the state box (0.7..1.3, -1.2..1.2), sometimes anywhere on the bus range.
  if (mode_b & 1u) {
    s.y = in.unit_range(0.0, 2.0);
    s.xd = in.unit_range(-4.0, 4.0);
  } else {
    s.y = in.unit_range(0.7, 1.3);
    s.xd = in.unit_range(-1.2, 1.2);
  }
  return encode(s, pick_counter(w.apex_counter, counter_b));
}

Frame make_goal(World& w, fmp::fuzz::ByteCursor& in) {
  const std::uint8_t h = in.u8(), id_b = in.u8(), counter_b = in.u8();
  GoalCommand g;
  g.horizon = static_cast<std::uint8_t>(h < 0x80 ? 0 : (h < 0xC0 ? kHorizon : (h & 0x0Fu)));
  if (id_b >= 0xC0) w.goal_id = static_cast<std::uint16_t>(w.goal_id + 1u);
  g.goal_id = w.goal_id;
  g.y_goal = in.unit_range(0.8, 1.2);
  g.xd_goal = in.unit_range(-1.0, 1.0);
  return encode(g, pick_counter(w.goal_counter, counter_b));
}

Frame make_raw(fmp::fuzz::ByteCursor& in) {
  static constexpr std::uint32_t kIds[8] = {kApexStateId, kGoalCommandId, kPlantHeartbeatId, kPlannedActionId,
                                            kPlannerStatusId, kPlannerHeartbeatId, 0x7FF, 0x0};
  const std::uint8_t sel = in.u8();
  Frame f;
  f.id = kIds[sel & 7u];
  f.extended = (sel & 0x08u) != 0;
  f.remote = (sel & 0x10u) != 0;
  f.dlc = (sel & 0x20u) ? static_cast<std::uint8_t>(in.u8() % 16u) : 8;
  for (std::uint8_t& b : f.data) b = in.u8();
  // Often a valid CRC, so the range checks and the node behind them see these bytes.
  if ((sel & 0x40u) && !f.extended && !f.remote) {
    if (f.id == kApexStateId) f.data[0] = e2e_crc(f.data, kApexStateDataId);
    if (f.id == kGoalCommandId) f.data[0] = e2e_crc(f.data, kGoalCommandDataId);
    if (f.id == kPlantHeartbeatId) f.data[0] = e2e_crc(f.data, kPlantHeartbeatDataId);
  }
  return f;
}

void feed(Node& node, World& w, const Frame& f, std::uint8_t age_b) {
  const std::uint64_t now = w.clock.t;
  std::uint64_t age = time_step(age_b) / 4;
  std::uint64_t rx = now > age ? now - age : 0;
  if (rx < w.last_rx_us) rx = w.last_rx_us;
  w.last_rx_us = rx;

  CallContext call;
  call.rx_us = rx;
  const NodeCounters before = node.counters();
  if (decode(f, call.apex) == DecodeStatus::ok) {
    call.apex_decoded = true;
    call.apex_stale_by_age = w.cfg.state_max_age_us > 0 && now > rx && now - rx > w.cfg.state_max_age_us;
  }
  w.observe_clock(now);
  node.on_frame(f, rx, w.clock);
  const NodeCounters& after = node.counters();
  call.apex_usable = after.apex.accepted > before.apex.accepted;
  call.apex_stale = after.apex.e2e[static_cast<unsigned>(E2EStatus::stale)] >
                    before.apex.e2e[static_cast<unsigned>(E2EStatus::stale)];
  const Answers ans = drain_and_check(node, w, call);

  // Exactly one answer for every ApexState used (fresh or stale) that is not `stopped`.
  const bool answerable = call.apex_decoded && (call.apex_usable || call.apex_stale) &&
                          call.apex.mode != ApexMode::stopped;
  FMP_FUZZ_CHECK(ans.actions == (answerable ? 1 : 0));

  // The goal the node now holds: a usable GoalCommand it did not refuse.
  GoalCommand g;
  if (decode(f, g) != DecodeStatus::ok) return;
  if (after.goal.accepted > before.goal.accepted && after.goal_horizon_refused == before.goal_horizon_refused) {
    w.goal_known = true;
    w.goal_rx_us = rx;
  }
}

void tick(Node& node, World& w) {
  CallContext call;
  call.is_tick = true;
  const std::uint32_t predicted_before = node.counters().fallback_reason[static_cast<unsigned>(FallbackReason::missing_state)];
  w.observe_clock(w.clock.t);
  node.tick(w.clock);
  const Answers ans = drain_and_check(node, w, call);
  // A tick answers only a missing apex, with a fallback, and only when configured to.
  FMP_FUZZ_CHECK(ans.plans == 0 && ans.actions <= 1);
  if (ans.actions == 1) {
    FMP_FUZZ_CHECK(w.cfg.missing_state_timeout_us > 0);
    FMP_FUZZ_CHECK(node.counters().fallback_reason[static_cast<unsigned>(FallbackReason::missing_state)] ==
                   predicted_before + 1);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < kConfigBytes) return 0;
  fmp::fuzz::ByteCursor in(data, size);
  World w;
  w.cfg = read_config(in);
  Node& node = fresh_node();
  FMP_FUZZ_CHECK(node.setup(w.cfg) == Status::solved);  // every configuration above is valid

  for (int n = 0; n < kMaxEvents && in.remaining() >= kEventBytes; ++n) {
    const std::uint8_t kind = in.u8();
    w.clock.t += time_step(in.u8());
    // Each event reads a fixed-size record, so a mutation of one event leaves the rest intact.
    fmp::fuzz::ByteCursor ev(data + (size - in.remaining()), kEventBytes - 2);
    for (std::size_t i = 0; i < kEventBytes - 2; ++i) (void)in.u8();
    const std::uint8_t age_b = static_cast<std::uint8_t>(kind >> 3);
    switch (kind & 7u) {
      case 0:
      case 1:
      case 2: feed(node, w, make_apex(w, ev), age_b); break;
      case 3: feed(node, w, make_goal(w, ev), age_b); break;
      case 4: feed(node, w, make_raw(ev), age_b); break;
      case 5: {
        PlantHeartbeat hb;
        hb.uptime_ms = static_cast<std::uint32_t>(w.clock.t / 1000u);
        feed(node, w, encode(hb, pick_counter(w.plant_hb_counter, ev.u8())), age_b);
        break;
      }
      default: tick(node, w); break;
    }
  }
  return 0;
}
