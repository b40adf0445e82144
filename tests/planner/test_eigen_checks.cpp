// Eigen's own run-time checks, live in every build type: this file defines eigen_assert itself
// (NDEBUG, which every preset sets, would otherwise remove it and with it EIGEN_NO_MALLOC's
// check), so a heap allocation inside Eigen or an out-of-range index anywhere in the planner,
// the SQP, the QP or the node is recorded here. The deliberate allocation shows the guard firing.
#include <atomic>
#include <cstdio>

namespace {
std::atomic<int> g_eigen_failures{0};
const char* g_first_failure = nullptr;
void eigen_check_failed(const char* what) {
  if (g_eigen_failures.fetch_add(1) == 0) g_first_failure = what;
}
}  // namespace
#define eigen_assert(x) ((x) ? static_cast<void>(0) : eigen_check_failed(#x))

#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <memory>

#include "fmp/footstep_planner.hpp"
#include "fmp/node.hpp"

#ifndef EIGEN_NO_MALLOC
#error "this test checks EIGEN_NO_MALLOC: link fmp::firmware_strict"
#endif

namespace {

struct StepClock {  // advances 1 us per reading: deterministic, never a time limit
  mutable std::uint64_t t = 0;
  std::uint64_t now_us() const { return t++; }
};

template <typename S>
int failures_during_planner_solves() {
  g_eigen_failures = 0;
  static fmp::FootstepPlanner<S, 4> planner;
  fmp::PlannerSettings<S> s;
  using V = Eigen::Matrix<S, 2, 1>;
  fmp::Plan<S, 4> p;
  for (const auto hessian : {fmp::SqpHessian::exact, fmp::SqpHessian::bfgs}) {
    for (bool margin : {true, false}) {
      s.sqp.hessian = hessian;
      s.margin_constraints = margin;
      REQUIRE(planner.setup(s) == fmp::Status::solved);
      for (int k = 0; k < 6; ++k) {
        static_cast<void>(planner.plan(V(S(1.0) + S(0.03) * S(k), S(-0.4) + S(0.15) * S(k)), V(S(1.05), S(0.5)), p));
        static_cast<void>(planner.replan(p.states.col(1), V(S(1.05), S(0.5)), p));
      }
      static_cast<void>(planner.plan(V(S(0.82), S(0)), V(S(1.05), S(0)), p));  // the elastic path
    }
  }
  return g_eigen_failures.load();
}

template <typename S>
int failures_during_node_steps() {
  g_eigen_failures = 0;
  static fmp::PlannerNode<S, 4> node;
  fmp::NodeConfig<S> cfg;
  cfg.heartbeat_period_us = 1000;
  REQUIRE(node.setup(cfg) == fmp::Status::solved);
  StepClock clock;
  fmp::can::TxChannel<fmp::can::GoalCommand> tx_goal;
  fmp::can::TxChannel<fmp::can::ApexState> tx_apex;
  fmp::can::GoalCommand g;
  g.goal_id = 1;
  g.y_goal = 1.05;
  g.xd_goal = 0.4;
  fmp::can::Frame f;
  for (int k = 1; k <= 12; ++k) {
    if (k == 2) node.on_frame(tx_goal.make(g), clock.t, clock);  // apex 1 answered without a goal
    fmp::can::ApexState a;
    a.apex_seq = static_cast<std::uint16_t>(k);
    a.y = 1.0 + 0.01 * k;
    a.xd = 0.05 * k;
    node.on_frame(tx_apex.make(a), clock.t, clock);
    node.tick(clock);
    while (node.outbox().pop(f)) {
    }
  }
  CHECK(node.counters().plans >= 8);  // the planning path ran, not only fallbacks
  return g_eigen_failures.load();
}

}  // namespace

TEST_CASE("Eigen checks: a deliberate dynamic allocation is caught (the guard is live)", "[planner][alloc]") {
  g_eigen_failures = 0;
  {
    Eigen::MatrixXd m(4, 4);  // allocates: EIGEN_NO_MALLOC must report it
    m.setZero();
  }
  CHECK(g_eigen_failures.load() >= 1);
  g_eigen_failures = 0;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  const volatile int i = 3;
  static_cast<void>(v(i));  // out of range: Eigen's index check is live too
  CHECK(g_eigen_failures.load() == 1);
}

TEST_CASE("Eigen checks: planner solves trip no Eigen check (double)", "[planner][alloc]") {
  const int n = failures_during_planner_solves<double>();
  INFO((g_first_failure ? g_first_failure : "-"));
  CHECK(n == 0);
}
TEST_CASE("Eigen checks: planner solves trip no Eigen check (float)", "[planner][alloc]") {
  const int n = failures_during_planner_solves<float>();
  INFO((g_first_failure ? g_first_failure : "-"));
  CHECK(n == 0);
}
TEST_CASE("Eigen checks: node steps trip no Eigen check (double, float)", "[planner][alloc][node]") {
  int n = failures_during_node_steps<double>();
  INFO((g_first_failure ? g_first_failure : "-"));
  CHECK(n == 0);
  n = failures_during_node_steps<float>();
  CHECK(n == 0);
}
