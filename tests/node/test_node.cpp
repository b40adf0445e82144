// The planner node: frames in, the outbox checked frame by frame. Time is a manual clock, so
// nothing here depends on how fast the machine is (a zero solve budget is a configuration,
// not a race).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "fmp/node.hpp"
#include "fmp/planner_instances.hpp"
#include "sim/aslip.hpp"

using namespace fmp;
using namespace fmp::can;

namespace {

struct ManualClock {
  std::uint64_t t = 1000000;
  std::uint64_t now_us() const noexcept { return t; }
};

template <typename Scalar>
NodeConfig<Scalar> base_config() {
  NodeConfig<Scalar> c;
  c.heartbeat_period_us = 0;  // tests that want heartbeats switch them on
  c.solve_budget_us = 1000000;
  return c;
}

template <typename Scalar, int N = 3, GoalMode Goal = GoalMode::exact>
struct Rig {
  using Node = PlannerNode<Scalar, N, models::ReturnMapModel, models::FailureMarginModel, Goal>;
  std::unique_ptr<Node> node = std::make_unique<Node>();
  ManualClock clock;
  TxChannel<ApexState> tx_apex;
  TxChannel<GoalCommand> tx_goal;
  std::vector<Frame> out;

  explicit Rig(const NodeConfig<Scalar>& cfg = base_config<Scalar>()) {
    REQUIRE(node->setup(cfg) == Status::solved);
  }
  void feed(const Frame& f, std::uint64_t age_us = 0) {
    node->on_frame(f, clock.t - age_us, clock);
    drain();
  }
  void drain() {
    Frame f;
    while (node->outbox().pop(f)) out.push_back(f);
  }
  void goal(double y, double xd, std::uint16_t id = 1, std::uint8_t horizon = 0) {
    GoalCommand g;
    g.horizon = horizon;
    g.goal_id = id;
    g.y_goal = y;
    g.xd_goal = xd;
    feed(tx_goal.make(g));
  }
  Frame apex_frame(std::uint16_t seq, double y, double xd, ApexMode mode = ApexMode::running) {
    ApexState s;
    s.apex_seq = seq;
    s.y = y;
    s.xd = xd;
    s.mode = mode;
    return tx_apex.make(s);
  }
  void apex(std::uint16_t seq, double y, double xd, std::uint64_t age_us = 0) {
    feed(apex_frame(seq, y, xd), age_us);
  }
  // The answer (action + status) queued since `from`; REQUIREs exactly one of each.
  std::pair<PlannedAction, PlannerStatus> answer(std::size_t from = 0) const {
    PlannedAction a;
    PlannerStatus s;
    int na = 0, ns = 0;
    for (std::size_t i = from; i < out.size(); ++i) {
      if (out[i].id == kPlannedActionId) { REQUIRE(decode(out[i], a) == DecodeStatus::ok); ++na; }
      if (out[i].id == kPlannerStatusId) { REQUIRE(decode(out[i], s) == DecodeStatus::ok); ++ns; }
    }
    REQUIRE(na == 1);
    REQUIRE(ns == 1);
    return {a, s};
  }
};

// The true simulator's verdict on a (quantised) state-action pair.
sim::StepStatus simulate(double y, double xd, double alpha, double dL) {
  return sim::step(sim::Params{}, y, xd, alpha, dL).status;
}

}  // namespace

