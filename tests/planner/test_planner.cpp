// The footstep NLP of spec §7 through the firmware planner: every solved plan is checked
// against the models and the boxes directly, not through the planner's own bookkeeping.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include <Eigen/Eigenvalues>

#include "fmp/planner_instances.hpp"
#include "plan_checks.hpp"

using namespace fmp;

using fmp_test::check_plan;
using fmp_test::TickClock;

TEMPLATE_TEST_CASE("a solved plan satisfies dynamics, goal, margins and boxes", "[planner]", double, float) {
  using S = TestType;
  using V = Eigen::Matrix<S, 2, 1>;
  const S tol = std::is_same<S, double>::value ? S(1e-6) : S(2e-3);
  auto planner = std::make_unique<FootstepPlanner<S, 3>>();
  // Gentle tasks inside the valid region: holding the running fixed point, speeding up.
  const V tasks[][2] = {{V(S(1.05), S(0.5)), V(S(1.05), S(0.5))},
                        {V(S(1.05), S(0.3)), V(S(1.08), S(0.6))},
                        {V(S(1.1), S(0.0)), V(S(1.05), S(0.3))}};
  for (bool margin : {true, false}) {
    for (auto obj : {PlannerObjective::state, PlannerObjective::none}) {
      PlannerSettings<S> s;
      s.margin_constraints = margin;
      s.objective = obj;
      REQUIRE(planner->setup(s) == Status::solved);
      for (const auto& t : tasks) {
        Plan<S, 3> p;
        CAPTURE(margin, int(obj), t[0](0), t[0](1), t[1](0), t[1](1));
        REQUIRE(planner->plan(t[0], t[1], p) == Status::solved);
        check_plan(p, s, t[0], t[1], tol);
      }
    }
  }
}

TEST_CASE("horizons 1 to 6 all plan", "[planner]") {
  using V = Eigen::Matrix<double, 2, 1>;
  const V s0(1.05, 0.5), goal(1.05, 0.5);
  PlannerSettings<double> s;
  auto run = [&](auto planner) {
    REQUIRE(planner->setup(s) == Status::solved);
    Plan<double, std::decay_t<decltype(*planner)>::horizon> p;
    REQUIRE(planner->plan(s0, goal, p) == Status::solved);
    check_plan(p, s, s0, goal, 1e-6);
  };
  run(std::make_unique<FootstepPlanner<double, 1>>());
  run(std::make_unique<FootstepPlanner<double, 2>>());
  run(std::make_unique<FootstepPlanner<double, 3>>());
  run(std::make_unique<FootstepPlanner<double, 4>>());
  run(std::make_unique<FootstepPlanner<double, 5>>());
  run(std::make_unique<FootstepPlanner<double, 6>>());
}

TEST_CASE("no valid first step: the margin planner declares the task infeasible", "[planner]") {
  // Below y = cos(atan(mu)) = 0.894 every action fails (spec §5), and M knows it.
  auto planner = std::make_unique<FootstepPlanner<double, 3>>();
  REQUIRE(planner->setup(PlannerSettings<double>{}) == Status::solved);
  Plan<double, 3> p;
  const Status st = planner->plan({0.82, 0.0}, {1.05, 0.0}, p);
  CHECK(st == Status::infeasible);
  CHECK(p.min_margin < 0.0);
}

TEST_CASE("warm-started replanning of the same task converges at once", "[planner]") {
  auto planner = std::make_unique<FootstepPlanner<double, 4>>();
  REQUIRE(planner->setup(PlannerSettings<double>{}) == Status::solved);
  Plan<double, 4> cold, warm;
  REQUIRE(planner->plan({1.05, 0.4}, {1.05, 0.5}, cold) == Status::solved);
  // After one step, the shifted plan is a near-solution for the next apex.
  const Eigen::Vector2d next = cold.states.col(1);
  REQUIRE(planner->replan(next, {1.05, 0.5}, warm) == Status::solved);
  CHECK(warm.iterations <= cold.iterations);
  REQUIRE(planner->replan(next, {1.05, 0.5}, warm) == Status::solved);
  CHECK(warm.iterations <= 2);
}

