// The planner node: the firmware footstep planner behind the hopper bus protocol
// (firmware/can/README.md). Transport-agnostic: frames in, frames out, time from the caller.
//
//   fmp::PlannerNode<double, 4> node;                   // large: give it static storage
//   fmp::NodeConfig<double> cfg;                        // planner settings, budgets, timeouts
//   if (node.setup(cfg) != fmp::Status::solved) ...
//   for (;;) {
//     node.on_frame(frame, rx_time_us, clock);          // every received frame
//     node.tick(clock);                                 // periodically (heartbeat, missing state)
//     fmp::can::Frame out;
//     while (node.outbox().pop(out)) transport.send(out);
//   }
// `clock` is any object with `std::uint64_t now_us() const` (fmp/clock.hpp), on the same time
// base as rx_time_us; the solver reads it to honour its time budget. Overloads taking a plain
// `now_us` value exist (the time is then frozen for the call: only the iteration cap bounds
// the solve).
//
// What the node does (the rules the unit tests in tests/node check):
// - Every ApexState that decodes and passes the E2E check (counter, age) and is `running` or
//   `reset_after_fall` gets exactly one answer, immediately: a PlannedAction then a
//   PlannerStatus for its ApexSeq. `stopped` states get none.
// - The answer is a fresh plan (Fallback = 0, Source = plan) when a goal is known, the state
//   arrived in time, the solve budget fits before the deadline, and the planner reports
//   `solved`. Receding horizon: `replan` (warm start shifted by one step) when the previous
//   apex (ApexSeq - 1) was answered by a plan for the same goal; cold `plan` otherwise (goal
//   changed, a fallback or a gap in between, a reset after a fall).
// - Anytime: when the solve budget cuts the planner short (time_limit) and the first action of
//   its last iterate is safe (in the action box, M(s, a_0) >= epsilon: Plan::first_action_safe)
//   and its predicted next apex P(s, a_0) stays in the state box, that action is the answer:
//   Fallback = 0, Source = plan, PlannerStatus Status = time_limit. The next apex plans cold.
// - Otherwise a FALLBACK (Fallback = 1), chosen for the measured state s:
//     1. previous_plan: the next action of the last valid plan (a_{k} for the apex k steps
//        after the one it was planned for, k < N), if its learned margin M(s, a) >= epsilon
//        and the learned return map keeps the next apex P(s, a) inside the state box;
//     2. max_margin: else the action of greatest M(s, a) over the action box whose next apex
//        P(s, a) stays in the state box, a bounded search (a kGridAlpha x kGridDl grid, then
//        two kRefine x kRefine refinements around the best point at a quarter, then a
//        sixteenth of the grid spacing: 117 + 48 evaluations of M, and of P only for the
//        candidates that improve the best so far);
//     3. hold: the last action sent, only if s is not finite (nothing to evaluate M at).
//   The PlannerStatus then carries the planner's status when it ran and failed, else
//   bad_input (missing goal, stale or out-of-box state) or time_limit (no time to solve);
//   MinMargin is M(s, a) of the action sent.
// - Deadline: with `action_deadline_us` > 0, the action for an apex received at t must be sent
//   by t + action_deadline_us. The solve runs only if now + solve_budget_us +
//   fallback_reserve_us fits before that; the SQP gets solve_budget_us as its time budget.
//   solve_budget_us = 0 means no time to solve: every answer is a fallback (reason deadline).
// - A stale ApexState (older than `state_max_age_us` when handed in) is answered with a
//   fallback at its values (it is the freshest measurement there is). Repeated and
//   out-of-sequence ApexStates are not used and not answered (the answer for that apex went
//   out already, or the frame is not trustworthy).
// - Missing state: with `missing_state_timeout_us` > 0, the node expects the next ApexState
//   one apex period after the last (the period is measured between the last two consecutive
//   ApexStates). When none has arrived `missing_state_timeout_us` after that expected time, it
//   answers the next ApexSeq itself with a fallback at the state the learned return map
//   predicts from the last state and action (P(s, a)), and expects the one after a period
//   later; at most `max_predicted` times in a row. Measuring from the expected arrival, not
//   from the last answer, keeps consecutive predictions on the apex grid and never predicts
//   an apex that is merely not due yet.
// - The missing-state answer of a tick() is queued before its heartbeat, so a heartbeat with
//   Uptime t follows every answer the node gave up to t (a lockstep plant uses this as an
//   acknowledgement).
// - Bad frames (decode errors, E2E rejections) are counted per message and reason, ignored.
// - Heartbeats every heartbeat_period_us from tick(): operational after a plan, degraded
//   after a fallback, booting before the first answer.
// - Clock steps: a reading earlier than the last one, or more than `clock_step_us` after it, is
//   a step of the clock (a time-sync correction, the plant's clock restarting), not elapsed
//   time. The node then shifts its timers (expected apex, goal age, heartbeat) by the jump and
//   restarts E2E sequence tracking, so no timeout fires and no missing apex is predicted
//   because of the jump. Heartbeat Uptime keeps following the clock.
//
// Firmware rules: header-only, no heap, no exceptions, fixed sizes; the outbox has a fixed
// capacity (overflow counted, the newest frame dropped).
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>