TEMPLATE_TEST_CASE("node: a normal apex gets a plan-sourced action, then warm-started replans", "[node]",
                   double, float) {
  Rig<TestType> r;
  r.goal(1.05, 0.3);
  REQUIRE(r.out.empty());  // a goal is not answered
  r.apex(7, 1.05, 0.2);
  auto [a, s] = r.answer();
  CHECK(a.apex_seq == 7);
  CHECK_FALSE(a.fallback);
  CHECK(a.source == ActionSource::plan);
  CHECK(s.status == Status::solved);
  CHECK_FALSE(s.fallback);
  CHECK(s.apex_seq_lo == 7);
  CHECK(s.min_margin >= double(r.node->config().planner.epsilon) - 2e-3);
  CHECK(r.out[0].id == kPlannedActionId);  // action first, status right after
  // Independent check: the true simulator accepts the first action at the sent state.
  CHECK(simulate(1.05, 0.2, a.alpha, a.delta_l) == sim::StepStatus::valid);
  CHECK(r.node->counters().cold_starts == 1);

  // Next apex where the plan said it would be: warm start.
  const auto& plan = r.node->last_plan();
  const std::size_t mark = r.out.size();
  r.clock.t += 300000;
  r.apex(8, double(plan.states(0, 1)), double(plan.states(1, 1)));
  auto [a2, s2] = r.answer(mark);
  CHECK(a2.apex_seq == 8);
  CHECK(a2.source == ActionSource::plan);
  CHECK(s2.status == Status::solved);
  CHECK(r.node->counters().warm_starts == 1);
  CHECK(r.node->counters().plans == 2);
  CHECK(r.node->counters().fallbacks() == 0);

  // A new goal forces a cold start.
  r.goal(1.1, 0.0, 2);
  r.clock.t += 300000;
  r.apex(9, double(r.node->last_plan().states(0, 1)), double(r.node->last_plan().states(1, 1)));
  CHECK(r.node->counters().cold_starts == 2);
}

TEMPLATE_TEST_CASE("node: a goal is adopted with Horizon 0 or the node's N and refused with any other", "[node]",
                   double, float) {
  Rig<TestType, 3> r;
  r.goal(1.05, 0.3, 1, 4);  // due in 4 steps: this node plans 3
  CHECK(r.node->counters().goal_horizon_refused == 1);
  r.apex(1, 1.05, 0.0);
  CHECK(r.answer().first.fallback);
  CHECK(r.node->last_decision().reason == FallbackReason::missing_goal);
  r.goal(1.05, 0.3, 1, 3);
  std::size_t from = r.out.size();
  r.apex(2, 1.05, 0.0);
  CHECK_FALSE(r.answer(from).first.fallback);
  CHECK(r.node->last_decision().source == ActionSource::plan);
  // A later refused goal leaves the adopted one in place.
  r.goal(1.1, 0.0, 2, 15);
  CHECK(r.node->counters().goal_horizon_refused == 2);
  from = r.out.size();
  r.apex(3, 1.05, 0.3);
  CHECK_FALSE(r.answer(from).first.fallback);
  CHECK(r.node->last_decision().warm);  // same goal as before: a warm replan
  r.goal(1.05, 0.3, 1, 0);
  CHECK(r.node->counters().goal_horizon_refused == 2);
}

TEMPLATE_TEST_CASE("node: only an adopted goal refreshes the goal timeout", "[node]", double, float) {
  // Found by fuzz_node (tests/fuzz): a refused GoalCommand restarted the timeout of the goal
  // in use, so an expired goal still gave a fresh plan.
  auto cfg = base_config<TestType>();
  cfg.goal_timeout_us = 20000;
  Rig<TestType> r(cfg);
  r.goal(1.08, 0.6, 1, 0);  // adopted at t0
  r.clock.t += 5000;
  r.apex(1, 1.05, 0.3);
  CHECK_FALSE(r.answer().first.fallback);
  r.clock.t += 10000;
  r.goal(1.1, 0.0, 2, 15);  // refused: a horizon this node does not plan with
  CHECK(r.node->counters().goal_horizon_refused == 1);
  r.clock.t += 10000;  // 25 ms after the adopted goal
  std::size_t from = r.out.size();
  r.apex(2, 1.05, 0.3);
  CHECK(r.answer(from).first.fallback);
  CHECK(r.node->last_decision().reason == FallbackReason::missing_goal);
  // A goal that is adopted again is fresh again.
  r.goal(1.08, 0.6, 1, 0);
  r.clock.t += 5000;
  from = r.out.size();
  r.apex(3, 1.05, 0.3);
  CHECK_FALSE(r.answer(from).first.fallback);
}

TEMPLATE_TEST_CASE("node: no goal yet gives a flagged max-margin fallback", "[node]", double, float) {
  Rig<TestType> r;
  r.apex(1, 1.05, 0.0);
  auto [a, s] = r.answer();
  CHECK(a.fallback);
  CHECK(a.source == ActionSource::max_margin);
  CHECK(s.fallback);
  CHECK(s.status == Status::bad_input);
  CHECK(r.node->last_decision().reason == FallbackReason::missing_goal);
  CHECK(r.node->counters().fallback_reason[static_cast<int>(FallbackReason::missing_goal)] == 1);
  // The max-margin action at a comfortable state is one the true simulator accepts.
  CHECK(simulate(1.05, 0.0, a.alpha, a.delta_l) == sim::StepStatus::valid);
}