TEMPLATE_TEST_CASE("a warm replan solves every task that a cold plan solves", "[planner]", double, float) {
  // Receding horizon: from s_1 of a solved plan, with the same goal. The shifted plan can be
  // a poor start (before the cold fallback, 3 % of such replans on random tasks ended
  // infeasible or at the iteration cap while a cold plan solved them).
  using S = TestType;
  using V = Eigen::Matrix<S, 2, 1>;
  auto planner = std::make_unique<FootstepPlanner<S, 4>>();
  auto fresh = std::make_unique<FootstepPlanner<S, 4>>();
  REQUIRE(planner->setup(PlannerSettings<S>{}) == Status::solved);
  REQUIRE(fresh->setup(PlannerSettings<S>{}) == Status::solved);
  std::uint64_t state = 20261213;  // splitmix64: the same tasks on every platform
  const auto uniform = [&state](double lo, double hi) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * double(z >> 11) * 0x1.0p-53;
  };
  int replans = 0, fallbacks = 0;
  for (int k = 0; k < 150; ++k) {
    const V s0(S(uniform(0.8, 1.2)), S(uniform(-1.0, 1.0)));
    const V goal(S(uniform(0.8, 1.2)), S(uniform(-1.0, 1.0)));
    Plan<S, 4> first, warm, cold;
    if (planner->plan(s0, goal, first) != Status::solved) continue;
    const V next = first.states.col(1);
    const Status cold_st = fresh->plan(next, goal, cold);
    const Status warm_st = planner->replan(next, goal, warm);
    ++replans;
    if (warm.iterations > PlannerSettings<S>{}.replan_max_iter) ++fallbacks;
    INFO("task " << k << ": cold " << to_string(cold_st) << ", warm " << to_string(warm_st));
    if (cold_st == Status::solved) {
      CHECK(warm_st == Status::solved);
      check_plan(warm, PlannerSettings<S>{}, next, goal, S(sizeof(S) < sizeof(double) ? 2e-3 : 1e-5));
    }
  }
  CHECK(replans > 50);
  INFO(fallbacks << " cold fallbacks in " << replans << " replans");
  CHECK(fallbacks < replans / 5);
}

TEST_CASE("bad input and bad settings give a status and defined outputs", "[planner]") {
  auto planner = std::make_unique<FootstepPlanner<double, 3>>();
  Plan<double, 3> p;
  CHECK(planner->plan({1.05, 0.5}, {1.05, 0.5}, p) == Status::bad_settings);  // not set up
  PlannerSettings<double> s;
  s.epsilon = std::numeric_limits<double>::quiet_NaN();
  CHECK(planner->setup(s) == Status::bad_settings);
  s.epsilon = 0.01;
  s.sqp.max_iter = 0;
  CHECK(planner->setup(s) == Status::bad_settings);
  s.sqp.max_iter = 50;
  s.restart_max_iter = 0;
  CHECK(planner->setup(s) == Status::bad_settings);
  s.restart_max_iter = 10;
  s.restart_penalty = static_cast<SqpPenalty>(3);
  CHECK(planner->setup(s) == Status::bad_settings);
  s.restart_penalty = SqpPenalty::per_row;
  s.sqp.penalty = static_cast<SqpPenalty>(3);
  CHECK(planner->setup(s) == Status::bad_settings);
  s.sqp.penalty = SqpPenalty::per_row;
  s.replan_max_iter = 0;
  CHECK(planner->setup(s) == Status::bad_settings);
  s.replan_max_iter = 20;
  s.cold_start_newton_steps = -1;
  CHECK(planner->setup(s) == Status::bad_settings);
  s.cold_start_newton_steps = 9;
  CHECK(planner->setup(s) == Status::bad_settings);
  s.cold_start_newton_steps = 0;
  REQUIRE(planner->setup(s) == Status::solved);
  s.cold_start_newton_steps = 8;
  REQUIRE(planner->setup(s) == Status::solved);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(planner->plan({nan, 0.5}, {1.05, 0.5}, p) == Status::bad_input);
  CHECK(p.states.allFinite());
  CHECK(p.actions.allFinite());
  CHECK(planner->plan({1.05, 0.5}, {1.3, 0.5}, p) == Status::bad_input);  // goal out of box
  CHECK(planner->plan({1.05, 1.5}, {1.05, 0.5}, p) == Status::bad_input);  // s0 out of box
  CHECK(p.status == Status::bad_input);
}

