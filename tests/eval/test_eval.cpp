// The planning evaluation (host_tools/eval): the simulator judge on hand-made plans, the task
// draw, the table writer, the process/thread independence of a run, and the Ipopt reference on
// a simple task (when this build has Ipopt).
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <regex>
#include <set>
#include <string>

#include "../support/spec_box.hpp"
#include "eval/eval.hpp"
#include "eval/ipopt_planner.hpp"
#include "eval/run.hpp"
#include "fmp/models/failure_margin.hpp"
#include "fmp/node.hpp"
#include "planning/planning.hpp"

using namespace fmp;
using namespace fmp::eval;

namespace {
host::PlanRecord make_plan(std::vector<double> y, std::vector<double> xd, std::vector<double> alpha,
                           std::vector<double> dL) {
  host::PlanRecord p;
  p.status = Status::solved;
  p.horizon = int(alpha.size());
  p.y = std::move(y);
  p.xd = std::move(xd);
  p.alpha = std::move(alpha);
  p.dL = std::move(dL);
  return p;
}
// Running fixed point of spec §5: (1.05, 0.5) held by alpha ~ 0.1890, dL ~ 0.0335.
constexpr double kA = 0.18898, kL = 0.03350;
}  // namespace

TEST_CASE("judge: a plan at the running fixed point is valid and replays to its goal", "[eval][judge]") {
  const auto p = make_plan({1.05, 1.05, 1.05, 1.05}, {0.5, 0.5, 0.5, 0.5}, {kA, kA, kA}, {kL, kL, kL});
  const Judgement j = judge(p, true, 1.05, 0.5);
  CHECK(j.outcome == Outcome::valid);
  CHECK(j.pair_fail_step == -1);
  CHECK(j.replay_ok);
  REQUIRE(std::isfinite(j.goal_error));
  CHECK(j.goal_error < 5e-3);
  CHECK(j.goal_error == Approx(goal_norm(j.replay_y - 1.05, j.replay_xd - 0.5)));
}

TEST_CASE("judge: a plan with a known failing pair is invalid", "[eval][judge]") {
  // (1.2, 1.0, -0.3, 0) slips (spec §5 reference).
  const auto p = make_plan({1.05, 1.2, 1.05}, {0.5, 1.0, 0.5}, {kA, -0.3}, {kL, 0.0});
  const Judgement j = judge(p, true, 1.05, 0.5);
  CHECK(j.outcome == Outcome::invalid);
  CHECK(j.pair_fail_step == 1);
  CHECK(j.pair_fail_status == sim::StepStatus::slip);
  CHECK(std::isnan(j.goal_error));
  // Not reported as solved: declared infeasible whatever the pairs do.
  CHECK(judge(p, false, 1.05, 0.5).outcome == Outcome::infeasible);
  // A first pair below y = cos(alpha) has no touchdown.
  const auto q = make_plan({0.95, 1.05}, {0.0, 0.5}, {0.0}, {0.05});
  const Judgement jq = judge(q, true, 1.05, 0.5);
  CHECK(jq.outcome == Outcome::invalid);
  CHECK(jq.pair_fail_step == 0);
  CHECK(jq.pair_fail_status == sim::StepStatus::no_touchdown);
  CHECK_FALSE(jq.replay_ok);
}