#include "fmp/can/can.hpp"
#include "fmp/clock.hpp"
#include "fmp/footstep_planner.hpp"
#include "fmp/margin_search.hpp"
#include "fmp/mlp.hpp"
#include "fmp/status.hpp"

namespace fmp {

template <typename Scalar>
struct NodeConfig {
  PlannerSettings<Scalar> planner{};  // margin on/off, epsilon, objective, SQP (its
                                      // time_budget_us is replaced by solve_budget_us)
  std::uint64_t solve_budget_us = 20000;      // SQP time budget per apex; 0: never solve
  std::uint64_t action_deadline_us = 0;       // apex reception -> action due; 0: no deadline
  std::uint64_t fallback_reserve_us = 2000;   // time kept for the fallback search + sending
                                              // (a 400 MHz Cortex-M7 needs 9000: node image)
  std::uint64_t state_max_age_us = 50000;     // older ApexStates are stale (0: never)
  std::uint64_t state_timeout_us = 2000000;   // E2E re-sync after a gap this long
  std::uint64_t goal_timeout_us = 0;          // goal expires without a refresh (0: never)
  std::uint64_t heartbeat_period_us = 100000; // 0: no heartbeats
  std::uint64_t missing_state_timeout_us = 0; // slack after the expected next apex; 0: never
                                              // answer a missing apex
  std::uint8_t max_predicted = 3;             // consecutive predicted answers at most
  std::uint8_t max_delta_counter = 6;         // E2E: accepted counter jump (lost frames + 1)
  std::uint64_t clock_step_us = 1000000;      // a forward jump between two calls larger than
                                              // this is a clock step (0: only backward ones)
  Scalar fallback_epsilon = Scalar(-1);       // validity threshold of previous_plan;
                                              // < -0.5: use planner.epsilon
};

template <typename Scalar>
Status validate(const NodeConfig<Scalar>& c) {
  const Status s = validate(c.planner);
  if (s != Status::solved) return s;
  if (c.max_delta_counter < 1 || c.max_delta_counter > 14) return Status::bad_settings;
  if (!std::isfinite(c.fallback_epsilon)) return Status::bad_settings;
  return Status::solved;
}

// Why an answer was a fallback (index into NodeCounters::fallback_reason).
enum class FallbackReason : std::uint8_t {
  none = 0,
  missing_goal = 1,
  stale_state = 2,
  bad_state = 3,       // not finite / outside the state box (planner bad_input)
  deadline = 4,        // no time left for the solve budget
  planner_failed = 5,  // planner status other than solved
  missing_state = 6,   // no ApexState arrived: predicted state
};
inline constexpr int kFallbackReasonCount = 7;

constexpr const char* to_string(FallbackReason r) noexcept {
  switch (r) {
    case FallbackReason::none: return "none";
    case FallbackReason::missing_goal: return "missing_goal";
    case FallbackReason::stale_state: return "stale_state";
    case FallbackReason::bad_state: return "bad_state";
    case FallbackReason::deadline: return "deadline";
    case FallbackReason::planner_failed: return "planner_failed";
    case FallbackReason::missing_state: return "missing_state";
  }
  return "unknown";
}

// Per-message receive counters.
struct RxCounters {
  std::uint32_t accepted = 0;
  std::uint32_t decode[5] = {0, 0, 0, 0, 0};  // by can::DecodeStatus (index 0 unused)
  std::uint32_t e2e[6] = {0, 0, 0, 0, 0, 0};  // by can::E2EStatus (all, usable ones included)
  std::uint32_t rejected() const noexcept {
    return decode[1] + decode[2] + decode[3] + decode[4] + e2e[3] + e2e[4] + e2e[5];
  }
};

struct NodeCounters {
  RxCounters apex{}, goal{}, plant_heartbeat{};
  std::uint32_t foreign = 0;        // frames of no protocol message (not errors: ignored)
  std::uint32_t unexpected = 0;     // protocol frames this node sends itself (another planner?)
  std::uint32_t answered = 0;       // PlannedAction frames queued
  std::uint32_t plans = 0;          // answers from a fresh plan
  std::uint32_t cold_starts = 0, warm_starts = 0;
  std::uint32_t anytime = 0;        // of the plans: first actions of solves cut short (time_limit)
  std::uint32_t goal_box = 0;       // of the plans: planned to the goal box (GoalMode::box, Plan::goal_relaxed)
  std::uint32_t fallback_source[4] = {0, 0, 0, 0};  // by can::ActionSource (index 0 unused)
  std::uint32_t fallback_reason[kFallbackReasonCount] = {0, 0, 0, 0, 0, 0, 0};
  std::uint32_t planner_status[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};  // by Status, when it ran
  std::uint32_t stopped = 0;        // ApexStates with mode stopped
  std::uint32_t goal_horizon_refused = 0;  // GoalCommands with a Horizon other than 0 or N
  std::uint32_t heartbeats = 0;
  std::uint32_t outbox_overflow = 0;
  std::uint32_t clock_steps = 0;    // clock readings that jumped (see the header)
  std::uint64_t solve_us_max = 0;
  std::uint32_t fallbacks() const noexcept {
    return fallback_source[1] + fallback_source[2] + fallback_source[3];
  }
  std::uint32_t rx_errors() const noexcept {
    return apex.rejected() + goal.rejected() + plant_heartbeat.rejected();
  }
};

// A fixed-capacity FIFO of frames to send; the caller drains it after each call.
template <int Capacity>
class FrameOutbox {
 public:
  static constexpr int capacity = Capacity;
  bool push(const can::Frame& f) noexcept {
    if (size_ >= Capacity) return false;
    buf_[(head_ + size_) % Capacity] = f;
    ++size_;
    return true;
  }
  bool pop(can::Frame& f) noexcept {
    if (size_ == 0) return false;
    f = buf_[head_];
    head_ = (head_ + 1) % Capacity;
    --size_;
    return true;
  }
  int size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  void clear() noexcept { head_ = size_ = 0; }