TEST_CASE("the 4-step double planner, all its state included, fits in 32 KiB", "[planner][memory]") {
  // Issue target: the planner workspace <= 32 KiB in double. sizeof is the whole object
  // (settings, NLP, SQP and QP workspaces, last result); float is about half.
  CHECK(sizeof(FootstepPlanner<double, 4>) <= 32 * 1024);
  CHECK(sizeof(FootstepPlanner<float, 4>) <= 16 * 1024);
  CHECK(sizeof(FootstepPlanner<double, 3>) < sizeof(FootstepPlanner<double, 4>));
}

TEST_CASE("the time budget bounds a solve", "[planner]") {
  auto planner = std::make_unique<FootstepPlanner<double, 4>>();
  PlannerSettings<double> s;
  s.sqp.time_budget_us = 1000;
  REQUIRE(planner->setup(s) == Status::solved);
  Plan<double, 4> p;
  TickClock clock{0, 400};  // every clock reading costs 400 us
  CHECK(planner->plan({1.0, -0.5}, {1.15, 0.8}, p, clock) == Status::time_limit);
  CHECK(p.iterations <= 3);
}

TEMPLATE_TEST_CASE("budgets that cut solves short never yield an unsafe first action", "[planner][deadline]", double,
                   float) {
  // Every clock reading costs 7 us; budgets from 30 to 400 us cut most cold solves short.
  // Whenever the planner calls the first action of its time_limit iterate safe, an
  // independent evaluation of the margin model agrees, and the action is inside the box.
  using S = TestType;
  auto planner = std::make_unique<FootstepPlanner<S, 4>>();
  Mlp<S, models::FailureMarginModel> M;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> Y(0.8, 1.2), X(-1.0, 1.0), B(30, 400);
  int safe = 0, unsafe = 0, solved = 0;
  for (int t = 0; t < 300; ++t) {
    PlannerSettings<S> s;
    s.sqp.time_budget_us = static_cast<std::uint64_t>(B(rng));
    REQUIRE(planner->setup(s) == Status::solved);
    const Eigen::Matrix<S, 2, 1> s0(S(Y(rng)), S(X(rng))), goal(S(Y(rng)), S(X(rng)));
    Plan<S, 4> p;
    TickClock clock{0, 7};
    const Status st = planner->plan(s0, goal, p, clock);
    solved += st == Status::solved;
    if (st != Status::time_limit) continue;
    INFO("task " << t << " budget " << s.sqp.time_budget_us);
    typename Mlp<S, models::FailureMarginModel>::Input in;
    typename Mlp<S, models::FailureMarginModel>::Output m;
    in << s0(0), s0(1), p.actions(0, 0), p.actions(1, 0);
    REQUIRE(M.evaluate(in, m) == Status::solved);
    const bool in_box = HopperBox<S>::contains_action(p.actions(0, 0), p.actions(1, 0));
    CHECK(p.first_action_safe == (in_box && m(0) >= s.epsilon));
    if (p.first_action_safe) ++safe;
    else ++unsafe;
  }
  CHECK(safe > 0);    // both kinds occur: the check above is not vacuous
  CHECK(unsafe > 0);
  CHECK(solved > 0);
}