TEST_CASE("judge: a replay that diverges from the planned states is caught", "[eval][judge]") {
  // A vertical hop (y0, 0, 0, dL0) with a retraction really ends at a low apex y1 < 1; the plan
  // claims s_1 = (1.1, 0), from which (0, 0.05) is valid (spec §5), but from the true s_1 the
  // foot starts below the ground.
  const sim::Params params;
  double y0 = 0, dL0 = 0;
  for (double yy : {1.0, 1.02, 1.05, 1.1})
    for (int k = 0; k <= 20 && y0 == 0; ++k) {
      const double d = -0.05 + 0.0025 * k;
      const sim::StepResult r0 = sim::step(params, yy, 0.0, 0.0, d);
      if (r0.status == sim::StepStatus::valid && r0.y1 < 0.995) {
        y0 = yy;
        dL0 = d;
      }
    }
  REQUIRE(y0 > 0);
  REQUIRE(sim::step(params, 1.1, 0.0, 0.0, 0.05).status == sim::StepStatus::valid);
  const auto p = make_plan({y0, 1.1, 1.1}, {0.0, 0.0, 0.0}, {0.0, 0.0}, {dL0, 0.05});
  const Judgement j = judge(p, true, 1.1, 0.0);
  CHECK(j.outcome == Outcome::valid);  // every planned pair is valid
  CHECK(j.pair_fail_step == -1);
  CHECK_FALSE(j.replay_ok);           // ... but the open-loop replay fails at step 1
  CHECK(j.replay_fail_step == 1);
  CHECK(j.replay_fail_status == sim::StepStatus::no_touchdown);
  CHECK(std::isnan(j.goal_error));
}

TEST_CASE("tasks: deterministic, in the box, independent of the count", "[eval][tasks]") {
  const auto a = draw_tasks(500, 7), b = draw_tasks(500, 7), c = draw_tasks(20, 7), d = draw_tasks(20, 8);
  REQUIRE(a.size() == 500);
  double lo_y = 2, hi_y = 0, lo_x = 2, hi_x = -2;
  int below = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].id == int(i));
    CHECK(a[i].y0 == b[i].y0);
    CHECK(a[i].xdg == b[i].xdg);
    CHECK(fmp::test::SpecBox::contains_state(a[i].y0, a[i].xd0));
    CHECK(fmp::test::SpecBox::contains_state(a[i].yg, a[i].xdg));
    lo_y = std::min({lo_y, a[i].y0, a[i].yg});
    hi_y = std::max({hi_y, a[i].y0, a[i].yg});
    lo_x = std::min({lo_x, a[i].xd0, a[i].xdg});
    hi_x = std::max({hi_x, a[i].xd0, a[i].xdg});
    below += a[i].y0 < 0.8944;
  }
  // Spread over the whole box (uniform): about a quarter start below y = 0.8944.
  CHECK(lo_y < 0.81);
  CHECK(hi_y > 1.19);
  CHECK(lo_x < -0.95);
  CHECK(hi_x > 0.95);
  CHECK(below > 90);
  CHECK(below < 150);
  for (std::size_t i = 0; i < c.size(); ++i) {
    CHECK(c[i].y0 == a[i].y0);
    CHECK(c[i].xd0 == a[i].xd0);
    CHECK(c[i].yg == a[i].yg);
    CHECK(c[i].xdg == a[i].xdg);
  }
  CHECK(d[0].y0 != c[0].y0);
}

TEST_CASE("tasks: no two tasks share a drawn value", "[eval][tasks]") {
  // Each task has its own stream; overlapping streams would repeat values across tasks (the
  // evaluation's tasks would then not be independent draws).
  const auto a = draw_tasks(2000, 1);
  std::set<double> values;
  for (const Task& t : a)
    for (double v : {t.y0, t.xd0, t.yg, t.xdg}) values.insert(v);
  CHECK(values.size() == 4 * a.size());
}