TEMPLATE_TEST_CASE("node: a stale state gives a flagged fallback; the previous plan's next action "
                   "when it is still valid", "[node]", double, float) {
  NodeConfig<TestType> cfg = base_config<TestType>();
  cfg.state_max_age_us = 50000;
  cfg.fallback_epsilon = cfg.planner.epsilon - TestType(0.02);  // quantisation slack
  Rig<TestType> r(cfg);
  r.goal(1.05, 0.3);
  r.apex(1, 1.05, 0.2);
  REQUIRE(r.answer().first.source == ActionSource::plan);
  const auto plan = r.node->last_plan();
  const double y1 = double(plan.states(0, 1)), xd1 = double(plan.states(1, 1));

  // Seq 2 at the planned state, but 80 ms old when it reaches the node.
  std::size_t mark = r.out.size();
  r.clock.t += 300000;
  r.apex(2, y1, xd1, 80000);
  auto [a, s] = r.answer(mark);
  CHECK(a.apex_seq == 2);
  CHECK(a.fallback);
  CHECK(s.fallback);
  CHECK(a.source == ActionSource::previous_plan);
  CHECK(a.alpha == Approx(double(plan.actions(0, 1))).margin(1e-4));
  CHECK(a.delta_l == Approx(double(plan.actions(1, 1))).margin(1e-4));
  CHECK(r.node->last_decision().reason == FallbackReason::stale_state);
  CHECK(r.node->last_decision().margin >= r.node->fallback_epsilon());
  CHECK(r.node->counters().apex.e2e[static_cast<int>(E2EStatus::stale)] == 1);

  // Seq 3, stale again, far from where the plan was going (y = 0.86: nothing is valid there):
  // the previous plan's action is not valid at that state, so the max-margin search answers.
  mark = r.out.size();
  r.clock.t += 300000;
  r.apex(3, 0.86, 0.0, 80000);
  auto [a3, s3] = r.answer(mark);
  CHECK(a3.fallback);
  CHECK(a3.source == ActionSource::max_margin);
}

TEMPLATE_TEST_CASE("node: an infeasible task (y = 0.82) gives a flagged fallback", "[node]", double, float) {
  Rig<TestType> r;
  r.goal(1.05, 0.0);
  // Spec §5: no valid action exists below y = 0.8944; the true simulator agrees at the grid.
  for (double al = -0.6; al <= 0.6; al += 0.05)
    REQUIRE(simulate(0.82, 0.1, al, 0.05) != sim::StepStatus::valid);
  r.apex(1, 0.82, 0.1);
  auto [a, s] = r.answer();
  CHECK(a.fallback);
  CHECK(s.fallback);
  CHECK(s.status != Status::solved);
  CHECK(r.node->last_decision().planner_ran);
  CHECK(r.node->last_decision().reason == FallbackReason::planner_failed);
  CHECK(a.source == ActionSource::max_margin);
  // An out-of-box state is not handed to the planner at all.
  const std::size_t mark = r.out.size();
  r.apex(2, 0.7, 0.0);
  auto [a2, s2] = r.answer(mark);
  CHECK(a2.fallback);
  CHECK(s2.status == Status::bad_input);
  CHECK(r.node->last_decision().reason == FallbackReason::bad_state);
}

