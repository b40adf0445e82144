// The footstep planning NLP of spec §7 (paper §IV), solved by the fixed-memory SQP.
//
//   variables  x = [a_0, s_1, a_1, s_2, ..., s_{N-1}, a_{N-1}]  (a = (alpha, dL), s = (y, xd))
//   dynamics   P_{y,xd}(s_n, a_n) - s_{n+1} = 0,   n = 0..N-1     (learned return map P)
//   goal       GoalMode::exact (the default): s_N = s_goal. s_N is not a variable but the goal
//              itself, so the last dynamics row is P_{y,xd}(s_{N-1}, a_{N-1}) - s_goal = 0 (the
//              same problem with two variables and two equalities fewer).
//              GoalMode::box: s_N is a variable in the goal box |s_N - s_goal| <= tolerance
//              (PlannerSettings::goal_tolerance), intersected with the state box
//   margin     M(s_n, a_n) - eps >= 0,             n = 0..N-1     (learned failure margin; off-able)
//   boxes      s_1..s_N in the state box, a_n in the action box
//   objective  none, or sum_n (s_n - s_{n+1})' H (s_n - s_{n+1}),  H = diag of the robot's
//              objective weights (the paper's: diag(6.25, 0.25))
//
// Usage (no heap; the planner object holds all state, sizeof is a compile-time constant):
//   fmp::FootstepPlanner<double, 4> planner;             // committed models by default
//   fmp::PlannerSettings<double> settings;               // margin on, eps, objective
//   if (planner.setup(settings) != fmp::Status::solved) ...
//   fmp::Plan<double, 4> plan;
//   planner.plan({1.0, 0.2}, {1.1, 0.6}, plan);          // cold start (documented heuristic)
//   planner.replan({...}, {...}, plan);                  // warm start, shifted by one step
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "fmp/clock.hpp"
#include "fmp/deadline.hpp"
#include "fmp/linalg/symmetric_eigen.hpp"
#include "fmp/margin_search.hpp"
#include "fmp/mlp.hpp"
#include "fmp/models/failure_margin.hpp"
#include "fmp/models/return_map.hpp"
#include "fmp/robot.hpp"
#include "fmp/sqp.hpp"
#include "fmp/status.hpp"

namespace fmp {

// The robot's state-action box, from the robot data of the margin model's header
// (fmp/robot.hpp): the planner keeps to the box its models were trained in.
template <typename Scalar, class MModel = models::FailureMarginModel>
struct HopperBox {
  static constexpr Scalar y_min() noexcept { return Scalar(MModel::robot.y.lo); }
  static constexpr Scalar y_max() noexcept { return Scalar(MModel::robot.y.hi); }
  static constexpr Scalar xd_min() noexcept { return Scalar(MModel::robot.xd.lo); }
  static constexpr Scalar xd_max() noexcept { return Scalar(MModel::robot.xd.hi); }
  static constexpr Scalar alpha_min() noexcept { return Scalar(MModel::robot.alpha.lo); }
  static constexpr Scalar alpha_max() noexcept { return Scalar(MModel::robot.alpha.hi); }
  static constexpr Scalar dL_min() noexcept { return Scalar(MModel::robot.dL.lo); }
  static constexpr Scalar dL_max() noexcept { return Scalar(MModel::robot.dL.hi); }
  static bool contains_state(Scalar y, Scalar xd) noexcept {
    return y >= y_min() && y <= y_max() && xd >= xd_min() && xd <= xd_max();
  }
  static bool contains_action(Scalar alpha, Scalar dL) noexcept {
    return alpha >= alpha_min() && alpha <= alpha_max() && dL >= dL_min() && dL <= dL_max();
  }
};

enum class PlannerObjective : std::uint8_t { none = 0, state = 1 };

// How the plan's last apex s_N meets the goal: exactly, or anywhere in a box around it (a
// compile-time choice, because it changes the NLP's size).
enum class GoalMode : std::uint8_t { exact = 0, box = 1 };

namespace planner_detail {
// Whether a model's robot data is a compile-time constant (a generated header's), so that a
// mismatch between P's and M's robots can be refused by the compiler rather than at setup.
template <class Model, class = void>
struct ConstantRobot : std::false_type {};
template <class Model>
struct ConstantRobot<Model, std::void_t<std::integral_constant<std::uint64_t, Model::robot.hash>>>
    : std::true_type {};
template <class PModel, class MModel>
constexpr bool robots_may_match() noexcept {
  if constexpr (ConstantRobot<PModel>::value && ConstantRobot<MModel>::value)
    return same_robot(PModel::robot, MModel::robot);
  else
    return true;
}

// A margin model's calibrated threshold (its header's planner_epsilon), or 0.01 for a model
// exported without one.
template <class MModel, class = void>
struct DefaultEpsilon {
  static constexpr double value = 0.01;
};
template <class MModel>
struct DefaultEpsilon<MModel, std::void_t<decltype(MModel::planner_epsilon)>> {
  static constexpr double value = MModel::planner_epsilon;
};
}  // namespace planner_detail

template <typename Scalar>
struct PlannerSettings {
  // Why each default is what it is, with the measurements: docs/design-notes.md, "Planner
  // settings: the measured trade-offs".
  bool margin_constraints = true;
  // Margin rows M(s_n, a_n) >= epsilon. The default is the threshold calibrated on held-out
  // plans when the committed margin model was trained (its header's planner_epsilon).
  Scalar epsilon = Scalar(planner_detail::DefaultEpsilon<models::FailureMarginModel>::value);
  PlannerObjective objective = PlannerObjective::state;
  SqpSettings<Scalar> sqp = default_sqp();
  // Margin constraints only: when the largest first-step margin of a grid search of the action
  // box (fmp/margin_search.hpp; the start's own a_0 is tried first) is below epsilon -
  // precheck_slack, the task is declared infeasible at once. Negative: no pre-check.
  Scalar precheck_slack = Scalar(0.02);
  // Cold solves with margin constraints: after an infeasible verdict, solve once more from
  // FootstepPlanner::restart_guess within what is left of the time budget.
  bool restart_on_infeasible = true;
  // The same restart after a cold solve that ends at its iteration cap (margin constraints on).
  bool restart_on_iteration_limit = true;
  // The merit weights of the restart. The first solve uses sqp.penalty (per row by default);
  // the restart, a second chance, takes another path with the other rule. On Table I's 1000
  // tasks (seed 1) per-row weights in both solves gained 5 valid plans in the margin cells
  // and lost one (N4, state), which one weight in the restart keeps; seeds 2 and 3: +1, +4.
  // (Beside the flags: it fits in their padding.)
  SqpPenalty restart_penalty = SqpPenalty::monotone;
  // Iteration cap of the restart (at most sqp.max_iter); one that does not solve keeps the
  // first verdict, so the restart only ever adds solved plans.
  int restart_max_iter = 50;
  // Iteration cap of a warm replan (at most sqp.max_iter); one that does not solve within it,
  // or is declared infeasible, is solved again from the cold guess.
  int replan_max_iter = 20;
  // GoalMode::box planners only (which require both entries > 0; exact planners require 0):
  // the plan's last apex may end anywhere within goal +- goal_tolerance (y, xd). A task whose
  // goal is reachable only approximately is then planned rather than declared infeasible.
  Scalar goal_tolerance_y = Scalar(0), goal_tolerance_xd = Scalar(0);
  // GoalMode::box: plan to the exact goal first, and to the box only when that is declared
  // infeasible (not when the pre-check finds no safe first action: the box cannot help then).
  // A box plan ends at the box's edge nearest to what is reachable, where the return map's
  // error then lands the true apex outside it about half the time; the exact goal first keeps
  // that to the tasks that need it.
  bool exact_goal_first = true;
  // Cold starts: damped Newton steps per hop on the learned return map, from the heuristic's
  // action towards the one that reaches the heuristic's next state (0: the heuristic alone).
  // Two cut the SQP iterations of solved cold plans by 16 % (double) and 35 % (float), but
  // move Table I's verdicts task by task; not the default yet (docs/design-notes.md).
  int cold_start_newton_steps = 0;