TEST_CASE("table: percentages add up to 100 per column", "[eval][table]") {
  for (int a = 0; a <= 25; ++a)
    for (int b = 0; b <= 25; ++b)
      for (int c = 0; c <= 25; ++c) {
        if (a + b + c == 0) continue;
        int t[3];
        percent_tenths(a, b, c, t);
        REQUIRE(t[0] + t[1] + t[2] == 1000);
        for (int i = 0; i < 3; ++i) REQUIRE(std::abs(t[i] - 1000.0 * (i == 0 ? a : i == 1 ? b : c) / (a + b + c)) < 1.0);
      }
  CHECK(tenths_text(254) == "25.4");
  CHECK(tenths_text(1000) == "100.0");
  CHECK(tenths_text(5) == "0.5");

  // Counts chosen so that naive rounding would not add up (1/3 each, 1/7, ...).
  std::vector<CellStats> stats;
  const int counts[8][3] = {{1, 1, 1}, {1, 2, 4}, {3, 3, 1}, {0, 0, 7}, {2, 2, 2}, {5, 1, 1}, {1, 5, 1}, {333, 333, 334}};
  const auto cells = table1_cells();
  REQUIRE(cells.size() == 8);
  for (int i = 0; i < 8; ++i) {
    CellStats s;
    s.cell = cells[i];
    s.infeasible = counts[i][0];
    s.invalid = counts[i][1];
    s.valid = counts[i][2];
    s.tasks = s.infeasible + s.invalid + s.valid;
    s.mean_ms = 1.5;
    stats.push_back(s);
  }
  const std::string md = table1_markdown(stats, "test");
  const std::regex triplet(R"((\d+\.\d) / (\d+\.\d) / (\d+\.\d) \|)");
  int found = 0;
  for (auto it = std::sregex_iterator(md.begin(), md.end(), triplet); it != std::sregex_iterator(); ++it) {
    const double sum = std::stod((*it)[1]) + std::stod((*it)[2]) + std::stod((*it)[3]);
    CHECK(std::abs(sum - 100.0) < 1e-9);
    ++found;
  }
  CHECK(found == 8);  // our eight cells (the paper's entries end in ", s]", not "|")
  CHECK(md.find("3 steps, state objective") != std::string::npos);
  CHECK(md.find("[25.4 / 27.6 / 47.0, 0.29 s]") != std::string::npos);
}

namespace {
// Replays the closed loop's executed actions from s_0 in the simulator: it must land where the
// loop says it did (or fail at its last hop when it fell).
void check_loop_replays(const Task& t, const ClosedLoop& loop) {
  REQUIRE(int(loop.alpha.size()) == loop.hops);
  double y = t.y0, xd = t.xd0;
  for (int k = 0; k < loop.hops; ++k) {
    const sim::StepResult r = sim::step({}, y, xd, loop.alpha[std::size_t(k)], loop.dL[std::size_t(k)]);
    if (loop.outcome == LoopOutcome::fell && k + 1 == loop.hops) {
      CHECK(r.status == loop.fall_status);
      CHECK(r.status != sim::StepStatus::valid);
      return;
    }
    REQUIRE(r.status == sim::StepStatus::valid);
    y = r.y1;
    xd = r.xd1;
  }
  CHECK(y == loop.y);
  CHECK(xd == loop.xd);
  CHECK((loop.outcome == LoopOutcome::reached) == within_goal_tolerance(y, xd, t.yg, t.xdg));
}
}  // namespace

TEST_CASE("closed loop: reaches an easy goal at hop N, and the hops replay", "[eval][loop]") {
  const Task t{0, 1.05, 0.3, 1.08, 0.6};
  for (int n : {3, 4}) {
    const ClosedLoop loop = run_closed_loop(t, {n, PlannerObjective::state, true}, 0.01);
    CHECK(loop.outcome == LoopOutcome::reached);
    CHECK(loop.hops == n);  // due at hop N: no extra hops needed
    CHECK(loop.previous_plan_hops == 0);
    check_loop_replays(t, loop);
  }
}

TEST_CASE("closed loop: a start with no valid first action is given up at once", "[eval][loop]") {
  const Task t{0, 0.85, 0.0, 1.0, 0.0};  // barely above touchdown height, standing still
  const ClosedLoop loop = run_closed_loop(t, {3, PlannerObjective::none, true}, 0.01);
  CHECK(loop.outcome == LoopOutcome::gave_up);
  CHECK(loop.hops == 0);
}