 private:
  can::Frame buf_[Capacity]{};
  int head_ = 0, size_ = 0;
};

namespace node_detail {
struct FixedClock {
  std::uint64_t t;
  std::uint64_t now_us() const noexcept { return t; }
};

constexpr bool fits(const Range& r, const can::SignalSpec& s) noexcept { return r.lo >= s.min && r.hi <= s.max; }
// The bus carries states, goals and actions in model units within the DBC's declared ranges:
// a robot whose box leaves them could not be told its state or its action.
constexpr bool robot_fits_protocol(const RobotData& r) noexcept {
  namespace L = can::layout;
  return fits(r.y, L::apex_state::y) && fits(r.xd, L::apex_state::xd) && fits(r.y, L::goal_command::y_goal) &&
         fits(r.xd, L::goal_command::xd_goal) && fits(r.alpha, L::planned_action::alpha) &&
         fits(r.dL, L::planned_action::delta_l);
}
template <class MModel>
constexpr bool robot_may_fit_protocol() noexcept {
  if constexpr (planner_detail::ConstantRobot<MModel>::value)
    return robot_fits_protocol(MModel::robot);
  else
    return true;
}
}  // namespace node_detail

// Goal = GoalMode::box: the planner plans to the goal box of NodeConfig::planner's
// goal_tolerance_y, _xd when the exact goal is declared infeasible (FootstepPlanner).
template <typename Scalar, int N, class PModel = models::ReturnMapModel,
          class MModel = models::FailureMarginModel, GoalMode Goal = GoalMode::exact>
class PlannerNode {
  static_assert(N >= 1 && N <= 15, "GoalCommand.Horizon (4 bits, 0 = the node's) must be able to name N");
  static_assert(node_detail::robot_may_fit_protocol<MModel>(),
                "the models' robot box does not fit the CAN signals' ranges (firmware/can/fmp_hopper.dbc)");