  static SqpSettings<Scalar> default_sqp() {
    SqpSettings<Scalar> s;
    s.hessian = SqpHessian::exact;  // the nets' second derivatives are cheap (FootstepNlp::hessian)
    s.max_iter = 100;
    s.tol_infeasible = Scalar(1e-3);  // infeasibility verdicts sooner (SQP defaults: 1e-6, 6)
    s.stall_iters = 4;
    s.bound_push = Scalar(0);  // the cold guess is already a heuristic inside the box
    // Per-row merit weights even with the exact Hessian: on Table I they solve more cold
    // plans than one weight (the restart uses the other rule: restart_penalty).
    s.penalty = SqpPenalty::per_row;
    // Float: the networks' rounding noise keeps the scaled stationarity near sqrt(eps).
    if (sizeof(Scalar) < sizeof(double)) {
      s.tol_opt = Scalar(1e-3);
      s.max_iter = 200;
    }
    return s;
  }
};

template <typename Scalar>
Status validate(const PlannerSettings<Scalar>& s) {
  if (!std::isfinite(s.epsilon) || s.epsilon < Scalar(-1) || s.epsilon > Scalar(1)) return Status::bad_settings;
  if (s.objective != PlannerObjective::none && s.objective != PlannerObjective::state) return Status::bad_settings;
  if (!(s.precheck_slack == s.precheck_slack)) return Status::bad_settings;  // NaN
  if (s.restart_max_iter < 1 || s.replan_max_iter < 1) return Status::bad_settings;
  if (s.restart_penalty != SqpPenalty::monotone && s.restart_penalty != SqpPenalty::per_row) return Status::bad_settings;
  if (s.cold_start_newton_steps < 0 || s.cold_start_newton_steps > 8) return Status::bad_settings;
  if (!(s.goal_tolerance_y >= Scalar(0) && s.goal_tolerance_y <= Scalar(1))) return Status::bad_settings;
  if (!(s.goal_tolerance_xd >= Scalar(0) && s.goal_tolerance_xd <= Scalar(1))) return Status::bad_settings;
  return validate(s.sqp);
}

template <typename Scalar, int N>
struct Plan {
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  Status status = Status::bad_input;
  Eigen::Matrix<Scalar, 2, N + 1> states = Eigen::Matrix<Scalar, 2, N + 1>::Zero();  // (y, xd) of s_0..s_N
  Eigen::Matrix<Scalar, 2, N> actions = Eigen::Matrix<Scalar, 2, N>::Zero();         // (alpha, dL) of a_0..a_{N-1}
  Eigen::Matrix<Scalar, 1, N + 1> apex_x = Eigen::Matrix<Scalar, 1, N + 1>::Zero();  // x_0 = 0, x_{n+1} = x_n + dx_n
  Eigen::Matrix<Scalar, 1, N> footsteps = Eigen::Matrix<Scalar, 1, N>::Zero();       // foot x at touchdown n
  Eigen::Matrix<Scalar, 1, N> margins = Eigen::Matrix<Scalar, 1, N>::Zero();         // M(s_n, a_n)
  Scalar min_margin = Scalar(0);
  Scalar max_violation = Scalar(0);
  Scalar objective = Scalar(0);
  int iterations = 0;        // SQP iterations, all attempts (a replan's cold fallback included)
  std::uint64_t solve_us = 0;
  // The first action is inside the action box and its learned margin M(s_0, a_0) is finite and
  // >= epsilon. Set for every status: with time_limit the plan is the last accepted iterate
  // (an anytime result), and this says whether its first action may be used.
  bool first_action_safe = false;
  // GoalMode::box: the plan's last attempt planned to the goal box rather than to the goal
  // (its end is states.col(N)).
  bool goal_relaxed = false;
};

// The NLP in the SQP's problem concept (fmp/sqp/types.hpp).
template <typename S, int N, class PModel, class MModel, GoalMode Goal = GoalMode::exact>
struct FootstepNlp {
  static_assert(N >= 1, "horizon must be at least one step");
  static_assert(PModel::inputs == 4 && PModel::outputs == 3, "P maps (y, xd, alpha, dL) to (dx, y', xd')");
  static_assert(MModel::inputs == 4 && MModel::outputs == 1, "M maps (y, xd, alpha, dL) to a margin");
  using Scalar = S;
  static constexpr bool goal_box = Goal == GoalMode::box;
  static constexpr int NX = 4 * N - 2 + (goal_box ? 2 : 0), NE = 2 * N, NI = N;
  using Vec = Eigen::Matrix<S, NX, 1>;
  using Vec2 = Eigen::Matrix<S, 2, 1>;
  using Box = HopperBox<S, MModel>;

  Mlp<S, PModel> P;
  Mlp<S, MModel> M;
  Vec2 s0 = Vec2::Zero(), goal = Vec2::Zero();
  bool margin_on = true;
  S epsilon = S(planner_detail::DefaultEpsilon<MModel>::value);  // setup() sets PlannerSettings::epsilon
  PlannerObjective objective = PlannerObjective::state;
  S hessian_floor = S(1e-3);  // smallest curvature the exact-Hessian model keeps (scaled units)
  Vec2 goal_tolerance = Vec2::Zero();  // GoalMode::box: s_N within goal +- goal_tolerance