TEMPLATE_TEST_CASE("node: a zero solve budget or a deadline too close gives a flagged fallback", "[node]",
                   double, float) {
  {
    NodeConfig<TestType> cfg = base_config<TestType>();
    cfg.solve_budget_us = 0;
    Rig<TestType> r(cfg);
    r.goal(1.05, 0.3);
    r.apex(1, 1.05, 0.2);
    auto [a, s] = r.answer();
    CHECK(a.fallback);
    CHECK(s.status == Status::time_limit);
    CHECK_FALSE(r.node->last_decision().planner_ran);
    CHECK(r.node->last_decision().reason == FallbackReason::deadline);
    CHECK(simulate(1.05, 0.2, a.alpha, a.delta_l) == sim::StepStatus::valid);
  }
  {
    NodeConfig<TestType> cfg = base_config<TestType>();
    cfg.solve_budget_us = 20000;
    cfg.action_deadline_us = 30000;
    cfg.fallback_reserve_us = 2000;
    Rig<TestType> r(cfg);
    r.goal(1.05, 0.3);
    r.apex(1, 1.05, 0.2, 15000);  // received 15 ms ago: 15 ms left < 20 + 2 ms
    auto [a, s] = r.answer();
    CHECK(a.fallback);
    CHECK(s.status == Status::time_limit);
    const std::size_t mark = r.out.size();
    r.clock.t += 300000;
    r.apex(2, 1.05, 0.2, 1000);  // 29 ms left: solve
    auto [a2, s2] = r.answer(mark);
    CHECK_FALSE(a2.fallback);
    CHECK(s2.status == Status::solved);
  }
}

TEMPLATE_TEST_CASE("node: a missing apex is answered from the predicted state, on the apex grid", "[node]",
                   double, float) {
  NodeConfig<TestType> cfg = base_config<TestType>();
  cfg.missing_state_timeout_us = 20000;  // slack after the expected arrival
  cfg.max_predicted = 2;
  Rig<TestType> r(cfg);
  r.goal(1.05, 0.3);
  auto tick_at = [&](std::uint64_t t) {
    r.clock.t = t;
    r.node->tick(r.clock);
    r.drain();
  };
  const std::uint64_t t0 = r.clock.t;
  r.apex(10, 1.05, 0.2);
  tick_at(t0 + 500000);
  CHECK(r.out.size() == 2);  // one apex: no period measured yet, nothing is predicted
  r.clock.t = t0 + 600000;  // apex 11, 600 ms after apex 10: the period
  r.apex(11, 1.05, 0.2);
  const std::uint64_t t1 = r.clock.t;
  REQUIRE(r.out.size() == 4);
  // The next apex is due at t1 + 600 ms: not missing before t1 + 620 ms, even though the
  // last answer is long past (the old rule, "timeout after the last answer", fired here).
  tick_at(t1 + 30000);
  tick_at(t1 + 600000);
  tick_at(t1 + 619999);
  CHECK(r.out.size() == 4);
  tick_at(t1 + 620000);
  auto [a, s] = r.answer(4);
  CHECK(a.apex_seq == 12);
  CHECK(a.fallback);
  CHECK(s.fallback);
  CHECK(r.node->last_decision().reason == FallbackReason::missing_state);
  // The next prediction stays on the grid: apex 13 expected at t1 + 1200 ms.
  tick_at(t1 + 1000000);
  tick_at(t1 + 1219999);
  CHECK(r.out.size() == 6);
  tick_at(t1 + 1220000);
  REQUIRE(r.out.size() == 8);
  CHECK(r.answer(6).first.apex_seq == 13);
  tick_at(t1 + 1820000);  // max_predicted = 2: no third
  tick_at(t1 + 2500000);
  CHECK(r.out.size() == 8);
  CHECK(r.node->counters().fallback_reason[static_cast<int>(FallbackReason::missing_state)] == 2);
  // A real apex again: answered, and the prediction budget is back.
  r.clock.t = t1 + 2600000;
  r.apex(14, 1.05, 0.2);
  REQUIRE(r.out.size() == 10);
  CHECK(r.answer(8).first.apex_seq == 14);
}