 public:
  using Planner = FootstepPlanner<Scalar, N, PModel, MModel, Goal>;
  using PlanType = Plan<Scalar, N>;
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  using Box = HopperBox<Scalar, MModel>;
  using Outbox = FrameOutbox<8>;
  static constexpr int horizon = N;
  // The bounded max-margin search (see the header comment).
  static constexpr int kGridAlpha = 13, kGridDl = 9, kRefine = 5;

  // The last decision, for diagnostics and tests.
  struct Decision {
    std::uint16_t apex_seq = 0;
    Vec2 state = Vec2::Zero();
    Vec2 action = Vec2::Zero();
    Scalar margin = Scalar(0);  // M(state, action)
    can::ActionSource source = can::ActionSource::hold;
    FallbackReason reason = FallbackReason::none;
    Status status = Status::bad_input;
    bool planner_ran = false, warm = false;
  };

  Status setup(const NodeConfig<Scalar>& cfg) {
    const Status s = validate(cfg);
    if (s != Status::solved) return s;
    if (!node_detail::robot_fits_protocol(MModel::robot)) return Status::bad_settings;  // run-time robot data
    cfg_ = cfg;
    PlannerSettings<Scalar> ps = cfg.planner;
    ps.sqp.time_budget_us = cfg.solve_budget_us;
    const Status ss = planner_.setup(ps);
    if (ss != Status::solved) return ss;
    eps_ = cfg.fallback_epsilon < Scalar(-0.5) ? cfg.planner.epsilon : cfg.fallback_epsilon;
    const can::E2EConfig apex_e2e{cfg.max_delta_counter, cfg.state_timeout_us, cfg.state_max_age_us};
    rx_apex_ = can::RxChannel<can::ApexState>{apex_e2e};
    rx_goal_ = can::RxChannel<can::GoalCommand>{can::E2EConfig{cfg.max_delta_counter, cfg.goal_timeout_us, 0}};
    rx_plant_hb_ = can::RxChannel<can::PlantHeartbeat>{can::E2EConfig{cfg.max_delta_counter, 0, 0}};
    counters_ = NodeCounters{};
    outbox_.clear();
    has_goal_ = goal_changed_ = has_plan_ = has_last_ = false;
    goal_rx_us_ = 0;
    predicted_ = 0;
    expected_apex_us_ = apex_period_us_ = 0;
    last_apex_real_ = false;
    last_plan_ok_ = false;
    ready_ = true;
    return Status::solved;
  }