  static constexpr int action_index(int n) { return 4 * n; }     // a_n
  // s_n, 1 <= n <= N - 1, and n = N with GoalMode::box
  static constexpr int state_index(int n) { return 4 * n - 2; }
  // Whether s_n is a variable (s_0 is data; so is s_N = goal with GoalMode::exact).
  static constexpr bool state_is_variable(int n) { return n > 0 && (n < N || goal_box); }

  // The SQP works on scaled variables u in [-1, 1]^NX, x = center + radius .* u: every
  // variable then spans the same range, which keeps the quasi-Newton Hessian and the QPs
  // well conditioned. (The box of spec §2 is the scaling.)
  static Vec center() {
    Vec c;
    for (int n = 0; n < N; ++n) {
      c.template segment<2>(action_index(n)) << S(0.5) * (Box::alpha_min() + Box::alpha_max()),
          S(0.5) * (Box::dL_min() + Box::dL_max());
      if (state_is_variable(n + 1))
        c.template segment<2>(state_index(n + 1)) << S(0.5) * (Box::y_min() + Box::y_max()),
            S(0.5) * (Box::xd_min() + Box::xd_max());
    }
    return c;
  }
  static Vec radius() {
    Vec r;
    for (int n = 0; n < N; ++n) {
      r.template segment<2>(action_index(n)) << S(0.5) * (Box::alpha_max() - Box::alpha_min()),
          S(0.5) * (Box::dL_max() - Box::dL_min());
      if (state_is_variable(n + 1))
        r.template segment<2>(state_index(n + 1)) << S(0.5) * (Box::y_max() - Box::y_min()),
            S(0.5) * (Box::xd_max() - Box::xd_min());
    }
    return r;
  }
  static Vec to_scaled(const Vec& x) { return (x - center()).cwiseQuotient(radius()); }
  static Vec from_scaled(const Vec& u) { return center() + radius().cwiseProduct(u); }

  void bounds(Vec& ul, Vec& uu) const {
    ul.setConstant(S(-1));
    uu.setConstant(S(1));
    if constexpr (goal_box) {
      // s_N keeps the state box's scaling; its bounds are the goal box within the state box.
      const Vec2 lo = (goal - goal_tolerance).cwiseMax(Vec2(Box::y_min(), Box::xd_min()));
      const Vec2 hi = (goal + goal_tolerance).cwiseMin(Vec2(Box::y_max(), Box::xd_max()));
      const int k = state_index(N);
      const Vec c = center(), r = radius();
      for (int i = 0; i < 2; ++i) {
        ul(k + i) = (lo(i) - c(k + i)) / r(k + i);
        uu(k + i) = (hi(i) - c(k + i)) / r(k + i);
      }
    }
  }
  // s_n of a plan x: s_0 is data, and so is s_N = goal with GoalMode::exact.
  Vec2 state(const Vec& x, int n) const {
    return n == 0 ? s0 : !state_is_variable(n) ? goal : Vec2(x.template segment<2>(state_index(n)));
  }

  using Eval = NlpEvaluation<S, NX, NE, NI>;
  using MultE = Eigen::Matrix<S, NE, 1>;
  using MultI = Eigen::Matrix<S, NI, 1>;
  using Hess = Eigen::Matrix<S, NX, NX>;

  // Evaluation in scaled variables: the chain rule scales Jacobian and gradient columns.
  bool evaluate(const Vec& u, Eval& e) const {
    if (!pass<Pass::jacobians>(from_scaled(u), e, nullptr, nullptr, nullptr)) return false;
    scale_derivatives(e);
    return true;
  }
  // f, c_E and c_I only (forward passes of the nets): what a line-search trial needs.
  bool evaluate_values(const Vec& u, Eval& e) const {
    return pass<Pass::values>(from_scaled(u), e, nullptr, nullptr, nullptr);
  }
  // evaluate() and hessian() in one pass over the nets (each net is run once, for its value,
  // Jacobian and curvature together).
  bool evaluate_with_hessian(const Vec& u, const MultE& lambda_E, const MultI& lambda_I, Eval& e, Hess& H) const {
    if (!pass<Pass::hessian>(from_scaled(u), e, &lambda_E, &lambda_I, &H)) return false;
    scale_derivatives(e);
    return true;
  }

  // Lagrangian Hessian for SqpHessian::exact, in scaled variables. Per step n, the nets'
  // curvature in (s_n, a_n), weighted by the multipliers of the rows that use them, is
  // projected onto {eigenvalues >= hessian_floor} (a 4 x 4 eigendecomposition; the model need
  // not be convex, the QP must be); the objective's curvature is added exactly (it is convex).
  bool hessian(const Vec& u, const MultE& lambda_E, const MultI& lambda_I, Hess& H) const {
    Eval e;
    return pass<Pass::hessian>(from_scaled(u), e, &lambda_E, &lambda_I, &H);
  }

  // The same in the unscaled variables x (Jacobians and gradient with respect to x).
  bool evaluate_unscaled(const Vec& x, Eval& e) const {
    return pass<Pass::jacobians>(x, e, nullptr, nullptr, nullptr);
  }

  // What a complete pass with derivatives computed per step besides the constraints: the
  // apex advance dx_n = P_dx(s_n, a_n), the margin M(s_n, a_n) (when margin_on), at the
  // unscaled x. The planner's result reads them at its solution instead of running the nets
  // again (4 + 4 forward passes, ~3 % of a Cortex-M7 plan, and what a plan cut short by its
  // deadline has no time for). Written by the const evaluations: a cache owned by this
  // object, not shared state.
  struct StepOutputs {
    // NaN until a pass has evaluated every step (one can stop at a failed net): no plan
    // compares equal then.
    Vec x = Vec::Constant(std::numeric_limits<S>::quiet_NaN());
    Eigen::Matrix<S, 1, N> dx = Eigen::Matrix<S, 1, N>::Zero();
    Eigen::Matrix<S, 1, N> margin = Eigen::Matrix<S, 1, N>::Zero();
  };
  // The outputs at x if the last complete pass with derivatives was at x, else nullptr. Only
  // those passes are kept: an accepted iterate then keeps its outputs through the values-only
  // line-search trials after it.
  const StepOutputs* outputs_at(const Vec& x) const { return last_.x == x ? &last_ : nullptr; }

  // The SQP's deadline for one solve (sqp_detail::watches_deadline): each pass checks it
  // before every network evaluation and stops when it has passed, so the budget holds to one
  // network evaluation rather than one pass over all of them.
  void watch_deadline(const Deadline* d) const { deadline_ = d; }
  bool evaluation_cut() const { return cut_; }

 private:
  enum class Pass { values, jacobians, hessian };

  void scale_derivatives(Eval& e) const {
    const Vec r = radius();
    e.grad = e.grad.cwiseProduct(r);
    e.JE = e.JE * r.asDiagonal();
    e.JI = e.JI * r.asDiagonal();
  }