TEST_CASE("one slow evaluation does not keep a budgeted planner from solving", "[planner][deadline]") {
  // The planner does not start a solve whose first evaluation of the derivatives would not
  // fit, judged by the last one measured; a refusal halves that measurement.
  auto planner = std::make_unique<FootstepPlanner<double, 4>>();
  PlannerSettings<double> s;
  s.sqp.time_budget_us = 300;
  REQUIRE(planner->setup(s) == Status::solved);
  Plan<double, 4> p;
  TickClock slow{0, 500};  // a preempted first solve: its evaluation measures 500 us
  CHECK(planner->plan({1.05, 0.3}, {1.08, 0.6}, p, slow) == Status::time_limit);
  int refused = 0;
  for (; refused < 5; ++refused) {
    TickClock fast{0, 7};
    static_cast<void>(planner->plan({1.05, 0.3}, {1.08, 0.6}, p, fast));  // judged by p below
    if (p.iterations > 0 || p.status == Status::solved) break;
  }
  CHECK(refused <= 1);  // 500 -> 250 us: the second fast solve runs
}

TEST_CASE("the cold-start guess is a heuristic inside the box, not a solution", "[planner]") {
  using Planner = FootstepPlanner<double, 3>;
  const auto x = Planner::initial_guess({1.0, 0.2}, {1.1, 0.8});
  using Nlp = Planner::Nlp;
  const auto u = Nlp::to_scaled(x);
  CHECK(u.cwiseAbs().maxCoeff() <= 1.0);
  CHECK(Nlp::from_scaled(u).isApprox(x));
  Nlp nlp;
  nlp.s0 = {1.0, 0.2};
  nlp.goal = {1.1, 0.8};
  NlpEvaluation<double, Nlp::NX, Nlp::NE, Nlp::NI> e;
  REQUIRE(nlp.evaluate(u, e));
  CHECK(nlp.state(x, 3) == nlp.goal);                      // it ends at the goal (data, not a variable)
  CHECK((nlp.state(x, 2) - Eigen::Vector2d(1.0 + 2 * 0.1 / 3, 0.2 + 2 * 0.6 / 3)).norm() < 1e-12);  // on the line
  CHECK(e.cE.cwiseAbs().maxCoeff() > 1e-3);                 // but the dynamics are not met
}