TEST_CASE("closed loop: without margins the hopper can fall, with them it does not", "[eval][loop]") {
  // Found by evaluate --tasks 200 (seed 1, before the task-draw fix): the no-margin plan slips.
  const Task t{0, 1.1020381092719009, 0.70061425327292737, 0.83283461831424455, 0.51821928107520376};
  const ClosedLoop plain = run_closed_loop(t, {3, PlannerObjective::none, false}, 0.01);
  CHECK(plain.outcome == LoopOutcome::fell);
  check_loop_replays(t, plain);
  const ClosedLoop margin = run_closed_loop(t, {3, PlannerObjective::none, true}, 0.01);
  CHECK(margin.outcome != LoopOutcome::fell);
  check_loop_replays(t, margin);
}

TEST_CASE("closed loop: a failed replan falls back as the planner node does", "[eval][loop]") {
  // Table I tasks (seed 1) where a replan failed and the last plan's next action, executed
  // unchecked, slipped at the last hop (403: N3, no objective) or hit the ground at touchdown
  // (656: N3, state objective). The node executes that action only if its learned margin at
  // the true apex is >= epsilon, else its max-margin action.
  const struct {
    Task task;
    Cell cell;
  } cases[] = {
      {{403, 0.95707308339044161, -0.98344800762866691, 0.93524093970167999, -0.04201662056249833},
       {3, PlannerObjective::none, true}},
      {{656, 0.97120773856709552, -0.25931407051770594, 0.98824792996336797, -0.38258864751991362},
       {3, PlannerObjective::state, true}},
  };
  static PlannerNode<double, 4> node;  // its max-margin search, the reference for the fallback hops
  const Mlp<double, models::FailureMarginModel> margin;
  const double eps = 0.01;
  for (const auto& c : cases) {
    CAPTURE(c.task.id);
    const ClosedLoop loop = run_closed_loop(c.task, c.cell, eps);
    CHECK(loop.outcome != LoopOutcome::fell);
    CHECK(loop.previous_plan_hops + loop.max_margin_hops >= 1);  // the fallback was needed
    check_loop_replays(c.task, loop);
    // Every executed action that no plan of this loop made at its apex is either a previous
    // plan's action with margin >= eps at the true apex or the node's max-margin action.
    int fallback_hops = 0;
    double y = c.task.y0, xd = c.task.xd0;
    for (int k = 0; k < loop.hops; ++k) {
      const Eigen::Vector2d s(y, xd), a(loop.alpha[std::size_t(k)], loop.dL[std::size_t(k)]);
      const int left = k >= c.cell.horizon ? 1 : c.cell.horizon - k;
      const host::PlanRecord replan =
          host::plan_task<double>(left, cell_settings(c.cell, eps), y, xd, c.task.yg, c.task.xdg);
      if (replan.status != Status::solved) {
        ++fallback_hops;
        Eigen::Matrix<double, 1, 1> m;
        REQUIRE(margin.evaluate(Eigen::Vector4d(y, xd, a(0), a(1)), m) == Status::solved);
        const bool max_margin = (a - node.max_margin_action(s)).cwiseAbs().maxCoeff() == 0.0;
        CHECK((m(0) >= eps || max_margin));
      }
      const sim::StepResult r = sim::step({}, y, xd, a(0), a(1));
      y = r.y1;
      xd = r.xd1;
    }
    CHECK(fallback_hops == loop.previous_plan_hops + loop.max_margin_hops);
  }
}

TEST_CASE("closed loop: outcomes add up, and it runs only when asked", "[eval][loop]") {
  EvalConfig cfg;
  cfg.cells = {{4, PlannerObjective::none, true}};
  const auto tasks = draw_tasks(24, 5);
  const EvalRun on = run_evaluation(cfg, tasks);
  const CellStats st = on.stats(0)[0];
  CHECK(st.loop_run == 24);
  CHECK(st.loop_reached + st.loop_missed + st.loop_fell + st.loop_gave_up == 24);
  CHECK(st.loop_reached > 0);
  for (std::size_t i = 0; i < tasks.size(); ++i) check_loop_replays(tasks[i], on.results[i].loop);
  cfg.closed_loop = false;
  const EvalRun off = run_evaluation(cfg, tasks);
  CHECK(off.stats(0)[0].loop_run == 0);
}