  mutable StepOutputs last_{};
  mutable const Deadline* deadline_ = nullptr;
  mutable bool cut_ = false;

  bool past_deadline() const {
    if (deadline_ == nullptr || !deadline_->passed()) return false;
    cut_ = true;
    return true;
  }

  // One pass over the steps at the unscaled x: values always; unscaled Jacobians and
  // gradient unless mode is values; and for mode hessian, H in scaled variables.
  template <Pass mode>
  bool pass(const Vec& x, Eval& e, const MultE* lambda_E, const MultI* lambda_I, Hess* H) const {
    constexpr bool derivatives = mode != Pass::values;
    constexpr bool curvature = mode == Pass::hessian;
    cut_ = false;
    if (derivatives) last_.x.setConstant(std::numeric_limits<S>::quiet_NaN());  // valid once complete
    e.f = S(0);
    if (derivatives) {
      e.JE.setZero();
      e.JI.setZero();
      e.grad.setZero();
    }
    const Vec r = radius();
    if (curvature) H->setZero();
    typename Mlp<S, PModel>::Input in;
    typename Mlp<S, PModel>::Output p, wp = Mlp<S, PModel>::Output::Zero();
    typename Mlp<S, PModel>::Jacobian Jp;
    typename Mlp<S, MModel>::Output m, wm = Mlp<S, MModel>::Output::Zero();
    typename Mlp<S, MModel>::Jacobian Jm;
    Eigen::Matrix<S, 4, 4> Hp, Hm, W;
    for (int n = 0; n < N; ++n) {
      const Vec2 sn = state(x, n);
      const Vec2 next = state(x, n + 1);  // the goal for n = N - 1
      in << sn(0), sn(1), x(action_index(n)), x(action_index(n) + 1);
      // A net whose rows all have zero multipliers adds no curvature: its Jacobian alone
      // (reverse mode) is about 40 % cheaper than the Hessian pass (e.g. an inactive margin
      // row, or every row at a cold start's iteration 0).
      Status ps;
      if constexpr (curvature) wp << S(0), -(*lambda_E)(2 * n), -(*lambda_E)(2 * n + 1);
      const bool p_curvature = curvature && !wp.isZero(S(0));
      if (past_deadline()) return false;
      // At n = 0, s_0 is data: only a_0 (the last two inputs) needs derivatives.
      if (p_curvature && n == 0) {
        ps = P.template evaluate_trailing<2>(in, p, Jp, wp, Hp);
      } else if (p_curvature) {
        ps = P.evaluate(in, p, Jp, wp, Hp);
      } else if constexpr (derivatives) {
        ps = P.evaluate(in, p, Jp);
      } else {
        ps = P.evaluate(in, p);
      }
      if (ps != Status::solved) return false;
      if (derivatives) last_.dx(n) = p(0);
      // Dynamics rows 2n, 2n+1: (y', xd') - s_{n+1}.
      e.cE.template segment<2>(2 * n) = p.template tail<2>() - next;
      if (derivatives) {
        if (n > 0) e.JE.template block<2, 2>(2 * n, state_index(n)) = Jp.template block<2, 2>(1, 0);
        e.JE.template block<2, 2>(2 * n, action_index(n)) = Jp.template block<2, 2>(1, 2);
        if (state_is_variable(n + 1))
          e.JE.template block<2, 2>(2 * n, state_index(n + 1)) = -Eigen::Matrix<S, 2, 2>::Identity();
      }
      if (curvature) {
        if (p_curvature) W = Hp;
        else W.setZero();
      }
      if (margin_on) {
        Status ms;
        if constexpr (curvature) wm << -(*lambda_I)(n);
        if (past_deadline()) return false;
        if (curvature && wm(0) != S(0)) {
          ms = n == 0 ? M.template evaluate_trailing<2>(in, m, Jm, wm, Hm) : M.evaluate(in, m, Jm, wm, Hm);
          W += Hm;
        } else if constexpr (derivatives) {
          ms = M.evaluate(in, m, Jm);
        } else {
          ms = M.evaluate(in, m);
        }
        if (ms != Status::solved) return false;
        if (derivatives) last_.margin(n) = m(0);
        e.cI(n) = m(0) - epsilon;
        if (derivatives) {
          if (n > 0) e.JI.template block<1, 2>(n, state_index(n)) = Jm.template block<1, 2>(0, 0);
          e.JI.template block<1, 2>(n, action_index(n)) = Jm.template block<1, 2>(0, 2);
        }
      } else {
        e.cI(n) = S(1);  // switched off: a constant, always satisfied row
      }
      if (objective == PlannerObjective::state) {
        const Vec2 d = sn - next;
        const Vec2 Hd(S(MModel::robot.objective_y) * d(0), S(MModel::robot.objective_xd) * d(1));
        e.f += d.dot(Hd);
        if (derivatives) {
          if (n > 0) e.grad.template segment<2>(state_index(n)) += S(2) * Hd;
          if (state_is_variable(n + 1)) e.grad.template segment<2>(state_index(n + 1)) -= S(2) * Hd;
        }
      }
      if constexpr (curvature) {
        if (!add_step_curvature(n, r, W, *H)) return false;
      }
    }
    if constexpr (curvature) add_objective_curvature(r, *H);
    if (derivatives) last_.x = x;
    if (!e.cE.allFinite() || !e.cI.allFinite() || !std::isfinite(e.f)) return false;
    return !curvature || H->allFinite();
  }

  // Step n's net curvature W (in the unscaled (s_n, a_n)), scaled and floored, into H.
  bool add_step_curvature(int n, const Vec& r, Eigen::Matrix<S, 4, 4>& W, Hess& H) const {
    // Variables of this step: s_n (absent for n = 0) then a_n, in scaled units.
    const int k0 = n == 0 ? action_index(0) : state_index(n);
    Eigen::Matrix<S, 4, 1> rs;
    rs << (n == 0 ? S(0) : r(state_index(n))), (n == 0 ? S(0) : r(state_index(n) + 1)), r(action_index(n)),
        r(action_index(n) + 1);
    W = rs.asDiagonal() * W * rs.asDiagonal();
    if (!W.allFinite()) return false;
    if (n > 0) {
      Eigen::Matrix<S, 4, 1> ev;
      Eigen::Matrix<S, 4, 4> V;
      symmetric_eigen<S, 4>(W, ev, V);  // unconverged is still fine: V ev V' stays PD
      ev = ev.cwiseMax(hessian_floor);
      H.template block<4, 4>(k0, k0) += V * ev.asDiagonal() * V.transpose();
    } else {
      Eigen::Matrix<S, 2, 1> ev;
      Eigen::Matrix<S, 2, 2> V;
      symmetric_eigen<S, 2>(W.template block<2, 2>(2, 2), ev, V);
      ev = ev.cwiseMax(hessian_floor);
      H.template block<2, 2>(k0, k0) += V * ev.asDiagonal() * V.transpose();
    }
    return true;
  }