  // One received frame. rx_time_us: its reception time; the clock gives "now".
  template <class Clock>
  void on_frame(const can::Frame& f, std::uint64_t rx_time_us, const Clock& clock) {
    if (!ready_) return;
    // The clock is read on every call, an ignored frame's included: a step is then placed at
    // the first call after it, and the time after the step counts as elapsed.
    const std::uint64_t now = clock.now_us();
    if (!started_) start(now);
    observe_clock(now);
    if (f.extended || f.remote) {
      ++counters_.foreign;
      return;
    }
    switch (f.id) {
      case can::kApexStateId: {
        const can::RxResult r = rx_apex_.on_frame(f, rx_time_us, now);
        count(counters_.apex, r);
        if (r.decode != can::DecodeStatus::ok) return;
        const can::ApexState& m = rx_apex_.last_decoded();
        if (r.e2e == can::E2EStatus::stale) {
          if (m.mode == can::ApexMode::stopped) { ++counters_.stopped; return; }
          on_apex(m, rx_time_us, clock, FallbackReason::stale_state);
          return;
        }
        if (!r.usable()) return;
        if (m.mode == can::ApexMode::stopped) {
          ++counters_.stopped;
          return;
        }
        on_apex(m, rx_time_us, clock, FallbackReason::none);
        return;
      }
      case can::kGoalCommandId: {
        const can::RxResult r = rx_goal_.on_frame(f, rx_time_us, now);
        count(counters_.goal, r);
        if (!r.usable()) return;
        const can::GoalCommand& g = rx_goal_.latest();
        // Horizon 0 asks for the node's own; any other value must be the horizon this node
        // plans with. A goal due at another step count is refused, not planned as if it fitted.
        if (g.horizon != 0 && g.horizon != N) {
          ++counters_.goal_horizon_refused;
          return;
        }
        const Vec2 goal(Scalar(g.y_goal), Scalar(g.xd_goal));
        if (!has_goal_ || g.goal_id != goal_id_ || (goal - goal_).cwiseAbs().maxCoeff() > Scalar(1e-6))
          goal_changed_ = true;
        goal_ = goal;
        goal_id_ = g.goal_id;
        has_goal_ = true;
        goal_rx_us_ = rx_time_us;  // only an adopted goal refreshes the goal timeout
        return;
      }
      case can::kPlantHeartbeatId:
        count(counters_.plant_heartbeat, rx_plant_hb_.on_frame(f, rx_time_us, now));
        return;
      case can::kPlannedActionId:
      case can::kPlannerStatusId:
      case can::kPlannerHeartbeatId: ++counters_.unexpected; return;
      default: ++counters_.foreign; return;
    }
  }
  void on_frame(const can::Frame& f, std::uint64_t rx_time_us, std::uint64_t now_us) {
    on_frame(f, rx_time_us, node_detail::FixedClock{now_us});
  }

  // Periodic work: heartbeats and the missing-state answer. Call at least every few ms.
  template <class Clock>
  void tick(const Clock& clock) {
    if (!ready_) return;
    const std::uint64_t now = clock.now_us();
    if (!started_) start(now);
    observe_clock(now);
    if (cfg_.missing_state_timeout_us > 0 && has_last_ && apex_period_us_ > 0 && predicted_ < cfg_.max_predicted &&
        now >= expected_apex_us_ + apex_period_us_ + cfg_.missing_state_timeout_us) {
      // Predict the apex that did not arrive from the last state and action.
      typename Mlp<Scalar, PModel>::Input in;
      typename Mlp<Scalar, PModel>::Output p;
      in << last_state_(0), last_state_(1), last_action_(0), last_action_(1);
      Vec2 s(std::numeric_limits<Scalar>::quiet_NaN(), Scalar(0));
      if (P_.evaluate(in, p) == Status::solved) s = Vec2(p(1), p(2));
      ++predicted_;
      expected_apex_us_ += apex_period_us_;
      last_apex_real_ = false;
      const std::uint16_t seq = static_cast<std::uint16_t>(last_seq_ + 1u);
      answer_fallback(seq, s, FallbackReason::missing_state, Status::bad_input, false);
    }
    if (cfg_.heartbeat_period_us > 0 && now - last_heartbeat_us_ >= cfg_.heartbeat_period_us) {
      last_heartbeat_us_ = now;
      can::PlannerHeartbeat hb;
      hb.state = state_;
      hb.uptime_ms = static_cast<std::uint32_t>((now - start_us_) / 1000u);
      const std::uint32_t e = counters_.rx_errors();
      hb.rx_errors = static_cast<std::uint16_t>(e > 65535u ? 65535u : e);
      send(tx_hb_.make(hb));
      ++counters_.heartbeats;
    }
  }

  void tick(std::uint64_t now_us) { tick(node_detail::FixedClock{now_us}); }

  Outbox& outbox() noexcept { return outbox_; }
  const NodeCounters& counters() const noexcept { return counters_; }
  const Decision& last_decision() const noexcept { return decision_; }
  const PlanType& last_plan() const noexcept { return plan_; }
  can::NodeState state() const noexcept { return state_; }
  Scalar fallback_epsilon() const noexcept { return eps_; }
  const NodeConfig<Scalar>& config() const noexcept { return cfg_; }

  // Learned margin M(s, a) (NaN if the model cannot be evaluated).
  Scalar margin(const Vec2& s, const Vec2& a) const {
    typename Mlp<Scalar, MModel>::Input in;
    typename Mlp<Scalar, MModel>::Output m;
    in << s(0), s(1), a(0), a(1);
    if (M_.evaluate(in, m) != Status::solved) return std::numeric_limits<Scalar>::quiet_NaN();
    return m(0);
  }