TEST_CASE("the NLP's Hessian is the Lagrangian's, projected only where it is not convex", "[planner][hessian]") {
  using Nlp = FootstepPlanner<double, 3>::Nlp;
  using MultE = Eigen::Matrix<double, Nlp::NE, 1>;
  using MultI = Eigen::Matrix<double, Nlp::NI, 1>;
  using Hess = Eigen::Matrix<double, Nlp::NX, Nlp::NX>;
  Nlp nlp;
  nlp.s0 = {1.0, 0.2};
  nlp.goal = {1.1, 0.8};
  const auto u = Nlp::to_scaled(FootstepPlanner<double, 3>::initial_guess(nlp.s0, nlp.goal));
  // Dense multipliers; sparse ones (the nets of rows with zero multipliers add no curvature,
  // and the NLP then skips their Hessian pass: an inactive margin row, a step whose dynamics
  // rows are both zero); and all zero (a cold start's iteration 0: no net Hessian pass).
  MultE lE_dense, lE_sparse = MultE::Zero();
  MultI lI_dense, lI_sparse = MultI::Zero();
  for (int i = 0; i < Nlp::NE; ++i) lE_dense(i) = 0.3 * std::sin(1.0 + i);
  for (int i = 0; i < Nlp::NI; ++i) lI_dense(i) = 0.5 + 0.2 * i;
  lE_sparse.head<2>() = lE_dense.head<2>();  // step 0 only (steps 1 and 2: zero)
  lE_sparse(5) = lE_dense(5);               // step 2: one of its two rows
  lI_sparse(1) = lI_dense(1);               // margin rows 0 and 2 inactive
  const std::pair<MultE, MultI> patterns[] = {{lE_dense, lI_dense}, {lE_sparse, lI_sparse}, {MultE::Zero(), MultI::Zero()}};
  for (const auto& pattern : patterns) {
    const MultE& lE = pattern.first;  // named references: a lambda may not capture a structured binding in C++17
    const MultI& lI = pattern.second;
    // grad L = grad f - JE' lE - JI' lI, differenced centrally in the scaled variables.
    auto grad_l = [&](const Nlp::Vec& v) {
      NlpEvaluation<double, Nlp::NX, Nlp::NE, Nlp::NI> e;
      REQUIRE(nlp.evaluate(v, e));
      return Nlp::Vec(e.grad - e.JE.transpose() * lE - e.JI.transpose() * lI);
    };
    for (const auto objective : {PlannerObjective::state, PlannerObjective::none}) {
      nlp.objective = objective;
      Hess fd;
      const double h = 1e-6;
      for (int j = 0; j < Nlp::NX; ++j) {
        Nlp::Vec up = u, um = u;
        up(j) += h;
        um(j) -= h;
        fd.col(j) = (grad_l(up) - grad_l(um)) / (2 * h);
      }
      // Without the projection (floor -inf) it is the exact Hessian ...
      nlp.hessian_floor = -std::numeric_limits<double>::infinity();
      Hess H;
      REQUIRE(nlp.hessian(u, lE, lI, H));
      CHECK((H - fd).cwiseAbs().maxCoeff() <= 1e-5 * std::max(1.0, fd.cwiseAbs().maxCoeff()));
      // ... and with it, positive definite, never below the floor, and equal to the exact one
      // in the directions where that is already convex enough (the difference is PSD).
      nlp.hessian_floor = 1e-3;
      Hess Hp;
      REQUIRE(nlp.hessian(u, lE, lI, Hp));
      const Eigen::SelfAdjointEigenSolver<Hess> eig(Hp);
      CHECK(eig.eigenvalues().minCoeff() >= 1e-3 * (1 - 1e-9));
      const Eigen::SelfAdjointEigenSolver<Hess> diff(Hp - H);
      CHECK(diff.eigenvalues().minCoeff() >= -1e-9);
      // The fused pass gives the same H and the same evaluation as the separate calls.
      NlpEvaluation<double, Nlp::NX, Nlp::NE, Nlp::NI> ef, es;
      Hess Hf;
      REQUIRE(nlp.evaluate_with_hessian(u, lE, lI, ef, Hf));
      REQUIRE(nlp.evaluate(u, es));
      CHECK((Hf - Hp).cwiseAbs().maxCoeff() <= 1e-12 * std::max(1.0, Hp.cwiseAbs().maxCoeff()));
      CHECK((ef.JE - es.JE).cwiseAbs().maxCoeff() <= 1e-12);
      CHECK((ef.JI - es.JI).cwiseAbs().maxCoeff() <= 1e-12);
      CHECK((ef.cE - es.cE).cwiseAbs().maxCoeff() <= 1e-14);
      CHECK(std::abs(ef.f - es.f) <= 1e-14);
    }
  }
}

TEST_CASE("the exact-Hessian planner solves what BFGS solves, in fewer iterations", "[planner][hessian]") {
  auto planner = std::make_unique<FootstepPlanner<double, 4>>();
  PlannerSettings<double> exact, bfgs;
  bfgs.sqp.hessian = SqpHessian::bfgs;
  REQUIRE(exact.sqp.hessian == SqpHessian::exact);  // the planner's default
  const Eigen::Vector2d tasks[][2] = {{{1.0, 0.2}, {1.1, 0.6}}, {{1.05, 0.4}, {1.05, 0.5}}, {{1.05, 0.6}, {0.95, 0.1}}};
  int exact_its = 0, bfgs_its = 0;
  for (const auto& t : tasks) {
    Plan<double, 4> pe, pb;
    REQUIRE(planner->setup(bfgs) == Status::solved);
    REQUIRE(planner->plan(t[0], t[1], pb) == Status::solved);
    REQUIRE(planner->setup(exact) == Status::solved);
    REQUIRE(planner->plan(t[0], t[1], pe) == Status::solved);
    CHECK(pe.max_violation <= 1e-8);
    CHECK(pe.min_margin >= exact.epsilon - 1e-8);
    exact_its += pe.iterations;
    bfgs_its += pb.iterations;
  }
  CHECK(exact_its < bfgs_its);
}