  // f = sum_n (s_n - s_{n+1})' Q (s_n - s_{n+1}), Q = the robot's objective weights; s_0 is data, and so
  // is s_N with GoalMode::exact. With GoalMode::box, s_N enters no net: its curvature is the
  // objective's plus the floor, which keeps H positive definite without an objective.
  void add_objective_curvature(const Vec& r, Hess& H) const {
    if constexpr (goal_box) {
      H(state_index(N), state_index(N)) += hessian_floor;
      H(state_index(N) + 1, state_index(N) + 1) += hessian_floor;
    }
    if (objective != PlannerObjective::state) return;
    const S q[2] = {S(MModel::robot.objective_y), S(MModel::robot.objective_xd)};
    for (int n = 0; n < N; ++n) {
      for (int c = 0; c < 2; ++c) {
        const int i = state_index(n) + c, j = state_index(n + 1) + c;
        if (state_is_variable(n + 1)) H(j, j) += S(2) * q[c] * r(j) * r(j);
        if (n > 0) H(i, i) += S(2) * q[c] * r(i) * r(i);
        if (n > 0 && state_is_variable(n + 1)) {
          H(i, j) -= S(2) * q[c] * r(i) * r(j);
          H(j, i) -= S(2) * q[c] * r(i) * r(j);
        }
      }
    }
  }
};

// The planner: set up once, plan many times. All mutable state lives in this object.
template <typename Scalar, int N, class PModel = models::ReturnMapModel,
          class MModel = models::FailureMarginModel, GoalMode Goal = GoalMode::exact>
class FootstepPlanner {
 public:
  using Nlp = FootstepNlp<Scalar, N, PModel, MModel, Goal>;
  using Solver = SqpSolver<Nlp>;
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  using PlanType = Plan<Scalar, N>;
  using Box = HopperBox<Scalar, MModel>;
  static constexpr int horizon = N;
  static constexpr GoalMode goal_mode = Goal;
  static_assert(planner_detail::robots_may_match<PModel, MModel>(),
                "P and M were trained for different robots (their headers' robot.hash differ)");

  Status setup(const PlannerSettings<Scalar>& settings) {
    const Status s = validate(settings);
    if (s != Status::solved) return s;
    // Models whose robot data is filled at run time are matched here instead.
    if (!same_robot(PModel::robot, MModel::robot)) return Status::bad_settings;
    // A tolerance means a goal box: an exact planner given one (or a box planner none) would
    // silently plan something other than what was asked.
    const bool has_tolerance = settings.goal_tolerance_y > Scalar(0) || settings.goal_tolerance_xd > Scalar(0);
    const bool full_tolerance = settings.goal_tolerance_y > Scalar(0) && settings.goal_tolerance_xd > Scalar(0);
    if (Nlp::goal_box ? !full_tolerance : has_tolerance) return Status::bad_settings;
    settings_ = settings;
    nlp_.margin_on = settings.margin_constraints;
    nlp_.epsilon = settings.epsilon;
    nlp_.objective = settings.objective;
    ready_ = true;
    has_previous_ = false;
    return Status::solved;
  }
  const PlannerSettings<Scalar>& settings() const { return settings_; }

  // Cold start from the documented heuristic (initial_guess).
  template <class Clock = NullClock>
  Status plan(const Vec2& s0, const Vec2& goal, PlanType& out, const Clock& clock = Clock{}) {
    return run(s0, goal, false, out, ClockRef::to(clock));
  }
  // Receding horizon: warm start from the previous solution shifted by one step (its second
  // action becomes the first, and the last step is repeated); cold start if there is none, or if
  // the warm start does not solve (PlannerSettings::replan_max_iter).
  template <class Clock = NullClock>
  Status replan(const Vec2& s0, const Vec2& goal, PlanType& out, const Clock& clock = Clock{}) {
    return run(s0, goal, has_previous_, out, ClockRef::to(clock));
  }

  // The cold-start guess: states on the straight line from s_0 to the goal, and per step the
  // neutral action of a Raibert-style rule, alpha = 0.38 * mean speed (the running fixed point
  // of spec §5 has alpha = 0.189 at xd = 0.5) and dL = 0.034 (its energy make-up) plus the
  // height change asked of the step. It is a guess, not a solution: dynamics are not met.
  static typename Nlp::Vec initial_guess(const Vec2& s0, const Vec2& goal) {
    typename Nlp::Vec x;
    Vec2 prev = s0;
    for (int n = 0; n < N; ++n) {
      const Scalar t = Scalar(n + 1) / Scalar(N);
      const Vec2 next = s0 + t * (goal - s0);
      const Scalar alpha = clamp(Scalar(0.38) * Scalar(0.5) * (prev(1) + next(1)), Box::alpha_min(), Box::alpha_max());
      const Scalar dL = clamp(Scalar(0.034) + Scalar(0.5) * (next(0) - prev(0)), Box::dL_min(), Box::dL_max());
      x.template segment<2>(Nlp::action_index(n)) << alpha, dL;
      if (Nlp::state_is_variable(n + 1)) x.template segment<2>(Nlp::state_index(n + 1)) = next;  // s_N: the goal
      prev = next;
    }
    return x;
  }

  // The cold guess the solver starts from: initial_guess with each action moved by
  // PlannerSettings::cold_start_newton_steps Newton steps on P(s_n, a) = s_{n+1} (the guess's
  // states), kept in the action box. The dynamics rows then start nearly met, which the SQP
  // would otherwise spend its first iterations on.
  typename Nlp::Vec cold_guess(const Vec2& s0, const Vec2& goal) const {
    typename Nlp::Vec x = initial_guess(s0, goal);
    Vec2 s = s0;
    for (int n = 0; n < N; ++n) {
      const Vec2 target = Nlp::state_is_variable(n + 1) ? Vec2(x.template segment<2>(Nlp::state_index(n + 1))) : goal;
      Vec2 a = x.template segment<2>(Nlp::action_index(n));
      for (int k = 0; k < settings_.cold_start_newton_steps; ++k) {
        typename Mlp<Scalar, PModel>::Input in;
        typename Mlp<Scalar, PModel>::Output p;
        typename Mlp<Scalar, PModel>::Jacobian J;
        in << s(0), s(1), a(0), a(1);
        if (nlp_.P.evaluate(in, p, J) != Status::solved) break;
        const Vec2 r(p(1) - target(0), p(2) - target(1));
        // d(y', xd')/d(alpha, dL): a 2 x 2 solve by Cramer's rule; a near-singular one ends it.
        const Scalar a11 = J(1, 2), a12 = J(1, 3), a21 = J(2, 2), a22 = J(2, 3);
        const Scalar det = a11 * a22 - a12 * a21;
        const Scalar scale = std::abs(a11 * a22) + std::abs(a12 * a21);
        if (!(std::abs(det) > Scalar(1e-3) * scale)) break;
        Vec2 step((a22 * r(0) - a12 * r(1)) / det, (a11 * r(1) - a21 * r(0)) / det);
        // At most a quarter of the action box per step: the guess's next state may be out of
        // reach, and a full step towards it lands on the box's edge.
        const Scalar reach = std::max(std::abs(step(0)) / (Box::alpha_max() - Box::alpha_min()),
                                      std::abs(step(1)) / (Box::dL_max() - Box::dL_min()));
        if (reach > Scalar(0.25)) step *= Scalar(0.25) / reach;
        a(0) = clamp(a(0) - step(0), Box::alpha_min(), Box::alpha_max());
        a(1) = clamp(a(1) - step(1), Box::dL_min(), Box::dL_max());
      }
      x.template segment<2>(Nlp::action_index(n)) = a;
      s = target;
    }
    return x;
  }