TEST_CASE("ground truth: every feasible task is valid or lost for one cause, witnesses replay", "[eval][truth]") {
  EvalConfig cfg;
  cfg.cells = {{3, PlannerObjective::none, true}, {3, PlannerObjective::none, false}};
  const auto tasks = draw_tasks(16, 9);
  const EvalRun run = run_evaluation(cfg, tasks);
  for (const CellStats& st : run.stats(0)) {
    INFO(cell_name(st.cell));
    CHECK(st.truth_run == 16);
    CHECK(st.valid_and_feasible + st.lost_margin + st.lost_return_map + st.lost_local + st.lost_invalid ==
          st.truly_feasible);
    CHECK(st.valid_not_found == 0);  // the search starts from the planner's own plans
    if (!st.cell.margin) CHECK(st.lost_margin == 0);
  }
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const feasibility::Result* truth = run.truth_of(t, 3);
    REQUIRE(truth != nullptr);
    CHECK(run.truth_of(t, 4) == nullptr);  // only the cells' horizons
    if (truth->verdict != feasibility::Verdict::feasible) continue;
    double y = 0, xd = 0;
    CHECK(feasibility::rollout(robot::builtin_model(), tasks[t].y0, tasks[t].xd0, truth->alpha, truth->dL, y, xd));
    CHECK(within_goal_tolerance(y, xd, tasks[t].yg, tasks[t].xdg));
  }
  cfg.ground_truth = false;
  const EvalRun off = run_evaluation(cfg, tasks);
  CHECK(off.stats(0)[0].truth_run == 0);
  CHECK(off.truth_of(0, 3) == nullptr);
}

TEST_CASE("run: results do not depend on the thread count", "[eval][run]") {
  EvalConfig cfg;
  cfg.cells = {{3, PlannerObjective::none, true}, {3, PlannerObjective::none, false}};
  const auto tasks = draw_tasks(4, 3);
  cfg.threads = 1;
  const EvalRun a = run_evaluation(cfg, tasks);
  cfg.threads = 2;
  const EvalRun b = run_evaluation(cfg, tasks);
  REQUIRE(a.results.size() == 8);
  REQUIRE(b.results.size() == 8);
  for (std::size_t i = 0; i < a.results.size(); ++i) {
    CHECK(a.results[i].plan.status == b.results[i].plan.status);
    CHECK(a.results[i].plan.alpha == b.results[i].plan.alpha);
    CHECK(a.results[i].judgement.outcome == b.results[i].judgement.outcome);
    CHECK(a.results[i].loop.outcome == b.results[i].loop.outcome);
    CHECK(a.results[i].loop.alpha == b.results[i].loop.alpha);
  }
  const auto st = a.stats(0);
  REQUIRE(st.size() == 2);
  CHECK(st[0].tasks == 4);
  CHECK(st[0].infeasible + st[0].invalid + st[0].valid == 4);
}