TEMPLATE_TEST_CASE("node: a clock step is not elapsed time: no prediction, no expired goal", "[node]", double,
                   float) {
  NodeConfig<TestType> cfg = base_config<TestType>();
  cfg.missing_state_timeout_us = 20000;
  cfg.goal_timeout_us = 300000;
  Rig<TestType> r(cfg);
  auto tick_at = [&](std::uint64_t t) {
    r.clock.t = t;
    r.node->tick(r.clock);
    r.drain();
  };
  r.goal(1.05, 0.3);
  r.apex(1, 1.05, 0.2);
  r.clock.t += 100000;  // period 100 ms
  r.goal(1.05, 0.3);
  r.apex(2, 1.05, 0.2);
  REQUIRE(r.out.size() == 4);
  tick_at(r.clock.t + 50000);  // a reading between two apexes, as a lockstep plant's clock frame
  // Forward by 10 s (plus the 50 ms that really passed): without the step rule apex 3 would be
  // "missing" and the goal 10 s old.
  const std::uint64_t jumped = r.clock.t + 10050000;
  tick_at(jumped);
  CHECK(r.out.size() == 4);
  CHECK(r.node->counters().clock_steps == 1);
  r.apex(3, 1.05, 0.2);  // at the jumped time; its E2E sequence restarted: initial, usable
  REQUIRE(r.out.size() == 6);
  CHECK_FALSE(r.answer(4).first.fallback);
  CHECK(r.node->last_decision().reason == FallbackReason::none);
  // An interval across the step is not a period: apex 4 is expected 100 ms after apex 3, not
  // after the re-based time of the last reading.
  tick_at(jumped + 99999);  // with a 50 ms "period" apex 4 would be missing since + 70 ms
  CHECK(r.out.size() == 6);
  r.clock.t = jumped + 100000;
  r.goal(1.05, 0.3);
  r.apex(4, 1.05, 0.2);
  REQUIRE(r.out.size() == 8);
  CHECK_FALSE(r.answer(6).first.fallback);
  // Backward, below every time seen (a plant whose clock restarted): the timers follow.
  const std::uint64_t back = 500000;
  tick_at(back);
  CHECK(r.node->counters().clock_steps == 2);
  tick_at(back + 119999);
  CHECK(r.out.size() == 8);
  tick_at(back + 120000);  // apex 5 is missing on the re-based grid
  REQUIRE(r.out.size() == 10);
  CHECK(r.answer(8).first.apex_seq == 5);
  CHECK(r.node->last_decision().reason == FallbackReason::missing_state);
  // The goal timeout runs on across both steps: the goal was adopted at the last reading
  // before the backward step, so it is 250 ms old at back + 250 ms and expired (> 300 ms) at
  // back + 310 ms.
  r.clock.t = back + 250000;
  std::size_t from = r.out.size();
  r.apex(6, 1.05, 0.2);
  CHECK(r.node->last_decision().reason != FallbackReason::missing_goal);
  CHECK(r.out.size() == from + 2);
  r.clock.t = back + 310000;
  from = r.out.size();
  r.apex(7, 1.05, 0.2);
  CHECK(r.node->last_decision().reason == FallbackReason::missing_goal);
  CHECK(r.out.size() == from + 2);
  // Ordinary advances are not steps.
  CHECK(r.node->counters().clock_steps == 2);
}