  // Whether the learned return map keeps the next apex inside the state box (false if it
  // cannot be evaluated). The spec does not count leaving the box as a failure of the step,
  // but outside it the models know nothing, so a fallback must not steer there.
  bool next_state_in_box(const Vec2& s, const Vec2& a) const {
    typename Mlp<Scalar, PModel>::Input in;
    typename Mlp<Scalar, PModel>::Output p;
    in << s(0), s(1), a(0), a(1);
    return P_.evaluate(in, p) == Status::solved && Box::contains_state(p(1), p(2));
  }

  // The action of greatest learned margin for state s whose predicted next apex stays in the
  // state box (bounded grid search + two refinements); if no grid action keeps it in the box,
  // the action of greatest margin.
  Vec2 max_margin_action(const Vec2& s, Scalar* best_margin = nullptr) const {
    return max_margin_action_grid<Scalar, Box, kGridAlpha, kGridDl, kRefine>(
        [this](const Vec2& st, const Vec2& a) { return margin(st, a); },
        [this](const Vec2& st, const Vec2& a) { return next_state_in_box(st, a); }, s, best_margin);
  }

 private:
  static Scalar clamp(Scalar v, Scalar lo, Scalar hi) { return v < lo ? lo : (v > hi ? hi : v); }

  // The goal in use is older than goal_timeout_us. Measured from the last GoalCommand the node
  // adopted: a refused or unused one must not keep an old goal alive.
  bool goal_expired(std::uint64_t now) const {
    return cfg_.goal_timeout_us > 0 && now > goal_rx_us_ && now - goal_rx_us_ > cfg_.goal_timeout_us;
  }

  void start(std::uint64_t now) {
    started_ = true;
    start_us_ = now;
    last_now_us_ = now;
    last_heartbeat_us_ = now - (cfg_.heartbeat_period_us > 0 ? cfg_.heartbeat_period_us : 0);
  }

  // Detects a clock step and re-bases every stored time by it (unsigned arithmetic wraps, so
  // adding the difference shifts forward and backward alike).
  void observe_clock(std::uint64_t now) {
    const bool backward = now < last_now_us_;
    const bool forward = cfg_.clock_step_us > 0 && now - last_now_us_ > cfg_.clock_step_us;
    if (backward || forward) {
      const std::uint64_t jump = now - last_now_us_;
      expected_apex_us_ += jump;
      goal_rx_us_ += jump;
      last_heartbeat_us_ += jump;
      last_apex_real_ = false;  // the interval to the next apex spans the step: not a period
      rx_apex_.restart_sequence();
      rx_goal_.restart_sequence();
      rx_plant_hb_.restart_sequence();
      ++counters_.clock_steps;
    }
    last_now_us_ = now;
  }

  // The node's per-message counters from one receive verdict.
  static void count(RxCounters& c, const can::RxResult& r) {
    if (r.decode != can::DecodeStatus::ok) {
      ++c.decode[static_cast<unsigned>(r.decode)];
      return;
    }
    ++c.e2e[static_cast<unsigned>(r.e2e)];
    if (r.usable()) ++c.accepted;
  }

  void send(const can::Frame& f) {
    if (!outbox_.push(f)) ++counters_.outbox_overflow;
  }