#ifdef FMP_HAVE_IPOPT
TEST_CASE("ipopt: holds the running fixed point, meets the NLP constraints, agrees with the SQP", "[eval][ipopt]") {
  REQUIRE(ipopt_available());
  constexpr int N = 3;
  using Planner = FootstepPlanner<double, N>;
  using Nlp = Planner::Nlp;
  PlannerSettings<double> s;  // margin on, default epsilon, state objective
  const IpoptPlan ip = ipopt_plan(N, s, 1.05, 0.5, 1.05, 0.5);
  INFO("Ipopt: " << ip.ipopt_status);
  REQUIRE(ip.plan.status == Status::solved);
  REQUIRE(ip.plan.horizon == N);

  // The NLP constraints at Ipopt's point, through the unscaled evaluation.
  auto nlp = std::make_unique<Nlp>();
  nlp->s0 << 1.05, 0.5;
  nlp->goal << 1.05, 0.5;
  nlp->margin_on = true;
  nlp->epsilon = s.epsilon;
  nlp->objective = s.objective;
  Nlp::Vec x;
  for (int n = 0; n < N; ++n) {
    x(Nlp::action_index(n)) = ip.plan.alpha[n];
    x(Nlp::action_index(n) + 1) = ip.plan.dL[n];
    if (n + 1 == N) continue;  // s_N is the goal, not a variable
    x(Nlp::state_index(n + 1)) = ip.plan.y[n + 1];
    x(Nlp::state_index(n + 1) + 1) = ip.plan.xd[n + 1];
  }
  auto e = std::make_unique<NlpEvaluation<double, Nlp::NX, Nlp::NE, Nlp::NI>>();
  REQUIRE(nlp->evaluate_unscaled(x, *e));
  CHECK(e->cE.cwiseAbs().maxCoeff() <= 1e-6);
  CHECK(e->cI.minCoeff() >= -1e-6);
  const Nlp::Vec u = Nlp::to_scaled(x);
  CHECK(u.cwiseAbs().maxCoeff() <= 1 + 1e-6);
  CHECK(ip.plan.max_violation <= 1e-6);
  // Holding the fixed point: the states stay at it, the actions are the fixed point's.
  for (int n = 0; n <= N; ++n) {
    CHECK(ip.plan.y[n] == Approx(1.05).margin(1e-4));
    CHECK(ip.plan.xd[n] == Approx(0.5).margin(1e-4));
  }
  // The same task through the firmware SQP: same solution (unique: objective 0, P(s, a) = s).
  // A status disagreement is a finding: Ipopt solved this task, so the SQP must too.
  const host::PlanRecord sq = host::plan_task<double>(N, s, 1.05, 0.5, 1.05, 0.5);
  REQUIRE(sq.status == Status::solved);
  for (int n = 0; n < N; ++n) {
    CHECK(ip.plan.alpha[n] == Approx(sq.alpha[n]).margin(1e-4));
    CHECK(ip.plan.dL[n] == Approx(sq.dL[n]).margin(1e-4));
    CHECK(ip.plan.y[n + 1] == Approx(sq.y[n + 1]).margin(1e-4));
    CHECK(ip.plan.xd[n + 1] == Approx(sq.xd[n + 1]).margin(1e-4));
  }
  // Judged by the simulator: the learned models are close enough that the plan is valid.
  CHECK(judge(ip.plan, true, 1.05, 0.5).outcome == Outcome::valid);
}

TEST_CASE("ipopt: worker processes give the same results as one process", "[eval][ipopt][run]") {
  EvalConfig cfg;
  cfg.cells = {{3, PlannerObjective::none, false}};
  cfg.solvers = {SolverKind::sqp, SolverKind::ipopt};
  cfg.ipopt.max_iter = 200;  // bounded and deterministic
  const auto tasks = draw_tasks(3, 11);
  cfg.threads = 1;
  const EvalRun a = run_evaluation(cfg, tasks);
  cfg.threads = 2;  // processes (MUMPS is not thread-safe)
  const EvalRun b = run_evaluation(cfg, tasks);
  REQUIRE(a.results.size() == 6);
  REQUIRE(b.results.size() == 6);
  for (std::size_t i = 0; i < a.results.size(); ++i) {
    CHECK(a.results[i].solver_status == b.results[i].solver_status);
    CHECK(a.results[i].plan.alpha == b.results[i].plan.alpha);
    CHECK(a.results[i].plan.y == b.results[i].plan.y);
    CHECK(a.results[i].judgement.outcome == b.results[i].judgement.outcome);
    CHECK(a.results[i].judgement.replay_ok == b.results[i].judgement.replay_ok);
    // The closed loop (SQP only) survives the trip through the worker's file.
    CHECK(a.results[i].loop.outcome == b.results[i].loop.outcome);
    CHECK(a.results[i].loop.hops == b.results[i].loop.hops);
    CHECK(a.results[i].loop.dL == b.results[i].loop.dL);
    CHECK((a.results[i].loop.outcome == LoopOutcome::not_run) == (cfg.solvers[i % 2] == SolverKind::ipopt));
  }
}
#endif