// Found by fuzz_node: a remote frame right after a clock step was ignored before the clock was
// read, so the step was placed at the next call and the time between the two was lost.
TEMPLATE_TEST_CASE("node: an ignored frame still reads the clock, so time after a step counts", "[node]", double,
                   float) {
  NodeConfig<TestType> cfg = base_config<TestType>();
  cfg.goal_timeout_us = 20000;
  Rig<TestType> r(cfg);
  r.goal(1.05, 0.3);
  r.apex(1, 1.05, 0.2);
  REQUIRE(r.out.size() == 2);
  CHECK_FALSE(r.answer(0).first.fallback);
  r.clock.t += 2000000;  // a step: 2 s > clock_step_us
  Frame remote = encode(ApexState{}, 0);
  remote.remote = true;
  r.feed(remote);
  CHECK(r.node->counters().foreign == 1);
  CHECK(r.node->counters().clock_steps == 1);
  // 25 ms after the step the goal is older than its 20 ms timeout.
  r.clock.t += 25000;
  r.apex(2, 1.05, 0.2);
  REQUIRE(r.out.size() == 4);
  CHECK(r.answer(2).first.fallback);
  CHECK(r.node->last_decision().reason == FallbackReason::missing_goal);
  CHECK(r.node->counters().clock_steps == 1);
}
TEMPLATE_TEST_CASE("node: a solve cut short by the budget answers with its first action only when it is safe",
                   "[node][deadline]", double, float) {
  struct TickClock {  // every reading costs 7 us
    mutable std::uint64_t t = 1000000;
    std::uint64_t now_us() const noexcept { return t += 7; }
  };
  using Node = PlannerNode<TestType, 4>;
  auto node = std::make_unique<Node>();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> Y(0.8, 1.2), X(-1.0, 1.0), B(40, 400);
  int anytime = 0, cut_and_fallback = 0;
  for (int t = 0; t < 200; ++t) {
    NodeConfig<TestType> cfg = base_config<TestType>();
    cfg.solve_budget_us = static_cast<std::uint64_t>(B(rng));
    cfg.fallback_reserve_us = 0;
    REQUIRE(node->setup(cfg) == Status::solved);
    TickClock clock;
    TxChannel<ApexState> tx_apex;
    TxChannel<GoalCommand> tx_goal;
    GoalCommand g;
    g.goal_id = 1;
    g.y_goal = Y(rng);
    g.xd_goal = X(rng);
    node->on_frame(tx_goal.make(g), clock.t, clock);
    ApexState a;
    a.apex_seq = 1;
    a.y = Y(rng);
    a.xd = X(rng);
    node->on_frame(tx_apex.make(a), clock.t, clock);
    Frame f;
    PlannedAction pa;
    PlannerStatus ps;
    int frames = 0;
    while (node->outbox().pop(f)) {
      ++frames;
      if (f.id == kPlannedActionId) REQUIRE(decode(f, pa) == DecodeStatus::ok);
      if (f.id == kPlannerStatusId) REQUIRE(decode(f, ps) == DecodeStatus::ok);
    }
    REQUIRE(frames == 2);
    const auto& d = node->last_decision();
    INFO("task " << t << " budget " << cfg.solve_budget_us << " status " << to_string(ps.status));
    if (!pa.fallback) {
      CHECK((ps.status == Status::solved || ps.status == Status::time_limit));
      if (ps.status == Status::time_limit) {
        ++anytime;
        // Safe by an independent look: the node's own margin and return-map evaluations.
        CHECK(node->margin(d.state, d.action) >= cfg.planner.epsilon);
        CHECK(node->next_state_in_box(d.state, d.action));
        CHECK(HopperBox<TestType>::contains_action(d.action(0), d.action(1)));
      }
    } else if (ps.status == Status::time_limit) {
      ++cut_and_fallback;
      CHECK(d.reason == FallbackReason::planner_failed);
    }
  }
  CHECK(anytime > 0);          // both branches occur
  CHECK(cut_and_fallback > 0);
  CHECK(node->counters().anytime <= 1);  // per setup (counters reset): at most the last task's
}

TEST_CASE("node: a tick's missing-state answer is queued before its heartbeat", "[node]") {
  NodeConfig<double> cfg = base_config<double>();
  cfg.missing_state_timeout_us = 10000;
  cfg.heartbeat_period_us = 1;  // a heartbeat whenever the clock advanced
  Rig<double> r(cfg);
  r.goal(1.05, 0.3);
  r.apex(1, 1.05, 0.2);
  r.clock.t += 100000;
  r.apex(2, 1.05, 0.2);
  r.out.clear();
  r.clock.t += 110000;  // apex 3 is 10 ms overdue
  r.node->tick(r.clock);
  r.drain();
  REQUIRE(r.out.size() == 3);
  CHECK(r.out[0].id == kPlannedActionId);
  CHECK(r.out[1].id == kPlannerStatusId);
  CHECK(r.out[2].id == kPlannerHeartbeatId);
}