  // The restart guess: a_0 = the largest-margin first action, s_1 = P(s_0, a_0) (clamped to
  // the box), the later states on the line from s_1 to the goal, the heuristic's actions.
  typename Nlp::Vec restart_guess(const Vec2& s0, const Vec2& goal, const Vec2& a0) const {
    typename Nlp::Vec x = initial_guess(s0, goal);
    x.template segment<2>(Nlp::action_index(0)) = a0;
    if constexpr (N > 1) {  // N = 1: s_1 is the goal, a_0 is all there is
      typename Mlp<Scalar, PModel>::Input in;
      typename Mlp<Scalar, PModel>::Output p;
      in << s0(0), s0(1), a0(0), a0(1);
      Vec2 s1 = x.template segment<2>(Nlp::state_index(1));
      if (nlp_.P.evaluate(in, p) == Status::solved)
        s1 << clamp(p(1), Box::y_min(), Box::y_max()), clamp(p(2), Box::xd_min(), Box::xd_max());
      for (int n = 1; n < N; ++n) {
        const Scalar t = Scalar(n - 1) / Scalar(N - 1);
        x.template segment<2>(Nlp::state_index(n)) = s1 + t * (goal - s1);
      }
    }
    return x;
  }

  std::size_t workspace_bytes() const { return sizeof(workspace_) + sizeof(result_); }

 private:
  static Scalar clamp(Scalar v, Scalar lo, Scalar hi) { return v < lo ? lo : (v > hi ? hi : v); }

  // The solve behind plan() and replan(), compiled once for every clock (defined below the
  // class, so an explicit instantiation of the planner holds it).
  Status run(const Vec2& s0, const Vec2& goal, bool warm, PlanType& out, const ClockRef& clock);
  // One solve from the warm (shifted) or cold guess; t0: when the plan() or replan() began
  // (the time budget counts from there).
  Status attempt(const Vec2& s0, const Vec2& goal, bool warm, PlanType& out, const ClockRef& clock, std::uint64_t t0);

  Scalar first_step_margin(const Vec2& s0, const Vec2& a) const {
    typename Mlp<Scalar, MModel>::Input in;
    typename Mlp<Scalar, MModel>::Output m;
    in << s0(0), s0(1), a(0), a(1);
    if (nlp_.M.evaluate(in, m) != Status::solved) return -std::numeric_limits<Scalar>::infinity();
    return m(0);
  }

  // Largest first-step margin over the action box (grid 9 x 5, two 3 x 3 refinements: 61
  // evaluations of M, forward only). Once the deadline has passed (checked before every
  // evaluation) the search stops evaluating and sets `late`: its result is then no verdict.
  Vec2 first_step_search(const Vec2& s0, Scalar& best, const Deadline& deadline, bool& late) const {
    late = false;
    auto margin = [&](const Vec2& s, const Vec2& a) {
      if (late || deadline.passed()) {  // one evaluation of M is the grain of this search
        late = true;
        return -std::numeric_limits<Scalar>::infinity();
      }
      typename Mlp<Scalar, MModel>::Input in;
      typename Mlp<Scalar, MModel>::Output m;
      in << s(0), s(1), a(0), a(1);
      if (nlp_.M.evaluate(in, m) != Status::solved) return -std::numeric_limits<Scalar>::infinity();
      return m(0);
    };
    return max_margin_action_grid<Scalar, Box, 9, 5, 3>(margin, s0, &best);
  }

  // The time budget ran out before the SQP started: the plan is the start guess, unsolved.
  Status out_of_time(const typename Solver::Start& start, PlanType& out, const ClockRef& clock, std::uint64_t t0) {
    result_ = typename Solver::Result{};
    result_.status = Status::time_limit;
    result_.x = start.x;
    has_previous_ = false;
    static_cast<void>(fill(result_, out, true));  // unsolved either way; NaN: not evaluated
    out.status = Status::time_limit;
    out.solve_us = clock.now_us() - t0;
    return Status::time_limit;
  }

  // No first action satisfies the margin: the result is the cold-start guess with the
  // largest-margin first action a0 (the least violation of the first margin row).
  Status declare_infeasible(const Vec2& s0, const Vec2& goal, const Vec2& a0, PlanType& out, const ClockRef& clock,
                            std::uint64_t t0) {
    typename Nlp::Vec x = initial_guess(s0, goal);
    x.template segment<2>(Nlp::action_index(0)) = a0;
    result_ = typename Solver::Result{};
    result_.status = Status::infeasible;
    result_.x = Nlp::to_scaled(x);
    workspace_.ev = decltype(workspace_.ev){};
    Scalar viol = Scalar(0);
    if (nlp_.evaluate(result_.x, workspace_.ev)) {
      result_.f = workspace_.ev.f;
      for (int i = 0; i < Nlp::NE; ++i) viol = std::max(viol, std::abs(workspace_.ev.cE(i)));
      for (int i = 0; i < Nlp::NI; ++i) viol = std::max(viol, -workspace_.ev.cI(i));
    }
    result_.max_violation = viol;
    has_previous_ = false;
    static_cast<void>(fill(result_, out));  // infeasible either way; NaN marks what failed
    out.status = Status::infeasible;
    out.solve_us = clock.now_us() - t0;
    return Status::infeasible;
  }

