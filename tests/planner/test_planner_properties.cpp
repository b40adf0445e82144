// Properties of the planner (and so of its SQP and QP) over seeded random and adversarial
// inputs: non-finite and out-of-box states and goals, states on the box's edges, random valid
// settings, settings at their bounds, invalid settings, time budgets on a tick clock, cold
// plans and warm replans. Whatever the input:
//   - a status from the vocabulary is returned, and it is the plan's status;
//   - bad input is bad_input, bad settings are bad_settings, and nothing else is either;
//   - every action of the returned plan is inside the action box, and the plan is finite;
//   - with a time budget B on a clock that advances T per reading, the plan's solve_us is
//     below B + 4T: after the budget runs out no further iteration starts;
//   - a solved plan satisfies its dynamics, goal, margin rows and boxes (plan_checks.hpp);
//   - float and double agree on solved / infeasible wherever the task is not near-degenerate.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <limits>
#include <memory>

#include "fmp/planner_instances.hpp"
#include "fmp/margin_search.hpp"
#include "plan_checks.hpp"

using namespace fmp;
using fmp_test::check_plan;
using fmp_test::TickClock;

namespace {

// splitmix64: the same draws on every platform and standard library.
struct Draws {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * double(next() >> 11) * 0x1.0p-53; }
  int below(int n) { return int(next() % std::uint64_t(n)); }
};

template <typename S>
using V2 = Eigen::Matrix<S, 2, 1>;

// A state: inside the box (most), on its edges, outside it, NaN or infinite.
template <typename S>
V2<S> draw_state(Draws& r, bool& valid) {
  using Box = HopperBox<S>;
  V2<S> v(S(r.uniform(Box::y_min(), Box::y_max())), S(r.uniform(Box::xd_min(), Box::xd_max())));
  const int kind = r.below(12);
  const int c = r.below(2);
  const S lo = c == 0 ? Box::y_min() : Box::xd_min(), hi = c == 0 ? Box::y_max() : Box::xd_max();
  valid = true;
  if (kind == 0) {
    v(c) = std::numeric_limits<S>::quiet_NaN();
    valid = false;
  } else if (kind == 1) {
    v(c) = (r.below(2) ? S(1) : S(-1)) * std::numeric_limits<S>::infinity();
    valid = false;
  } else if (kind == 2) {  // outside by anything from a rounding error to far
    const S by = S(std::pow(10.0, r.uniform(-6, 1)));
    v(c) = r.below(2) ? hi + by * (hi - lo) : lo - by * (hi - lo);
    valid = false;
  } else if (kind == 3) {  // on an edge or a corner
    v(c) = r.below(2) ? hi : lo;
    if (r.below(2)) v(1 - c) = r.below(2) ? (c == 0 ? Box::xd_max() : Box::y_max()) : (c == 0 ? Box::xd_min() : Box::y_min());
  }
  return v;
}

// Settings: defaults, random valid ones, ones at their bounds, or one invalid field.
template <typename S>
PlannerSettings<S> draw_settings(Draws& r, bool& valid) {
  PlannerSettings<S> s;
  valid = true;
  const int kind = r.below(8);
  if (kind <= 1) return s;
  if (kind <= 4) {  // random valid
    s.margin_constraints = r.below(4) != 0;
    s.epsilon = S(r.uniform(-0.05, 0.1));
    s.objective = r.below(2) ? PlannerObjective::state : PlannerObjective::none;
    s.precheck_slack = r.below(4) ? S(r.uniform(0, 0.1)) : S(-1);
    s.restart_on_infeasible = r.below(2) != 0;
    s.restart_max_iter = 1 + r.below(60);
    s.replan_max_iter = 1 + r.below(30);
    s.sqp.max_iter = 1 + r.below(150);
    s.sqp.hessian = r.below(3) ? SqpHessian::exact : SqpHessian::bfgs;
    s.sqp.max_backtracks = 1 + r.below(40);
    s.sqp.stall_iters = r.below(8);
    s.sqp.armijo = S(r.uniform(1e-6, 0.4));
    s.sqp.penalty_init = S(std::pow(10.0, r.uniform(-3, 3)));
    s.sqp.bound_push = r.below(3) ? S(r.uniform(0, 0.1)) : S(0);
    return s;
  }
  if (kind <= 6) {  // at their bounds
    const int which = r.below(11);
    if (which == 0) s.epsilon = r.below(2) ? S(1) : S(-1);
    if (which == 1) s.sqp.max_iter = 1;
    if (which == 2) s.restart_max_iter = s.replan_max_iter = 1;
    if (which == 3) s.precheck_slack = S(0);
    if (which == 4) s.sqp.max_backtracks = 1;
    if (which == 5) s.sqp.penalty_init = s.sqp.penalty_max;
    if (which == 6) s.sqp.stall_iters = 0;
    if (which == 7) s.sqp.armijo = S(0.4999);
    if (which == 8) s.epsilon = S(0);
    if (which == 9) s.sqp.bound_push = S(0);
    if (which == 10) s.sqp.bound_push = S(0.4999);
    return s;
  }
  valid = false;  // one invalid field
  const S nan = std::numeric_limits<S>::quiet_NaN();
  switch (r.below(8)) {
    case 0: s.epsilon = nan; break;
    case 1: s.epsilon = S(1.5); break;
    case 2: s.sqp.max_iter = 0; break;
    case 3: s.sqp.armijo = S(0.5); break;
    case 4: s.sqp.tol_opt = S(0); break;
    case 5: s.sqp.penalty_init = s.sqp.penalty_max * S(2); break;
    case 6: s.sqp.bound_push = S(0.5); break;
    default: s.replan_max_iter = 0; break;
  }
  return s;
}