TEST_CASE("the restart after an SQP infeasibility verdict only ever adds solved plans, and does add some", "[planner]") {
  auto with = std::make_unique<FootstepPlanner<double, 4>>();
  auto without = std::make_unique<FootstepPlanner<double, 4>>();
  PlannerSettings<double> s;
  REQUIRE(s.restart_on_infeasible);  // the default
  REQUIRE(with->setup(s) == Status::solved);
  s.restart_on_infeasible = false;
  REQUIRE(without->setup(s) == Status::solved);
  int solved_with = 0, solved_without = 0, rescued = 0;
  std::uint64_t state = 12345;
  auto uniform = [&](double lo, double hi) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * double(state >> 11) / double(1ULL << 53);
  };
  // About 2 % of random tasks are rescued (docs/design-notes.md), so 200 tasks hold several.
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d s0(uniform(0.8, 1.2), uniform(-1, 1)), goal(uniform(0.8, 1.2), uniform(-1, 1));
    Plan<double, 4> a, b;
    const Status sa = with->plan(s0, goal, a), sb = without->plan(s0, goal, b);
    if (sb == Status::solved) {
      CHECK(sa == Status::solved);  // the first attempt is the same solve
      CHECK(a.actions.isApprox(b.actions));
    }
    if (sa == Status::solved) {
      ++solved_with;
      CHECK(a.max_violation <= 1e-8);
      CHECK(a.min_margin >= s.epsilon - 1e-8);
    }
    solved_without += sb == Status::solved;
    rescued += sb == Status::infeasible && sa == Status::solved;
    // An SQP verdict `infeasible` is restarted: the plan counts both attempts' iterations.
    if (sb == Status::infeasible && b.iterations > 0) {
      CHECK(a.iterations > b.iterations);
      CHECK(a.iterations <= b.iterations + s.restart_max_iter);
    } else {
      CHECK(a.iterations == b.iterations);
    }
  }
  CHECK(solved_with >= solved_without);
  // The restart earns its cost: at least one first verdict `infeasible` becomes a valid plan.
  CHECK(rescued >= 1);
  CHECK(solved_with == solved_without + rescued);
}