  // The plan at res.x. Returns false if a net could not be evaluated at a step (its margin
  // and apex positions are then NaN). A plan cut short by its deadline (`cut_short`) whose
  // nets' outputs are not cached runs only M at step 0, which first_action_safe needs: the
  // later margins and the apex positions are then NaN, and the overrun stays one net.
  [[nodiscard]] bool fill(const typename Solver::Result& res, PlanType& out, bool cut_short = false) const {
    struct Unscaled {
      typename Nlp::Vec x;
    } r{Nlp::from_scaled(res.x)};
    out.iterations = res.iterations;
    out.max_violation = res.max_violation;
    out.objective = res.f;
    out.min_margin = std::numeric_limits<Scalar>::infinity();
    const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
    bool ok = true;
    typename Mlp<Scalar, PModel>::Input in;
    typename Mlp<Scalar, PModel>::Output p;
    typename Mlp<Scalar, MModel>::Output m;
    // The nets' outputs at the solution usually come from the SQP's last evaluation of it.
    const typename Nlp::StepOutputs* cache = nlp_.outputs_at(r.x);
    const bool cached = cache != nullptr;
    for (int n = 0; n < N; ++n) {
      const Vec2 sn = nlp_.state(r.x, n);
      // The SQP keeps its scaled variables within [-1, 1]; mapped back, a bound can land an ulp
      // outside the box: the plan's actions are inside it exactly.
      const Scalar alpha = clamp(r.x(Nlp::action_index(n)), Box::alpha_min(), Box::alpha_max());
      const Scalar dL = clamp(r.x(Nlp::action_index(n) + 1), Box::dL_min(), Box::dL_max());
      out.states.col(n) = sn;
      out.actions.col(n) << alpha, dL;
      in << sn(0), sn(1), alpha, dL;
      const bool skip = cut_short && !cached;
      if (cached) p(0) = cache->dx(n);
      else if (skip || nlp_.P.evaluate(in, p) != Status::solved) p(0) = nan;
      if (cached && nlp_.margin_on) m(0) = cache->margin(n);
      else if ((skip && n > 0) || nlp_.M.evaluate(in, m) != Status::solved) m(0) = nan;
      ok = ok && std::isfinite(p(0)) && std::isfinite(m(0));
      out.margins(n) = m(0);
      if (m(0) < out.min_margin) out.min_margin = m(0);
      const Scalar drop = sn(0) - std::cos(alpha);
      out.footsteps(n) = out.apex_x(n) + sn(1) * std::sqrt(drop > Scalar(0) ? Scalar(2) * drop : Scalar(0)) +
                         std::sin(alpha);
      out.apex_x(n + 1) = out.apex_x(n) + p(0);
    }
    out.states.col(N) = nlp_.state(r.x, N);
    if (!ok) out.min_margin = nan;
    out.first_action_safe = std::isfinite(out.margins(0)) && out.margins(0) >= nlp_.epsilon &&
                            Box::contains_action(out.actions(0, 0), out.actions(1, 0));
    return ok;
  }