bool in_vocabulary(Status s) { return std::string(to_string(s)) != "unknown"; }

template <typename S, int N>
void check_properties(int trials, std::uint64_t seed) {
  using Box = HopperBox<S>;
  const S tol = sizeof(S) < sizeof(double) ? S(2e-3) : S(1e-6);
  auto planner = std::make_unique<FootstepPlanner<S, N>>();
  Draws r{seed};
  int solved = 0, infeasible = 0, limited = 0, bad_input = 0, bad_settings = 0;
  for (int t = 0; t < trials; ++t) {
    bool s0_ok = true, goal_ok = true, set_ok = true;
    const V2<S> s0 = draw_state<S>(r, s0_ok), goal = draw_state<S>(r, goal_ok);
    PlannerSettings<S> set = draw_settings<S>(r, set_ok);
    TickClock clock{0, 0};
    if (r.below(4) == 0) {  // a time budget of 1 us to 5 ms, 1 to 200 us per clock reading
      set.sqp.time_budget_us = std::uint64_t(1 + r.below(5000));
      clock.step = std::uint64_t(1 + r.below(200));
    }
    const bool warm = r.below(3) == 0;
    CAPTURE(t, s0(0), s0(1), goal(0), goal(1), set_ok, warm, set.sqp.time_budget_us, clock.step);
    const Status setup = planner->setup(set);
    CHECK(in_vocabulary(setup));
    CHECK((setup == Status::bad_settings) == !set_ok);
    if (setup != Status::solved) {  // a refused setup keeps the previous settings: start over
      ++bad_settings;
      planner = std::make_unique<FootstepPlanner<S, N>>();
      Plan<S, N> p;
      CHECK(planner->plan(s0, goal, p) == Status::bad_settings);  // never set up
      continue;
    }
    Plan<S, N> p;
    const Status st = warm ? planner->replan(s0, goal, p, clock) : planner->plan(s0, goal, p, clock);
    CAPTURE(to_string(st));
    CHECK(in_vocabulary(st));
    CHECK(p.status == st);
    CHECK((st == Status::bad_input) == !(s0_ok && goal_ok));
    CHECK(st != Status::bad_settings);
    for (int n = 0; n < N; ++n) {
      CHECK(p.actions(0, n) >= Box::alpha_min());
      CHECK(p.actions(0, n) <= Box::alpha_max());
      CHECK(p.actions(1, n) >= Box::dL_min());
      CHECK(p.actions(1, n) <= Box::dL_max());
    }
    CHECK(p.actions.allFinite());
    if (st != Status::bad_input) CHECK(p.states.allFinite());
    if (set.sqp.time_budget_us > 0) CHECK(p.solve_us < set.sqp.time_budget_us + 4 * clock.step);
    if (st == Status::solved) check_plan(p, set, s0, goal, tol);
    solved += st == Status::solved;
    infeasible += st == Status::infeasible;
    limited += st == Status::iteration_limit || st == Status::time_limit;
    bad_input += st == Status::bad_input;
  }
  // The draws reach every outcome (a generator that only ever produced bad input would pass
  // the checks above vacuously).
  CHECK(solved >= trials / 20);
  CHECK(infeasible >= trials / 20);
  CHECK(limited >= 1);
  CHECK(bad_input >= trials / 20);
  CHECK(bad_settings >= trials / 40);
}

}  // namespace

