// GoalMode::box planners: the plan's last apex within a box around the goal.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <type_traits>

#include "fmp/planner_instances.hpp"
#include "plan_checks.hpp"

using namespace fmp;
using fmp_test::check_plan;

namespace {
template <typename S, int N>
using BoxPlanner = FootstepPlanner<S, N, models::ReturnMapModel, models::FailureMarginModel, GoalMode::box>;

template <typename S>
PlannerSettings<S> box_settings(PlannerObjective objective) {
  PlannerSettings<S> s;
  s.objective = objective;
  s.goal_tolerance_y = S(0.005);
  s.goal_tolerance_xd = S(0.01);
  return s;
}

// Tasks (s_0, goal) of `evaluate --tasks 1000 --seed 1` (ids 176, 570, 594, 633, 650) that the
// exact N = 3 planner without objective declares infeasible after SQP iterations (not by its
// pre-check), and for which the true simulator's search found a sequence ending within
// |dy| <= 0.01, |dxd| <= 0.02 of the goal.
constexpr double kNearMissTasks[][4] = {
    {1.1380457034814966, -0.3777317264463762, 0.88765671538233659, -0.15170260918371481},
    {1.0571511285448167, -0.83153741675460191, 0.91539651415396361, 0.77034770966561616},
    {1.1903665113832023, -0.85934453962389212, 0.9145250306702174, -0.018473596357310829},
    {0.92386138797404516, 0.68922875953414531, 0.98390266066395538, -0.8413154872919546},
    {0.9734090309092619, 0.67706258509791395, 0.85954201689282206, 0.35981186997347736}};
}  // namespace

TEMPLATE_TEST_CASE("a goal-box planner plans near-miss goals that the exact planner declares infeasible",
                   "[planner][goal_box]", double, float) {
  using S = TestType;
  using V = Eigen::Matrix<S, 2, 1>;
  const S tol = std::is_same<S, double>::value ? S(1e-6) : S(2e-3);
  auto exact = std::make_unique<FootstepPlanner<S, 3>>();
  auto box = std::make_unique<BoxPlanner<S, 3>>();
  PlannerSettings<S> es;
  es.objective = PlannerObjective::none;
  const PlannerSettings<S> bs = box_settings<S>(PlannerObjective::none);
  REQUIRE(exact->setup(es) == Status::solved);
  REQUIRE(box->setup(bs) == Status::solved);
  int relaxed = 0;
  for (const auto& t : kNearMissTasks) {
    const V s0{S(t[0]), S(t[1])}, goal{S(t[2]), S(t[3])};
    CAPTURE(t[0], t[1], t[2], t[3]);
    Plan<S, 3> pe, pb;
    const Status se = exact->plan(s0, goal, pe);
    const Status sb = box->plan(s0, goal, pb);
    if (std::is_same<S, double>::value) {
      CHECK(se == Status::infeasible);
      CHECK(pe.iterations > 0);
      CHECK(sb == Status::solved);
    }
    if (se == Status::infeasible && sb == Status::solved) {
      ++relaxed;
      CHECK(pb.goal_relaxed);
      CHECK(pb.iterations > pe.iterations);  // the exact attempt's iterations are counted too
      check_plan(pb, bs, s0, goal, tol);
      // Not at the goal: the exact verdict said it cannot be reached.
      CHECK((pb.states.col(3) - goal).cwiseAbs().maxCoeff() > tol);
    }
  }
  CHECK(relaxed >= (std::is_same<S, double>::value ? 5 : 3));
}