TEMPLATE_TEST_CASE("node: corrupted, repeated, out-of-sequence and foreign frames are counted and ignored",
                   "[node]", double, float) {
  Rig<TestType> r;
  r.goal(1.05, 0.3);
  const Frame good = r.apex_frame(1, 1.05, 0.2);
  // Every single-bit flip of the payload is rejected (CRC), nothing is answered.
  int flips = 0;
  for (int bit = 0; bit < 64; ++bit) {
    Frame bad = good;
    bad.data[bit / 8] = static_cast<std::uint8_t>(bad.data[bit / 8] ^ (1u << (bit % 8)));
    r.feed(bad);
    ++flips;
  }
  CHECK(r.out.empty());
  CHECK(r.node->counters().apex.decode[static_cast<int>(DecodeStatus::crc_mismatch)] == unsigned(flips));
  Frame shortf = good;
  shortf.dlc = 7;
  r.feed(shortf);
  CHECK(r.node->counters().apex.decode[static_cast<int>(DecodeStatus::wrong_length)] == 1);
  Frame ext = good;
  ext.extended = true;
  r.feed(ext);
  Frame junk;
  junk.id = 0x3A5;
  junk.dlc = 8;
  r.feed(junk);
  CHECK(r.node->counters().foreign == 2);
  CHECK(r.out.empty());

  r.feed(good);
  CHECK(r.out.size() == 2);
  r.feed(good);  // the same frame again: repeated, not answered twice
  CHECK(r.out.size() == 2);
  CHECK(r.node->counters().apex.e2e[static_cast<int>(E2EStatus::repeated)] == 1);
  // A frame whose counter jumps back (out of order) is not used.
  ApexState old;
  old.apex_seq = 0;
  old.y = 1.05;
  Frame back = encode(old, 12);  // counter was 0 for `good`: delta 12 > max_delta_counter
  r.feed(back);
  CHECK(r.out.size() == 2);
  CHECK(r.node->counters().apex.e2e[static_cast<int>(E2EStatus::wrong_sequence)] == 1);
  CHECK(r.node->counters().apex.rejected() == unsigned(flips) + 1 + 1 + 1);
  CHECK(r.node->counters().answered == 1);
  // A stopped plant is not answered.
  r.feed(r.apex_frame(2, 1.05, 0.2, ApexMode::stopped));
  CHECK(r.out.size() == 2);
  CHECK(r.node->counters().stopped == 1);
}

TEMPLATE_TEST_CASE("node: the max-margin action beats random actions for its state", "[node]", double, float) {
  Rig<TestType> r;
  using Vec2 = typename Rig<TestType>::Node::Vec2;
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> ua(-0.6, 0.6), ud(-0.05, 0.15), uy(0.85, 1.2), ux(-1.0, 1.0);
  for (int k = 0; k < 8; ++k) {
    const Vec2 s(TestType(uy(rng)), TestType(ux(rng)));
    TestType best = 0;
    const Vec2 a = r.node->max_margin_action(s, &best);
    CHECK(best == Approx(double(r.node->margin(s, a))));
    CHECK(a(0) >= TestType(-0.6));
    CHECK(a(0) <= TestType(0.6));
    CHECK(a(1) >= TestType(-0.05));
    CHECK(a(1) <= TestType(0.15));
    // The search passes over actions whose predicted next apex leaves the state box.
    CHECK(r.node->next_state_in_box(s, a));
    for (int j = 0; j < 25; ++j) {
      const Vec2 b(TestType(ua(rng)), TestType(ud(rng)));
      if (r.node->next_state_in_box(s, b)) CHECK(best >= r.node->margin(s, b));
    }
  }
}

TEMPLATE_TEST_CASE("node: the max-margin fallback keeps the true next apex in the state box", "[node]", double,
                   float) {
  Rig<TestType> r;
  using Vec2 = typename Rig<TestType>::Node::Vec2;
  // The first state is the predicted one of a HIL run (hil_faults, seed 2, step 709) where the
  // largest-margin action over the whole box (dL = 0.15) threw the hopper to y = 1.41, outside
  // the box, and the next step slipped.
  std::vector<Vec2> states{Vec2(TestType(1.02), TestType(0.155))};
  std::mt19937 rng(777);
  std::uniform_real_distribution<double> uy(0.85, 1.2), ux(-0.9, 0.9);
  for (int k = 0; k < 40; ++k) states.emplace_back(TestType(uy(rng)), TestType(ux(rng)));
  // Judged where the model finds a valid action at all (best margin >= epsilon): below the
  // touchdown height no action is valid, whatever the search does.
  int judged = 0, in_box = 0;
  for (const Vec2& s : states) {
    TestType best = 0;
    const Vec2 a = r.node->max_margin_action(s, &best);
    if (best < r.node->fallback_epsilon()) continue;
    ++judged;
    const sim::StepResult st = sim::step(sim::Params{}, double(s(0)), double(s(1)), double(a(0)), double(a(1)));
    // The learned return map's error is about 0.01 near the box edge: a small tolerance.
    const double tol = 0.02;
    const bool inside = st.status == sim::StepStatus::valid && st.y1 >= 0.8 - tol && st.y1 <= 1.2 + tol &&
                        st.xd1 >= -1 - tol && st.xd1 <= 1 + tol;
    in_box += inside;
    if (&s == &states.front()) CHECK(inside);
  }
  CHECK(judged >= 25);
  CHECK(in_box == judged);
}