  PlannerSettings<Scalar> settings_{};
  Nlp nlp_{};
  typename Solver::Workspace workspace_{};
  typename Solver::Result result_{};
  bool ready_ = false;
  bool has_previous_ = false;
  bool precheck_verdict_ = false;  // the last attempt's verdict came from the first-step pre-check
  std::uint64_t evaluation_us_ = 0;  // the last budgeted solve's evaluation of the derivatives
};

template <typename Scalar, int N, class PModel, class MModel, GoalMode Goal>
Status FootstepPlanner<Scalar, N, PModel, MModel, Goal>::run(const Vec2& s0, const Vec2& goal, bool warm, PlanType& out,
                                                      const ClockRef& clock) {
  const std::uint64_t t0 = clock.now_us();
  const Vec2 tolerance(settings_.goal_tolerance_y, settings_.goal_tolerance_xd);
  const bool exact_first = Nlp::goal_box && settings_.exact_goal_first;
  nlp_.goal_tolerance = exact_first ? Vec2::Zero() : tolerance;  // zero: the box is the goal
  Status st = attempt(s0, goal, warm, out, clock, t0);
  // A warm start that fails (an iteration cap of its own, or a verdict of infeasible) is
  // no verdict on the task: the shifted plan can be a poor guess for it. Solve it cold, in
  // what is left of the time budget.
  if (warm && (st == Status::infeasible || st == Status::iteration_limit || st == Status::numerical_failure)) {
    const int warm_iterations = out.iterations;
    const std::uint64_t budget = settings_.sqp.time_budget_us;
    if (budget == 0 || clock.now_us() - t0 < budget) {
      st = attempt(s0, goal, false, out, clock, t0);
      out.iterations += warm_iterations;
    }
  }
  if (exact_first && st == Status::infeasible && !precheck_verdict_) {
    const int exact_iterations = out.iterations;
    const std::uint64_t budget = settings_.sqp.time_budget_us;
    if (budget == 0 || clock.now_us() - t0 < budget) {
      nlp_.goal_tolerance = tolerance;
      st = attempt(s0, goal, false, out, clock, t0);
      out.iterations += exact_iterations;
    }
  }
  out.goal_relaxed = nlp_.goal_tolerance.maxCoeff() > Scalar(0);
  return st;
}

template <typename Scalar, int N, class PModel, class MModel, GoalMode Goal>
Status FootstepPlanner<Scalar, N, PModel, MModel, Goal>::attempt(const Vec2& s0, const Vec2& goal, bool warm, PlanType& out,
                                                          const ClockRef& clock, std::uint64_t t0) {
  out = PlanType{};
  out.states.col(0) = s0;
  precheck_verdict_ = false;
  if (!ready_) return out.status = Status::bad_settings;
  if (!s0.allFinite() || !goal.allFinite() || !Box::contains_state(s0(0), s0(1)) ||
      !Box::contains_state(goal(0), goal(1))) {
    out.states.col(0) = s0.allFinite() ? s0 : Vec2::Zero();
    return out.status = Status::bad_input;
  }
  // Receding horizon shifts the previous solution by one step; re-solving the same task
  // (s0 nearer the previous s_0 than the previous s_1) keeps it unshifted.
  bool shift = true;
  if (warm) {
    const Vec2 r = Vec2(Box::y_max() - Box::y_min(), Box::xd_max() - Box::xd_min());
    const Vec2 prev_s1 = nlp_.state(Nlp::from_scaled(result_.x), 1);  // nlp_ still holds the previous task
    shift = (s0 - prev_s1).cwiseQuotient(r).squaredNorm() < (s0 - nlp_.s0).cwiseQuotient(r).squaredNorm();
  }
  nlp_.s0 = s0;
  nlp_.goal = goal;
  typename Solver::Start start;
  if (warm && !shift) {
    start = Solver::Start::from(result_);  // the SQP projects s_N onto a moved goal box
  } else if (warm) {
    start = Solver::Start::from(result_);
    // Shift by one step: (a_n, s_{n+1}) <- (a_{n+1}, s_{n+2}). The new last step repeats the
    // previous one, (s_{N-1}, a_{N-1}) = the previous (s_{N-1}, a_{N-1}), which reached the
    // goal: its dynamics row holds, and the gap is one step (previous s_{N-1} to the goal)
    // in row N-2. Starting s_{N-1} at the goal instead (with the last action repeated from
    // there) left a gap of P(goal, a_{N-1}) - goal, usually larger: on the warm replans
    // from s_1 of the solved plans of 1000 random N = 4 tasks this repeat solved 571 of
    // 571 in 1993 iterations (float; the goal start: 568 in 2643) and 568 of 568 in 3795
    // (double; 566 in 4589).
    const typename Nlp::Vec prev = Nlp::from_scaled(result_.x);
    typename Nlp::Vec x = prev;
    if constexpr (N > 1) {
      for (int n = 0; n + 1 < N; ++n) {
        x.template segment<2>(Nlp::action_index(n)) = prev.template segment<2>(Nlp::action_index(n + 1));
        x.template segment<2>(Nlp::state_index(n + 1)) =
            Vec2(prev.template segment<2>(Nlp::state_index(n + 2 < N ? n + 2 : N - 1)));
      }
    }
    for (int n = 0; n + 1 < N; ++n) {
      start.lambda_E.template segment<2>(2 * n) = result_.lambda_E.template segment<2>(2 * (n + 1));
      start.lambda_I(n) = result_.lambda_I(n + 1);
    }
    start.x = Nlp::to_scaled(x);
  } else {
    start.x = Nlp::to_scaled(cold_guess(s0, goal));
  }
  // Pre-check: some a_0 must reach M >= epsilon - precheck_slack. The start's own a_0 is
  // tried first: when it is a witness the grid search is not needed (most feasible tasks,
  // and nearly every warm replan).
  Vec2 a0 = Vec2::Zero();
  bool have_a0 = false;
  const std::uint64_t budget = settings_.sqp.time_budget_us;
  const Deadline deadline = budget > 0 ? Deadline::on(clock, t0 + budget) : Deadline{};
  if (nlp_.margin_on && settings_.precheck_slack >= Scalar(0)) {
    const Scalar threshold = nlp_.epsilon - settings_.precheck_slack;
    const Vec2 guess_a0 = Nlp::from_scaled(start.x).template segment<2>(Nlp::action_index(0));
    if (!(first_step_margin(s0, guess_a0) >= threshold)) {
      Scalar best = Scalar(0);
      bool late = false;
      a0 = first_step_search(s0, best, deadline, late);
      have_a0 = true;
      if (late) return out_of_time(start, out, clock, t0);
      if (best < threshold) {
        precheck_verdict_ = true;
        return declare_infeasible(s0, goal, a0, out, clock, t0);
      }
    }
  }
  SqpSettings<Scalar> first = settings_.sqp;
  if (warm) first.max_iter = std::min(first.max_iter, settings_.replan_max_iter);
  if (first.time_budget_us > 0) {
    const std::uint64_t spent = clock.now_us() - t0;
    // A solve begins with an evaluation of the derivatives, whose work is lost if the
    // deadline cuts it: not started when the last one measured would not fit. Each refusal
    // halves that measurement, so one inflated by a preemption or a cold cache cannot refuse
    // forever.
    if (spent >= first.time_budget_us || evaluation_us_ > first.time_budget_us - spent) {
      evaluation_us_ /= 2;
      return out_of_time(start, out, clock, t0);
    }
    first.time_budget_us -= spent;
  }
  Status st = Solver::solve(nlp_, first, start, workspace_, result_, clock);
  if (result_.evaluation_us > 0) evaluation_us_ = result_.evaluation_us;
  // A cold solve declared infeasible by the SQP may have met a local least-violation point, and
  // one at its iteration cap may be cycling: one restart from a second guess that starts with
  // the largest-margin first action.
  bool late = false;
  const bool retry = !warm && nlp_.margin_on &&
                     ((st == Status::infeasible && settings_.restart_on_infeasible) ||
                      (st == Status::iteration_limit && settings_.restart_on_iteration_limit));
  if (retry && !have_a0) {
    Scalar best = Scalar(0);
    a0 = first_step_search(s0, best, deadline, late);
  }
  // The restart is an extra chance, not part of the verdict: no time for it leaves the
  // first solve's verdict.
  if (retry && !late) {
    SqpSettings<Scalar> again = settings_.sqp;
    again.max_iter = std::min(again.max_iter, settings_.restart_max_iter);
    again.penalty = settings_.restart_penalty;
    // A restart that is elastic in each of its first 3 iterations with at least 80 % of the
    // first verdict's violation left is abandoned (it is heading for the same least-violation
    // point): on the 206 SQP-infeasible tasks of 1000 random N = 4 tasks this cut the
    // restarts' iterations by 21 % and lost none of the 19 that they solve (nor any with
    // the objective off, or in float; abandoning after 2 elastic iterations lost 2-3).
    again.abandon_iter = 3;
    again.abandon_elastic = 3;
    again.abandon_violation = Scalar(0.8) * result_.max_violation;
    const std::uint64_t spent = clock.now_us() - t0;
    bool time_left = true;
    if (again.time_budget_us > 0) {
      time_left = spent < again.time_budget_us && evaluation_us_ <= again.time_budget_us - spent;
      again.time_budget_us = time_left ? again.time_budget_us - spent : 1;
    }
    if (time_left) {
      start = typename Solver::Start{};
      start.x = Nlp::to_scaled(restart_guess(s0, goal, a0));
      // Only a solved restart replaces the first verdict (whose least-violation point is
      // kept otherwise: saved here rather than in a second SqpResult, to save memory).
      const typename Nlp::Vec first_x = result_.x;
      const Scalar first_f = result_.f, first_violation = result_.max_violation;
      const int first_iterations = result_.iterations;
      const bool rescued = Solver::solve(nlp_, again, start, workspace_, result_, clock) == Status::solved;
      const int restart_iterations = result_.iterations;
      if (rescued) {
        st = Status::solved;
      } else {
        result_ = typename Solver::Result{};
        result_.status = st;
        result_.x = first_x;
        result_.f = first_f;
        result_.max_violation = first_violation;
      }
      result_.iterations = first_iterations + restart_iterations;  // Plan::iterations: all attempts
    }
  }
  // A plan whose nets cannot be evaluated at the solution is no plan.
  if (!fill(result_, out, st == Status::time_limit) && st == Status::solved) st = Status::numerical_failure;
  has_previous_ = st == Status::solved;
  out.status = st;
  out.solve_us = clock.now_us() - t0;
  return st;
}

}  // namespace fmp