TEMPLATE_TEST_CASE("planner properties hold over random and adversarial inputs", "[planner][property]", double,
                   float) {
  check_properties<TestType, 3>(2000, 17);
}

// Float against double on the same in-box tasks, default settings. A task is near-degenerate,
// and its verdicts may differ, when the best first action's margin (a dense grid search with
// the double model) is within 0.01 of the pre-check's threshold or within 0.001 of epsilon,
// or an infeasible verdict's least-violation point misses epsilon by under 0.001; or when
// either precision stops on a limit rather than a verdict.
TEST_CASE("float and double agree on the verdict wherever the task is not near-degenerate", "[planner][property]") {
  using Box = HopperBox<double>;
  auto pd = std::make_unique<FootstepPlanner<double, 3>>();
  auto pf = std::make_unique<FootstepPlanner<float, 3>>();
  const PlannerSettings<double> sd;
  const PlannerSettings<float> sf;
  REQUIRE(pd->setup(sd) == Status::solved);
  REQUIRE(pf->setup(sf) == Status::solved);
  Mlp<double, models::FailureMarginModel> M;
  auto margin = [&M](const V2<double>& s, const V2<double>& a) {
    Mlp<double, models::FailureMarginModel>::Input in;
    Mlp<double, models::FailureMarginModel>::Output m;
    in << s(0), s(1), a(0), a(1);
    return M.evaluate(in, m) == Status::solved ? m(0) : -std::numeric_limits<double>::infinity();
  };
  Draws r{2024};
  int compared = 0, agreed = 0, degenerate = 0;
  for (int t = 0; t < 400; ++t) {
    const V2<double> s0(r.uniform(Box::y_min(), Box::y_max()), r.uniform(Box::xd_min(), Box::xd_max()));
    const V2<double> goal(r.uniform(Box::y_min(), Box::y_max()), r.uniform(Box::xd_min(), Box::xd_max()));
    Plan<double, 3> a;
    Plan<float, 3> b;
    const Status st_d = pd->plan(s0, goal, a);
    const Status st_f = pf->plan(s0.cast<float>(), goal.cast<float>(), b);
    double best = 0;
    static_cast<void>(max_margin_action_grid<double, Box, 49, 21, 5>(margin, s0, &best));
    const double threshold = sd.epsilon - sd.precheck_slack;
    const bool verdicts = (st_d == Status::solved || st_d == Status::infeasible) &&
                          (st_f == Status::solved || st_f == Status::infeasible);
    // Near-degenerate: the pre-check's verdict hangs on the grid, or the best first action's
    // margin is itself within 0.001 of eps, so the first step's feasible set is a sliver that
    // float's rounding of M (about 1e-4) can open or close.
    // Or an infeasible verdict whose least-violation point misses the margin rows by under 0.001:
    // the task is that close to feasible, and the rounding of either precision decides it.
    const bool near_feasible = (st_d == Status::infeasible && a.min_margin > sd.epsilon - 0.001) ||
                               (st_f == Status::infeasible && double(b.min_margin) > sd.epsilon - 0.001);
    const bool tight =
        std::abs(best - threshold) < 0.01 || std::abs(best - sd.epsilon) < 0.001 || near_feasible;
    if (!verdicts || tight) {
      ++degenerate;
      continue;
    }
    ++compared;
    agreed += st_d == st_f;
    if (st_d != st_f || std::getenv("FMP_PROPERTY_VERBOSE"))
      std::printf("task %d (%.4f %.4f) -> (%.4f %.4f): double %s (min margin %.4f, %d its), float %s (%.4f, %d its), best a0 margin %.4f\n",
                  t, s0(0), s0(1), goal(0), goal(1), to_string(st_d), a.min_margin, a.iterations, to_string(st_f),
                  double(b.min_margin), b.iterations, best);
  }
  std::printf("float vs double: %d of %d compared tasks agree (%d near-degenerate or limited)\n", agreed, compared,
              degenerate);
  CHECK(compared >= 300);
  CHECK(agreed == compared);
}