  template <class Clock>
  void on_apex(const can::ApexState& m, std::uint64_t rx_time_us, const Clock& clock, FallbackReason forced) {
    const std::uint64_t now = clock.now_us();
    const Vec2 s(Scalar(m.y), Scalar(m.xd));
    const bool reset = m.mode == can::ApexMode::reset_after_fall;
    if (reset) has_plan_ = false;  // the last plan assumed a hop that did not happen
    // The apex period, measured between two consecutive received ApexStates.
    if (has_last_ && last_apex_real_ && m.apex_seq == static_cast<std::uint16_t>(last_seq_ + 1u) &&
        rx_time_us > expected_apex_us_)
      apex_period_us_ = rx_time_us - expected_apex_us_;
    expected_apex_us_ = rx_time_us;
    last_apex_real_ = true;
    predicted_ = 0;
    FallbackReason reason = forced;
    if (reason == FallbackReason::none) {
      if (!has_goal_ || goal_expired(now))
        reason = FallbackReason::missing_goal;
      else if (!s.allFinite() || !Box::contains_state(s(0), s(1)))
        reason = FallbackReason::bad_state;
      else if (cfg_.solve_budget_us == 0)
        reason = FallbackReason::deadline;
      else if (cfg_.action_deadline_us > 0) {
        const std::uint64_t due = rx_time_us + cfg_.action_deadline_us;
        if (now + cfg_.solve_budget_us + cfg_.fallback_reserve_us > due) reason = FallbackReason::deadline;
      }
    }
    if (reason != FallbackReason::none) {
      const Status st = reason == FallbackReason::deadline ? Status::time_limit : Status::bad_input;
      answer_fallback(m.apex_seq, s, reason, st, false);
      return;
    }
    // Plan: warm when the previous apex was answered by a plan for this same goal.
    const bool warm = last_plan_ok_ && has_last_ && !goal_changed_ && !reset &&
                      m.apex_seq == static_cast<std::uint16_t>(last_seq_ + 1u);
    goal_changed_ = false;
    const Status st = warm ? planner_.replan(s, goal_, scratch_, clock) : planner_.plan(s, goal_, scratch_, clock);
    ++(warm ? counters_.warm_starts : counters_.cold_starts);
    ++counters_.planner_status[static_cast<unsigned>(st) < 9 ? static_cast<unsigned>(st) : 8];
    if (scratch_.solve_us > counters_.solve_us_max) counters_.solve_us_max = scratch_.solve_us;
    const bool anytime = st == Status::time_limit && scratch_.first_action_safe &&
                         next_state_in_box(s, scratch_.actions.col(0));
    if (st != Status::solved && !anytime) {
      answer_fallback(m.apex_seq, s, FallbackReason::planner_failed, st, true, &scratch_);
      return;
    }
    if (anytime) {
      // The rest of a plan cut short is no plan: not kept for previous_plan, no warm start.
      Decision d;
      d.apex_seq = m.apex_seq;
      d.state = s;
      d.action = scratch_.actions.col(0);
      d.margin = scratch_.margins(0);
      d.source = can::ActionSource::plan;
      d.status = st;
      d.planner_ran = true;
      d.warm = warm;
      ++counters_.plans;
      ++counters_.anytime;
      last_plan_ok_ = false;
      emit(d, scratch_.margins(0), scratch_.iterations, scratch_.solve_us);
      return;
    }
    plan_ = scratch_;
    has_plan_ = true;
    plan_seq_ = m.apex_seq;
    const Vec2 a = plan_.actions.col(0);
    Decision d;
    d.apex_seq = m.apex_seq;
    d.state = s;
    d.action = a;
    d.margin = plan_.margins(0);
    d.source = can::ActionSource::plan;
    d.reason = FallbackReason::none;
    d.status = st;
    d.planner_ran = true;
    d.warm = warm;
    ++counters_.plans;
    if (plan_.goal_relaxed) ++counters_.goal_box;
    last_plan_ok_ = true;
    emit(d, plan_.min_margin, plan_.iterations, plan_.solve_us);
  }