TEST_CASE("node: heartbeats are periodic and report the state", "[node]") {
  NodeConfig<double> cfg = base_config<double>();
  cfg.heartbeat_period_us = 100000;
  Rig<double> r(cfg);
  for (int i = 0; i < 10; ++i) {
    r.node->tick(r.clock);
    r.clock.t += 25000;
  }
  r.drain();
  int hb = 0;
  for (const Frame& f : r.out) {
    PlannerHeartbeat h;
    REQUIRE(decode(f, h) == DecodeStatus::ok);
    CHECK(h.state == NodeState::booting);
    ++hb;
  }
  CHECK(hb == 3);  // t = 0, 100, 200 ms of 0..225 ms
}

TEST_CASE("node: a goal-box node plans near-miss goals that the exact node answers with a fallback", "[node]") {
  // Tasks of `evaluate --tasks 1000 --seed 1` (ids 176, 570, 594, 633, 650; the same as
  // tests/planner/test_goal_box.cpp) that the exact N = 3 planner without objective declares
  // infeasible, and that the true simulator can do to within |dy| <= 0.01, |dxd| <= 0.02.
  const double tasks[][4] = {
      {1.1380457034814966, -0.3777317264463762, 0.88765671538233659, -0.15170260918371481},
      {1.0571511285448167, -0.83153741675460191, 0.91539651415396361, 0.77034770966561616},
      {1.1903665113832023, -0.85934453962389212, 0.9145250306702174, -0.018473596357310829},
      {0.92386138797404516, 0.68922875953414531, 0.98390266066395538, -0.8413154872919546},
      {0.9734090309092619, 0.67706258509791395, 0.85954201689282206, 0.35981186997347736}};
  NodeConfig<double> exact_cfg = base_config<double>();
  exact_cfg.planner.objective = PlannerObjective::none;
  NodeConfig<double> box_cfg = exact_cfg;
  box_cfg.planner.goal_tolerance_y = 0.005;
  box_cfg.planner.goal_tolerance_xd = 0.01;
  {  // each node refuses the other's settings
    auto exact_node = std::make_unique<PlannerNode<double, 3>>();
    CHECK(exact_node->setup(box_cfg) == Status::bad_settings);
    auto box_node = std::make_unique<Rig<double, 3, GoalMode::box>::Node>();
    CHECK(box_node->setup(exact_cfg) == Status::bad_settings);
  }
  int relaxed = 0;
  for (const auto& t : tasks) {
    CAPTURE(t[0], t[1], t[2], t[3]);
    Rig<double, 3> exact(exact_cfg);
    Rig<double, 3, GoalMode::box> box(box_cfg);
    exact.goal(t[2], t[3]);
    box.goal(t[2], t[3]);
    exact.apex(1, t[0], t[1]);
    box.apex(1, t[0], t[1]);
    const auto [ea, es] = exact.answer();
    const auto [ba, bs] = box.answer();
    if (ea.source == ActionSource::plan) continue;  // the bus's quantisation moved the task
    CHECK(es.status == Status::infeasible);
    REQUIRE(ba.source == ActionSource::plan);
    CHECK(bs.status == Status::solved);
    CHECK(box.node->last_plan().goal_relaxed);
    CHECK(box.node->counters().goal_box == 1);
    CHECK(exact.node->counters().goal_box == 0);
    // Independent check: the true simulator accepts the first action at the sent state.
    CHECK(simulate(box.node->last_decision().state(0), box.node->last_decision().state(1), ba.alpha, ba.delta_l) ==
          sim::StepStatus::valid);
    ++relaxed;
  }
  CHECK(relaxed >= 3);
}

TEST_CASE("node: bad settings are refused with a status", "[node]") {
  auto node = std::make_unique<PlannerNode<double, 3>>();
  NodeConfig<double> cfg;
  cfg.max_delta_counter = 0;
  CHECK(node->setup(cfg) == Status::bad_settings);
  cfg = NodeConfig<double>{};
  cfg.planner.epsilon = 5;
  CHECK(node->setup(cfg) == Status::bad_settings);
  // Not set up: frames are ignored, nothing is sent.
  ApexState s;
  node->on_frame(encode(s, 0), 0, std::uint64_t(0));
  CHECK(node->outbox().empty());
}