TEMPLATE_TEST_CASE("the Newton cold guess meets the learned dynamics closer than the heuristic, and saves iterations",
                   "[planner]", double, float) {
  using S = TestType;
  using V = Eigen::Matrix<S, 2, 1>;
  using Planner = FootstepPlanner<S, 4>;
  auto newton = std::make_unique<Planner>();
  auto heuristic = std::make_unique<Planner>();
  PlannerSettings<S> s;
  REQUIRE(s.cold_start_newton_steps == 0);  // the default: the heuristic alone
  REQUIRE(heuristic->setup(s) == Status::solved);
  s.cold_start_newton_steps = 2;
  REQUIRE(newton->setup(s) == Status::solved);
  const Mlp<S, models::ReturnMapModel> P;
  using Box = typename Planner::Box;
  // Sum over the hops of |P(s_n, a_n) - s_{n+1}|, s_n the guess's states (s_4 the goal).
  auto residual = [&](const typename Planner::Nlp::Vec& x, const V& s0, const V& goal) {
    S sum = S(0);
    V state = s0;
    for (int n = 0; n < 4; ++n) {
      const V next = n + 1 < 4 ? V(x.template segment<2>(Planner::Nlp::state_index(n + 1))) : goal;
      const S alpha = x(Planner::Nlp::action_index(n)), dL = x(Planner::Nlp::action_index(n) + 1);
      CHECK(alpha >= Box::alpha_min());
      CHECK(alpha <= Box::alpha_max());
      CHECK(dL >= Box::dL_min());
      CHECK(dL <= Box::dL_max());
      typename Mlp<S, models::ReturnMapModel>::Input in;
      typename Mlp<S, models::ReturnMapModel>::Output p;
      in << state(0), state(1), alpha, dL;
      REQUIRE(P.evaluate(in, p) == Status::solved);
      sum += std::abs(p(1) - next(0)) + std::abs(p(2) - next(1));
      state = next;
    }
    return sum;
  };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> Y(0.8, 1.2), X(-1.0, 1.0);
  int closer = 0, both_solved = 0;
  long newton_iterations = 0, heuristic_iterations = 0;
  const int tasks = 120;
  for (int k = 0; k < tasks; ++k) {
    const V s0(S(Y(rng)), S(X(rng))), goal(S(Y(rng)), S(X(rng)));
    // The guesses' states agree (the heuristic's line); only the actions move. To rounding, not
    // bit for bit: the two are compiled apart, and a target may contract them into FMAs differently.
    const auto xn = newton->cold_guess(s0, goal), xh = Planner::initial_guess(s0, goal);
    for (int n = 1; n < 4; ++n) {
      const V d = xn.template segment<2>(Planner::Nlp::state_index(n)) - xh.template segment<2>(Planner::Nlp::state_index(n));
      CHECK(d.cwiseAbs().maxCoeff() <= S(8) * std::numeric_limits<S>::epsilon());
    }
    closer += residual(xn, s0, goal) < residual(xh, s0, goal);
    Plan<S, 4> a, b;
    if (newton->plan(s0, goal, a) == Status::solved && heuristic->plan(s0, goal, b) == Status::solved) {
      ++both_solved;
      newton_iterations += a.iterations;
      heuristic_iterations += b.iterations;
    }
  }
  INFO(closer << " of " << tasks << " guesses closer; iterations on " << both_solved << " tasks solved by both: "
              << newton_iterations << " Newton, " << heuristic_iterations << " heuristic");
  CHECK(closer >= tasks * 9 / 10);
  CHECK(both_solved > 40);
  // Measured 16-35 % fewer (double, float) on 400 tasks (docs/design-notes.md); 10 % is the floor here.
  CHECK(double(newton_iterations) < 0.9 * double(heuristic_iterations));
}

TEST_CASE("a cold solve that ends at its iteration cap is restarted, and the restart can solve it", "[planner]") {
  // Task 833 of `evaluate --seed 1` (N = 4, state objective): from the heuristic cold guess the
  // SQP with one merit weight cycles to its 100-iteration cap; the restart from the
  // largest-margin first action solves it. (Per-row weights, the default, solve it at once.)
  const Eigen::Vector2d s0(0.99850030899323539, -0.94159521138820801), goal(0.91997685143211028, -0.35786127021992464);
  auto planner = std::make_unique<FootstepPlanner<double, 4>>();
  PlannerSettings<double> s;
  REQUIRE(s.restart_on_iteration_limit);  // the default
  s.cold_start_newton_steps = 0;
  s.sqp.penalty = SqpPenalty::monotone;
  s.restart_on_iteration_limit = false;
  REQUIRE(planner->setup(s) == Status::solved);
  Plan<double, 4> p;
  REQUIRE(planner->plan(s0, goal, p) == Status::iteration_limit);
  CHECK(p.iterations == s.sqp.max_iter);
  s.restart_on_iteration_limit = true;
  REQUIRE(planner->setup(s) == Status::solved);
  REQUIRE(planner->plan(s0, goal, p) == Status::solved);
  check_plan(p, s, s0, goal, 1e-6);
  CHECK(p.min_margin >= s.epsilon - 1e-8);
  // The plan counts both attempts: the capped first solve's and the restart's.
  CHECK(p.iterations > s.sqp.max_iter);
  CHECK(p.iterations <= s.sqp.max_iter + s.restart_max_iter);
}