TEMPLATE_TEST_CASE("a goal-box planner plans reachable goals exactly, as the exact planner does", "[planner][goal_box]",
                   double, float) {
  using S = TestType;
  using V = Eigen::Matrix<S, 2, 1>;
  const S tol = std::is_same<S, double>::value ? S(1e-6) : S(2e-3);
  auto exact = std::make_unique<FootstepPlanner<S, 3>>();
  auto box = std::make_unique<BoxPlanner<S, 3>>();
  const V tasks[][2] = {{V(S(1.05), S(0.5)), V(S(1.05), S(0.5))},
                        {V(S(1.05), S(0.3)), V(S(1.08), S(0.6))},
                        {V(S(1.1), S(0.0)), V(S(1.05), S(0.3))}};
  for (auto obj : {PlannerObjective::state, PlannerObjective::none}) {
    PlannerSettings<S> es;
    es.objective = obj;
    REQUIRE(exact->setup(es) == Status::solved);
    REQUIRE(box->setup(box_settings<S>(obj)) == Status::solved);
    for (const auto& t : tasks) {
      CAPTURE(int(obj), t[0](0), t[0](1), t[1](0), t[1](1));
      Plan<S, 3> pe, pb;
      REQUIRE(exact->plan(t[0], t[1], pe) == Status::solved);
      REQUIRE(box->plan(t[0], t[1], pb) == Status::solved);
      CHECK_FALSE(pb.goal_relaxed);
      check_plan(pb, es, t[0], t[1], tol);  // es: no tolerance, the goal itself
      CHECK((pb.actions - pe.actions).cwiseAbs().maxCoeff() <= S(100) * tol);
      CHECK(pb.iterations == pe.iterations);
    }
  }
}

TEST_CASE("a goal-box planner without the exact attempt ends inside the box", "[planner][goal_box]") {
  using V = Eigen::Matrix<double, 2, 1>;
  auto box = std::make_unique<BoxPlanner<double, 3>>();
  PlannerSettings<double> s = box_settings<double>(PlannerObjective::state);
  s.exact_goal_first = false;
  REQUIRE(box->setup(s) == Status::solved);
  const V s0(1.05, 0.3), goal(1.08, 0.6);
  Plan<double, 3> p;
  REQUIRE(box->plan(s0, goal, p) == Status::solved);
  CHECK(p.goal_relaxed);
  check_plan(p, s, s0, goal, 1e-6);
  // The state objective pulls s_N towards s_2 (the goal box's edge is where that stops).
  const V end = p.states.col(3);
  CHECK((end - goal).cwiseAbs().maxCoeff() > 1e-4);
  // A warm replan to a goal moved beyond the old box: the SQP projects the previous s_N onto
  // the new box, and the plan ends there.
  const V moved(1.1, 0.62);
  REQUIRE(box->replan(s0, moved, p) == Status::solved);
  check_plan(p, s, s0, moved, 1e-6);
}

TEST_CASE("a goal-box planner does not retry what the first-step pre-check ruled out", "[planner][goal_box]") {
  auto box = std::make_unique<BoxPlanner<double, 3>>();
  REQUIRE(box->setup(box_settings<double>(PlannerObjective::state)) == Status::solved);
  Plan<double, 3> p;
  // Below y = cos(atan(mu)) = 0.894 every action fails (spec §5), and M knows it.
  CHECK(box->plan({0.82, 0.0}, {1.05, 0.0}, p) == Status::infeasible);
  CHECK(p.iterations == 0);
  CHECK_FALSE(p.goal_relaxed);
}

TEST_CASE("goal tolerances: exact planners refuse one, goal-box planners need one", "[planner][goal_box]") {
  auto exact = std::make_unique<FootstepPlanner<double, 3>>();
  auto box = std::make_unique<BoxPlanner<double, 3>>();
  PlannerSettings<double> s;
  CHECK(exact->setup(s) == Status::solved);
  CHECK(box->setup(s) == Status::bad_settings);  // no tolerance
  s.goal_tolerance_y = 0.005;
  CHECK(exact->setup(s) == Status::bad_settings);
  CHECK(box->setup(s) == Status::bad_settings);  // only one of the two
  s.goal_tolerance_xd = 0.01;
  CHECK(exact->setup(s) == Status::bad_settings);
  CHECK(box->setup(s) == Status::solved);
  for (double bad : {-0.01, 1.5, std::nan(""), HUGE_VAL}) {
    CAPTURE(bad);
    PlannerSettings<double> b = s;
    b.goal_tolerance_y = bad;
    CHECK(validate(b) == Status::bad_settings);
    CHECK(box->setup(b) == Status::bad_settings);
    b = s;
    b.goal_tolerance_xd = bad;
    CHECK(box->setup(b) == Status::bad_settings);
  }
  // A refused setup leaves no planner ready to plan with the settings it refused.
  Plan<double, 3> p;
  auto fresh = std::make_unique<BoxPlanner<double, 3>>();
  CHECK(fresh->setup(PlannerSettings<double>{}) == Status::bad_settings);
  CHECK(fresh->plan({1.05, 0.5}, {1.05, 0.5}, p) == Status::bad_settings);
}