  void answer_fallback(std::uint16_t seq, const Vec2& s, FallbackReason reason, Status st, bool ran,
                       const PlanType* attempt = nullptr) {
    Decision d;
    d.apex_seq = seq;
    d.state = s;
    d.reason = reason;
    d.status = st;
    d.planner_ran = ran;
    bool chosen = false;
    if (s.allFinite()) {
      // 1. The next action of the last valid plan, if still valid at the measured state and
      //    its next apex stays in the box.
      if (has_plan_) {
        const std::uint16_t k = static_cast<std::uint16_t>(seq - plan_seq_);
        if (k >= 1 && k < N) {
          const Vec2 a = plan_.actions.col(k);
          const Scalar mg = margin(s, a);
          if (std::isfinite(mg) && mg >= eps_ && next_state_in_box(s, a)) {
            d.action = a;
            d.margin = mg;
            d.source = can::ActionSource::previous_plan;
            chosen = true;
          }
        }
      }
      // 2. The action of greatest learned margin at the (box-clamped) state.
      if (!chosen) {
        const Vec2 sc(clamp(s(0), Box::y_min(), Box::y_max()), clamp(s(1), Box::xd_min(), Box::xd_max()));
        Scalar mg = Scalar(0);
        d.action = max_margin_action(sc, &mg);
        d.margin = margin(s, d.action);
        if (!std::isfinite(d.margin)) d.margin = mg;
        d.source = can::ActionSource::max_margin;
        chosen = true;
      }
    } else {
      // 3. Nothing to evaluate the margin at: repeat the last action sent.
      d.action = has_last_ ? last_action_ : Vec2(Scalar(0), Scalar(0.034));
      d.margin = Scalar(0);
      d.source = can::ActionSource::hold;
    }
    ++counters_.fallback_source[static_cast<unsigned>(d.source)];
    ++counters_.fallback_reason[static_cast<unsigned>(reason)];
    last_plan_ok_ = false;
    const int iters = attempt ? attempt->iterations : 0;
    const std::uint64_t us = attempt ? attempt->solve_us : 0;
    emit(d, d.margin, iters, us);
  }

  void emit(const Decision& d, Scalar min_margin, int iterations, std::uint64_t solve_us) {
    const bool fb = d.source != can::ActionSource::plan;
    can::PlannedAction pa;
    pa.fallback = fb;
    pa.source = d.source;
    pa.apex_seq = d.apex_seq;
    pa.alpha = double(d.action(0));
    pa.delta_l = double(d.action(1));
    send(tx_action_.make(pa));
    can::PlannerStatus ps;
    ps.status = d.status;
    ps.apex_seq_lo = static_cast<std::uint8_t>(d.apex_seq & 0xFFu);
    ps.iterations = static_cast<std::uint8_t>(iterations < 0 ? 0 : (iterations > 255 ? 255 : iterations));
    ps.solve_time_us = static_cast<std::uint16_t>(solve_us > 65535u ? 65535u : solve_us);
    ps.min_margin = std::isfinite(double(min_margin)) ? double(min_margin) : -1.6;
    ps.fallback = fb;
    send(tx_status_.make(ps));
    ++counters_.answered;
    decision_ = d;
    has_last_ = true;
    last_seq_ = d.apex_seq;
    last_state_ = d.state;
    last_action_ = d.action;
    state_ = fb ? can::NodeState::degraded : can::NodeState::operational;
  }

  NodeConfig<Scalar> cfg_{};
  Planner planner_{};
  Mlp<Scalar, PModel> P_{};
  Mlp<Scalar, MModel> M_{};
  PlanType plan_{}, scratch_{};
  Outbox outbox_{};
  NodeCounters counters_{};
  Decision decision_{};
  can::RxChannel<can::ApexState> rx_apex_{};
  can::RxChannel<can::GoalCommand> rx_goal_{};
  std::uint64_t goal_rx_us_ = 0;  // reception time of the goal in use
  can::RxChannel<can::PlantHeartbeat> rx_plant_hb_{};
  can::TxChannel<can::PlannedAction> tx_action_{};
  can::TxChannel<can::PlannerStatus> tx_status_{};
  can::TxChannel<can::PlannerHeartbeat> tx_hb_{};
  can::NodeState state_ = can::NodeState::booting;
  Scalar eps_ = PlannerSettings<Scalar>{}.epsilon;  // setup() sets it
  Vec2 goal_ = Vec2::Zero(), last_state_ = Vec2::Zero(), last_action_ = Vec2::Zero();
  std::uint64_t start_us_ = 0, last_heartbeat_us_ = 0, last_now_us_ = 0;
  std::uint64_t expected_apex_us_ = 0;  // reception (or, when predicted, expected) time of the last apex
  std::uint64_t apex_period_us_ = 0;    // 0: not measured yet
  std::uint16_t goal_id_ = 0, plan_seq_ = 0, last_seq_ = 0;
  std::uint8_t predicted_ = 0;
  bool ready_ = false, started_ = false, has_goal_ = false, goal_changed_ = false, has_plan_ = false,
       has_last_ = false, last_plan_ok_ = false, last_apex_real_ = false;
};

}  // namespace fmp
