// Line-search SQP in fixed memory.
//  - QP subproblem: min 1/2 d'Bd + grad'd  s.t. c_E + J_E d = 0, c_I + J_I d >= 0,
//    xl <= x + d <= xu, solved by fmp::QpSolver (Goldfarb-Idnani), warm started from the
//    previous active set.
//  - B: damped BFGS (Powell, theta = 0.2 rule) on the Lagrangian gradient, always positive
//    definite; the first update is scaled (Shanno-Phua y'y / s'y), in units of the
//    variables' boxes relative to the narrowest (SqpSettings::bfgs_box_scaling).
//  - Globalisation: l1 exact penalty phi = f + sum_i mu_i |c_i|^- (|c_E,i|, max(0, -c_I,i)),
//    Armijo backtracking on its directional derivative. SqpSettings::penalty: one weight
//    mu_i = nu >= 1.5 |lambda|_inf, never decreased, or a weight per row by Powell's rule
//    mu_i = max(need_i, (mu_i + need_i) / 2), need_i = 1.5 |lambda_i| (as SLSQP); by default
//    per row with BFGS and one weight with the exact Hessian. Elastic steps are judged with
//    the one weight nu of the elastic QP.
//    With the exact Hessian the first trial is at most SqpSettings::exact_step_limit long.
//  - Elastic mode: when the linearised constraints are inconsistent, the l1-relaxed QP
//    (one slack t >= 0 per row, |c_E + J_E d| <= t_E and c_I + J_I d + t_I >= 0, weight nu)
//    is solved instead. Its step is taken when it removes a tenth of the best linearised
//    violation reduction (steering; nu is raised until it does). Only when it removes less
//    than a tenth of the violation itself is that best reduction measured, by a pure
//    feasibility QP (no objective term); when it is ~0 at a point with nonzero violation, x
//    is a stationary point of the violation and the problem is declared Status::infeasible
//    (x = least-violation point);
//    so is a run of stall_iters elastic iterations that hardly reduce it, and (optional,
//    SqpSettings::abandon_*) a solve still elastic and far from feasible at an early iteration.
//  - Convergence: |grad L|_inf <= tol_opt max(1, |multipliers|_inf), complementarity likewise,
//    max violation <= tol_feas.
// Cost per iteration: one evaluation per line-search trial (values only when the problem has
// evaluate_values), the derivatives at the accepted point (with the exact Hessian in the same
// pass when it has evaluate_with_hessian; also at the start point), one QP setup (O(n^3)
// Cholesky of B, n = NX; elastic QPs: n = NX + NE + NI, but their slacks' diagonal block
// costs O(n)) and solve; the BFGS update is O(n^2).
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

#include "fmp/clock.hpp"
#include "fmp/deadline.hpp"
#include "fmp/linalg/symmetrize.hpp"
#include "fmp/qp.hpp"
#include "fmp/sqp/types.hpp"
#include "fmp/status.hpp"

namespace fmp {

template <typename Scalar, int NX, int NE, int NI>
struct SqpWorkspace {
  // Elastic QP: d, one slack per equality (|c_E + J_E d| <= t_E: two rows) and per
  // inequality (c_I + J_I d + t_I >= 0).
  static constexpr int NXE = NX + NE + NI;
  static constexpr int NRE = 2 * NE + NI;  // its rows
  using Vec = Eigen::Matrix<Scalar, NX, 1>;
  // One QP solver of the elastic size serves both subproblems (the regular one uses its
  // leading NX variables, and its NE + NI rows with l = u on the equalities): they never run
  // at the same time, and the QP's storage is most of the workspace. Each keeps its own
  // result (and so its own warm-start active set). The QP reads its data straight from this
  // workspace (sqp_detail::RegularQp, ElasticQp): there is no QpProblem copy.
  using QpE = QpSolver<Scalar, NXE, 0, NRE>;
  typename QpE::Workspace qp{};
  typename QpE::Result qp_result{};
  typename QpE::Result eqp_result{};  // elastic QP with the objective
  std::uint64_t evaluation_us = 0;    // budgeted solves: the last evaluation of the derivatives
  typename QpE::Result fqp_result{};  // pure feasibility QP
  NlpEvaluation<Scalar, NX, NE, NI> ev{}, trial{};
  Eigen::Matrix<Scalar, NX, NX> B = Eigen::Matrix<Scalar, NX, NX>::Identity();
  Vec x = Vec::Zero(), xt = Vec::Zero(), d = Vec::Zero(), xl = Vec::Zero(), xu = Vec::Zero();
  Vec s = Vec::Zero(), y = Vec::Zero(), Bs = Vec::Zero(), gl = Vec::Zero();
  Eigen::Matrix<Scalar, NE, 1> lE = Eigen::Matrix<Scalar, NE, 1>::Zero();
  Eigen::Matrix<Scalar, NI, 1> lI = Eigen::Matrix<Scalar, NI, 1>::Zero();
  Vec z = Vec::Zero();
};

namespace sqp_detail {
// Does Problem provide hessian(x, lambda_E, lambda_I, H)?
template <class P, class = void>
struct has_hessian : std::false_type {};
template <class P>
struct has_hessian<P, std::void_t<decltype(std::declval<const P&>().hessian(
                          std::declval<const Eigen::Matrix<typename P::Scalar, P::NX, 1>&>(),
                          std::declval<const Eigen::Matrix<typename P::Scalar, P::NE, 1>&>(),
                          std::declval<const Eigen::Matrix<typename P::Scalar, P::NI, 1>&>(),
                          std::declval<Eigen::Matrix<typename P::Scalar, P::NX, P::NX>&>()))>>
    : std::true_type {};
// Does Problem provide evaluate_values(x, e) (f, c_E, c_I only: line-search trials)?
template <class P, class = void>
struct has_values : std::false_type {};
template <class P>
struct has_values<P, std::void_t<decltype(std::declval<const P&>().evaluate_values(
                         std::declval<const Eigen::Matrix<typename P::Scalar, P::NX, 1>&>(),
                         std::declval<NlpEvaluation<typename P::Scalar, P::NX, P::NE, P::NI>&>()))>>
    : std::true_type {};
// Does Problem provide evaluate_with_hessian(x, lambda_E, lambda_I, e, H) (both in one pass)?
template <class P, class = void>
struct has_fused : std::false_type {};
template <class P>
struct has_fused<P, std::void_t<decltype(std::declval<const P&>().evaluate_with_hessian(
                        std::declval<const Eigen::Matrix<typename P::Scalar, P::NX, 1>&>(),
                        std::declval<const Eigen::Matrix<typename P::Scalar, P::NE, 1>&>(),
                        std::declval<const Eigen::Matrix<typename P::Scalar, P::NI, 1>&>(),
                        std::declval<NlpEvaluation<typename P::Scalar, P::NX, P::NE, P::NI>&>(),
                        std::declval<Eigen::Matrix<typename P::Scalar, P::NX, P::NX>&>()))>>
    : std::true_type {};

// Does Problem take the solve's deadline (watch_deadline(const Deadline*) const) and report
// an evaluation it cut short when the deadline passed (bool evaluation_cut() const)? Such a
// problem checks the deadline between the parts of one evaluation (e.g. per network), so the
// budget holds at a finer grain than one evaluation; the solver ends with time_limit there.
template <class P, class = void>
struct watches_deadline : std::false_type {};
template <class P>
struct watches_deadline<P, std::void_t<decltype(std::declval<const P&>().watch_deadline(
                               std::declval<const Deadline*>())),
                           decltype(bool(std::declval<const P&>().evaluation_cut()))>> : std::true_type {};

// Hands the deadline to such a problem for one solve and takes it back on every exit (the
// deadline points at the caller's clock, which lives only as long as the solve).
template <class P>
struct DeadlineWatch {
  const P& prob;
  DeadlineWatch(const P& p, const Deadline& d) noexcept : prob(p) {
    if constexpr (watches_deadline<P>::value) prob.watch_deadline(d.armed() ? &d : nullptr);
    else static_cast<void>(d);
  }
  ~DeadlineWatch() {
    if constexpr (watches_deadline<P>::value) prob.watch_deadline(nullptr);
  }
  DeadlineWatch(const DeadlineWatch&) = delete;
  DeadlineWatch& operator=(const DeadlineWatch&) = delete;
  // The last evaluation failed because the deadline passed during it.
  bool cut() const noexcept {
    if constexpr (watches_deadline<P>::value) return prob.evaluation_cut();
    else return false;
  }
};

// The QP subproblems as QpSolver problem sources (fmp/qp/problem.hpp), read in place.
// Regular: min 1/2 d'Bd + grad'd  s.t.  J_E d = -c_E (rows l = u),  J_I d >= -c_I,
// xl - x <= d <= xu - x.
template <typename Scalar, int NX, int NE, int NI>
struct RegularQp {
  const SqpWorkspace<Scalar, NX, NE, NI>& w;
  static Scalar inf() { return std::numeric_limits<Scalar>::infinity(); }
  int n() const { return NX; }
  int ne() const { return 0; }
  int ni() const { return NE + NI; }
  Scalar H(int i, int j) const { return w.B(i, j); }
  Scalar g(int i) const { return w.ev.grad(i); }
  Scalar A_eq(int, int) const { return Scalar(0); }
  Scalar b_eq(int) const { return Scalar(0); }
  Scalar C(int r, int j) const { return r < NE ? w.ev.JE(r, j) : w.ev.JI(r - NE, j); }
  Scalar l(int r) const { return r < NE ? -w.ev.cE(r) : -w.ev.cI(r - NE); }
  Scalar u(int r) const { return r < NE ? -w.ev.cE(r) : inf(); }
  Scalar xl(int j) const { return w.xl(j) - w.x(j); }
  Scalar xu(int j) const { return w.xu(j) - w.x(j); }
};

// Elastic (l1-relaxed): variables (d, t_E, t_I), min 1/2 d'Hd + gd'd + weight sum(t) +
// delta/2 |t|^2 with H = B (or I for the pure feasibility QP, gd = 0 then), rows
//   2i:      J_E,i d - t_E,i <= -c_E,i       2i + 1:  J_E,i d + t_E,i >= -c_E,i
//   2NE + k: J_I,k d + t_I,k >= -c_I,k,      t >= 0,  xl - x <= d <= xu - x.
// (The same minimiser as the usual p - n split of each equality, with one slack fewer.)
template <typename Scalar, int NX, int NE, int NI>
struct ElasticQp {
  const SqpWorkspace<Scalar, NX, NE, NI>& w;
  Scalar weight, delta;
  bool with_objective;
  static Scalar inf() { return std::numeric_limits<Scalar>::infinity(); }
  int n() const { return NX + NE + NI; }
  int ne() const { return 0; }
  int ni() const { return 2 * NE + NI; }
  Scalar H(int i, int j) const {
    if (i < NX && j < NX) return with_objective ? w.B(i, j) : Scalar(i == j ? 1 : 0);
    return i == j ? delta : Scalar(0);
  }
  Scalar g(int i) const { return i < NX ? (with_objective ? w.ev.grad(i) : Scalar(0)) : weight; }
  Scalar A_eq(int, int) const { return Scalar(0); }
  Scalar b_eq(int) const { return Scalar(0); }
  Scalar C(int r, int j) const {
    if (r < 2 * NE) {
      const int i = r / 2;
      if (j < NX) return w.ev.JE(i, j);
      return j == NX + i ? Scalar((r % 2) ? 1 : -1) : Scalar(0);
    }
    const int k = r - 2 * NE;
    if (j < NX) return w.ev.JI(k, j);
    return j == NX + NE + k ? Scalar(1) : Scalar(0);
  }
  Scalar l(int r) const {
    if (r < 2 * NE) return (r % 2) ? -w.ev.cE(r / 2) : -inf();
    return -w.ev.cI(r - 2 * NE);
  }
  Scalar u(int r) const { return (r < 2 * NE && r % 2 == 0) ? -w.ev.cE(r / 2) : inf(); }
  Scalar xl(int j) const { return j < NX ? w.xl(j) - w.x(j) : Scalar(0); }
  Scalar xu(int j) const { return j < NX ? w.xu(j) - w.x(j) : inf(); }
};
}  // namespace sqp_detail

template <typename Problem>
class SqpSolver {
 public:
  using Scalar = typename Problem::Scalar;
  static constexpr int NX = Problem::NX, NE = Problem::NE, NI = Problem::NI;
  static_assert(NX >= 1 && NE >= 0 && NI >= 0, "SQP sizes: at least one variable");
  static_assert(std::is_floating_point<Scalar>::value, "the SQP needs a floating-point Scalar");
  using Settings = SqpSettings<Scalar>;
  using Workspace = SqpWorkspace<Scalar, NX, NE, NI>;
  using Result = SqpResult<Scalar, NX, NE, NI>;
  using Start = SqpStart<Scalar, NX, NE, NI>;
  using Eval = NlpEvaluation<Scalar, NX, NE, NI>;
  using Vec = Eigen::Matrix<Scalar, NX, 1>;
  using MultE = Eigen::Matrix<Scalar, NE, 1>;
  using MultI = Eigen::Matrix<Scalar, NI, 1>;
  using Hess = Eigen::Matrix<Scalar, NX, NX>;
  using RowWeights = Eigen::Matrix<Scalar, NE + NI, 1>;  // merit weights, equalities first

  template <class Clock = NullClock>
  static Status solve(const Problem& prob, const Settings& set, const Start& start, Workspace& w,
                      Result& res, const Clock& clock = Clock{}) {
    res = Result{};
    if (validate(set) != Status::solved) return res.status = Status::bad_settings;
    const bool exact = set.hessian == SqpHessian::exact;
    if (exact && !sqp_detail::has_hessian<Problem>::value) return res.status = Status::bad_settings;
    const std::uint64_t t0 = clock.now_us();
    // The budget is checked at the top of every iteration, inside every QP solve, before
    // every line-search trial after the first, and inside evaluations by a problem that
    // watches the deadline (docs/design-notes.md, "Deadlines").
    const Deadline deadline = set.time_budget_us > 0 ? Deadline::on(clock, t0 + set.time_budget_us) : Deadline{};
    const sqp_detail::DeadlineWatch<Problem> watch(prob, deadline);
    prob.bounds(w.xl, w.xu);
    for (int i = 0; i < NX; ++i) {
      if (std::isnan(w.xl(i)) || std::isnan(w.xu(i)) || w.xl(i) > w.xu(i) ||
          w.xl(i) == inf() || w.xu(i) == -inf())
        return res.status = Status::bad_input;
      if (!std::isfinite(start.x(i))) return res.status = Status::bad_input;
      w.x(i) = std::min(std::max(start.x(i), w.xl(i)), w.xu(i));
      if (!start.has_multipliers && set.bound_push > Scalar(0)) push_inside(w, set.bound_push, i);
    }
    w.lE.setZero();
    w.lI.setZero();
    w.z.setZero();
    if (start.has_multipliers) {
      if (!start.lambda_E.allFinite() || !start.lambda_I.allFinite() || !start.z.allFinite())
        return res.status = Status::bad_input;
      w.lE = start.lambda_E;
      w.lI = start.lambda_I.cwiseMax(Scalar(0));
      w.z = start.z;
    }
    bool scale_first = true;
    const bool box_units = !exact && set.bfgs_box_scaling;
    w.B = bfgs_initial(w, box_units, Scalar(1));
    if (start.has_hessian) {
      if (!start.B.allFinite()) return res.status = Status::bad_input;
      w.B = start.B;
      symmetrize(w.B);
      scale_first = false;
    }
    // Exact Hessian: the start's Hessian (for its multipliers, zero on a cold start) comes from
    // the same pass as the first evaluation when the problem can do both at once.
    bool hessian_ready = false;  // exact: w.B already is the Hessian at x, current multipliers
    if (!full_evaluation(prob, w, exact, hessian_ready)) {
      if (!watch.cut()) return finish(w, res, Status::numerical_failure, 0, 0);
      // Cut short before any point was evaluated: no objective or violation to report.
      w.ev.f = std::numeric_limits<Scalar>::quiet_NaN();
      w.ev.cE.setConstant(std::numeric_limits<Scalar>::quiet_NaN());
      w.ev.cI.setConstant(std::numeric_limits<Scalar>::quiet_NaN());
      w.B.setIdentity();
      return finish(w, res, Status::time_limit, 0, 0);
    }
    // The first iteration's cost, before one has been measured: at least this evaluation's.
    // (Clock readings are shared between the checks: a clock may count them as work.)
    std::uint64_t reading = set.time_budget_us > 0 ? clock.now_us() : 0;
    const std::uint64_t first_evaluation_us = reading - t0;
    w.evaluation_us = set.time_budget_us > 0 ? first_evaluation_us : 0;
    bool have_reading = set.time_budget_us > 0;  // `reading` is the time now
    Scalar nu = set.penalty_init;
    if (start.has_multipliers) nu = std::min(std::max(nu, Scalar(1.5) * max_multiplier(w)), set.penalty_max);
    // Per-row weights (SqpPenalty::per_row) for the merit of regular steps; on the stack, not in
    // the workspace, since they only live for one solve.
    const bool per_row = set.penalty == SqpPenalty::per_row || (set.penalty == SqpPenalty::automatic && !exact);
    RowWeights mu = RowWeights::Constant(nu);
    w.qp_result.active.clear();
    w.eqp_result.active.clear();
    w.fqp_result.active.clear();
    int elastic_its = 0;
    bool warm_qp = false;
    bool identity_step = false;   // exact Hessian: after a failed line search, one step with B = I
    int elastic_run = 0;          // consecutive elastic iterations
    bool ev_full = true;          // w.ev holds grad f and the Jacobians at x (not only values)
    Scalar run_viol = Scalar(0);  // l1 violation when the current elastic run started
    bool last_full_step = true;   // the last line search took its first trial (speculate again)
    std::uint64_t iteration_start_us = t0;
    std::uint64_t full_evaluation_us = first_evaluation_us;  // the last evaluation of the derivatives
    for (int it = 0;; ++it) {
      res.iterations = it;
      res.elastic_iterations = elastic_its;
      res.penalty = per_row ? std::max(nu, mu.size() > 0 ? mu.maxCoeff() : nu) : nu;
      // The budget, before any work of this iteration: stop when it is spent, and do not start
      // an evaluation of the derivatives (the largest unit of work, lost if the deadline cuts
      // it) that the last one's duration says would overrun it.
      const bool budgeted = set.time_budget_us > 0;
      std::uint64_t last_iteration_us = 0;
      if (budgeted) {
        const std::uint64_t now = have_reading ? reading : clock.now_us(), spent = now - t0;
        have_reading = false;
        last_iteration_us = it > 0 ? now - iteration_start_us : first_evaluation_us;
        iteration_start_us = now;
        if (spent >= set.time_budget_us || (!ev_full && full_evaluation_us > set.time_budget_us - spent))
          return finish(w, res, Status::time_limit, it, elastic_its);
      }
      // After a values-only trial: the derivatives at the accepted x (with the Hessian for the
      // multipliers the next QP uses, in the same pass, when the problem can).
      if (!ev_full) {
        if (!full_evaluation(prob, w, exact && !identity_step, hessian_ready)) {
          if (!watch.cut()) return finish(w, res, Status::numerical_failure, it, elastic_its);
          w.ev = w.trial;  // the values at x, from the line search (the cut pass wrote part of w.ev)
          w.B.setIdentity();
          return finish(w, res, Status::time_limit, it, elastic_its);
        }
        if (budgeted) {
          reading = clock.now_us();
          have_reading = true;
          w.evaluation_us = full_evaluation_us = reading - iteration_start_us;
        }
        ev_full = true;
      }
      // Converged with the current multipliers?
      if ((it > 0 || start.has_multipliers) && converged(w, set, res)) return finish(w, res, Status::solved, it, elastic_its);
      if (it >= set.max_iter) return finish(w, res, Status::iteration_limit, it, elastic_its);
      if (it == set.abandon_iter && elastic_its >= set.abandon_elastic && violation_inf(w, w.ev) >= set.abandon_violation)
        return finish(w, res, Status::infeasible, it, elastic_its);
      // Not converged: start the step only if one as long as the last iteration fits.
      if (budgeted) {
        const std::uint64_t now = have_reading ? reading : clock.now_us();
        have_reading = false;
        if (now - t0 + last_iteration_us > set.time_budget_us) return finish(w, res, Status::time_limit, it, elastic_its);
      }
      if (exact) {
        if (identity_step) {
          w.B.setIdentity();
          identity_step = false;
        } else if (!hessian_ready && !exact_hessian(prob, w)) {
          if (!watch.cut()) return finish(w, res, Status::numerical_failure, it, elastic_its);
          w.B.setIdentity();
          return finish(w, res, Status::time_limit, it, elastic_its);
        }
        hessian_ready = false;
      }
      // ---- QP subproblem ----
      const Scalar viol = violation_l1(w.ev);
      Scalar lin_viol = Scalar(0);  // linearised l1 violation at d
      bool elastic = false, feasibility_only = false;
      Status qs = solve_qp(w, set, warm_qp, deadline);
      warm_qp = true;
      // Only an inconsistent linearisation goes elastic; any other QP failure ends the solve.
      if (qs != Status::solved && qs != Status::infeasible) return qp_failure(w, res, qs, it, elastic_its);
      // Multipliers beyond the penalty cap mean the linearisation is (nearly) inconsistent:
      // treat as inconsistent and go elastic.
      if (qs == Status::solved && Scalar(1.5) * qp_max_multiplier(w) > set.penalty_max) qs = Status::infeasible;
      if (qs == Status::solved) {
        elastic_run = 0;
        w.d = w.qp_result.x.template head<NX>();
        w.lE = -w.qp_result.y_in.template head<NE>();
        w.lI = (-w.qp_result.y_in.template segment<NI>(NE)).cwiseMax(Scalar(0));
        w.z = -w.qp_result.y_bound.template head<NX>();
        nu = std::min(std::max(nu, Scalar(1.5) * max_multiplier(w) + set.tol_opt), set.penalty_max);
        if (per_row) powell_weights(w, set, mu);
      } else {
        // Elastic mode. First: can the linearised violation be reduced at all?
        elastic = true;
        ++elastic_its;
        if (elastic_run == 0) run_viol = viol;
        ++elastic_run;
        // Stalled restoration: many elastic steps in a row that hardly reduce the violation.
        if (set.stall_iters > 0 && elastic_run > set.stall_iters && viol > set.tol_feas &&
            viol >= (Scalar(1) - set.stall_reduction) * run_viol)
          return finish(w, res, Status::infeasible, it, elastic_its);
        if (elastic_run > set.stall_iters) {  // slide the window
          elastic_run = 1;
          run_viol = viol;
        }
        // The step with the objective first: when it removes at least a tenth of the
        // violation it meets the steering test below whatever the feasibility QP would find
        // (that can remove at most all of it), and nothing can be stationary: the feasibility
        // QP is skipped.
        qs = solve_elastic(w, set, w.eqp_result, nu, true, deadline);
        if (qs != Status::solved) return qp_failure(w, res, qs, it, elastic_its);
        const typename Workspace::QpE::Result* step = &w.eqp_result;
        if (viol - slack_sum(w.eqp_result) < Scalar(0.1) * viol) {
          // Can the linearised violation be reduced at all?
          qs = solve_elastic(w, set, w.fqp_result, Scalar(1), false, deadline);
          if (qs != Status::solved) return qp_failure(w, res, qs, it, elastic_its);
          const Scalar best_reduction = viol - slack_sum(w.fqp_result);
          const bool stationary_violation =
              std::sqrt(Scalar(2) * std::max(best_reduction, Scalar(0))) <= set.tol_opt * std::max(Scalar(1), viol) ||
              best_reduction <= set.tol_infeasible * viol;
          if (stationary_violation && viol > set.tol_feas) {
            return finish(w, res, Status::infeasible, it, elastic_its);
          }
          // Raise nu until the step achieves a fair share of the best reduction.
          bool ok = viol - slack_sum(w.eqp_result) >= Scalar(0.1) * best_reduction;
          while (!ok && nu < set.penalty_max) {
            nu = std::min(nu * Scalar(10), set.penalty_max);
            qs = solve_elastic(w, set, w.eqp_result, nu, true, deadline);
            if (qs != Status::solved) return qp_failure(w, res, qs, it, elastic_its);
            ok = viol - slack_sum(w.eqp_result) >= Scalar(0.1) * best_reduction;
          }
          if (!ok) {  // penalty at its cap: take the pure feasibility step, merit = violation
            step = &w.fqp_result;
            feasibility_only = true;
          }
        }
        lin_viol = slack_sum(*step);
        for (int i = 0; i < NX; ++i) w.d(i) = step->x(i);
        for (int i = 0; i < NE; ++i) w.lE(i) = -(step->y_in(2 * i) + step->y_in(2 * i + 1));
        w.lI = (-step->y_in.template segment<NI>(2 * NE)).cwiseMax(Scalar(0));
        for (int i = 0; i < NX; ++i) w.z(i) = -step->y_bound(i);
      }
      // ---- line search on the l1 merit ----
      const Scalar wf = feasibility_only ? Scalar(0) : Scalar(1);  // weight of f in the merit
      const Scalar wv = feasibility_only ? Scalar(1) : nu;
      const bool row_merit = per_row && !elastic;  // a regular step meets its linearisation: lin_viol = 0
      const Scalar row_viol = row_merit ? weighted_violation(w.ev, mu) : Scalar(0);
      const Scalar phi0 = row_merit ? w.ev.f + row_viol : wf * w.ev.f + wv * viol;
      Scalar D = row_merit ? w.ev.grad.dot(w.d) - row_viol : wf * w.ev.grad.dot(w.d) - wv * (viol - lin_viol);
      if (!feasibility_only) D = std::min(D, -Scalar(0.5) * w.d.dot(w.B * w.d));
      const Scalar dn = w.d.template lpNorm<Eigen::Infinity>();
      if (dn <= Scalar(10) * eps() * (Scalar(1) + w.x.template lpNorm<Eigen::Infinity>())) {
        // Null step: x is a KKT point of the QP model.
        if (!elastic && violation_inf(w, w.ev) <= set.tol_feas) {
          converged(w, set, res);
          return finish(w, res, Status::solved, it + 1, elastic_its);
        }
      }
      Scalar alpha = Scalar(1);
      if (exact && set.exact_step_limit > Scalar(0)) {
        const Scalar limit = set.exact_step_limit * (Scalar(1) + w.x.template lpNorm<Eigen::Infinity>());
        if (dn > limit) alpha = limit / dn;
      }
      bool accepted = false;
      // Speculative full step (exact Hessian, fused problem): the trial at alpha = 1 is
      // evaluated with its derivatives and, for the multipliers just taken from the QP, the
      // Hessian, straight into w.B (D above is the only use of the QP's B). When it is
      // accepted, that is the next iteration's evaluation: the values-only pass is saved.
      // Only after a line search that took its first trial: on 300 random N = 4 tasks (float),
      // speculating always saved 1 % of the instructions, this 4 %.
      // B_identity remembers what the step was computed with.
      const bool B_identity = w.B.isIdentity();
      bool trial_full = false;  // w.trial (and w.B) hold a full evaluation at w.xt
      const Scalar min_step = Scalar(10) * eps() * (Scalar(1) + w.x.template lpNorm<Eigen::Infinity>());
      for (int bt = 0; bt < set.max_backtracks; ++bt) {
        // A step that rounds back to x is no step: "accepting" it (phi == phi0 passes the
        // Armijo test) would repeat the same iteration until max_iter (seen in float).
        if (alpha * dn <= min_step) break;
        if (bt > 0 && deadline.passed()) return finish(w, res, Status::time_limit, it, elastic_its);
        for (int i = 0; i < NX; ++i) w.xt(i) = std::min(std::max(w.x(i) + alpha * w.d(i), w.xl(i)), w.xu(i));
        const bool speculate =
            bt == 0 && last_full_step && exact && set.speculative_step && sqp_detail::has_fused<Problem>::value;
        bool evaluated;
        if (speculate) {
          bool ready = false;
          evaluated = full_evaluation(prob, w.xt, w.lE, w.lI, w.trial, w.B, true, ready) && ready;
          trial_full = evaluated;
        } else {
          evaluated = evaluate_trial(prob, w.xt, w.trial);
          trial_full = false;
        }
        if (!evaluated && watch.cut()) {
          if (speculate) w.B.setIdentity();  // the cut pass wrote part of the trial's Hessian into B
          return finish(w, res, Status::time_limit, it, elastic_its);
        }
        if (evaluated) {
          const Scalar phi = row_merit ? w.trial.f + weighted_violation(w.trial, mu)
                                       : wf * w.trial.f + wv * violation_l1(w.trial);
          if (phi <= phi0 + set.armijo * alpha * D) {
            accepted = true;
            last_full_step = bt == 0;
            break;
          }
        }
        alpha *= Scalar(0.5);
      }
      if (!accepted) {
        // No decrease along d (e.g. rounding at the solution): accept if converged, else
        // restart the Hessian approximation; twice in a row is a failure.
        if (violation_inf(w, w.ev) <= set.tol_feas && converged(w, set, res))
          return finish(w, res, Status::solved, it + 1, elastic_its);
        if (B_identity) {
          // Not even the violation can be decreased along the restoration step: a local
          // least-violation point (declared infeasible); otherwise a numerical failure.
          const bool stuck = elastic && violation_inf(w, w.ev) > set.tol_feas;
          return finish(w, res, stuck ? Status::infeasible : Status::numerical_failure, it + 1, elastic_its);
        }
        w.B = exact ? Hess::Identity() : bfgs_initial(w, box_units, Scalar(1));
        scale_first = true;
        identity_step = exact;
        continue;
      }
      // ---- damped BFGS on grad L with the new multipliers ----
      constexpr bool values_only = sqp_detail::has_values<Problem>::value;
      if (!exact) {
        if (values_only && !evaluate(prob, w.xt, w.trial))  // BFGS needs grad L at the trial now
          return watch.cut() ? finish(w, res, Status::time_limit, it, elastic_its)
                             : finish(w, res, Status::numerical_failure, it + 1, elastic_its);
        w.s = w.xt - w.x;
        w.gl = lagrangian_gradient(w.trial, w) - lagrangian_gradient(w.ev, w);
        w.y = w.gl;
      }
      w.x = w.xt;
      w.ev = w.trial;
      ev_full = exact ? !values_only || trial_full : true;
      if (exact && trial_full) hessian_ready = true;
      if (!exact) bfgs_update(w, scale_first, box_units);
    }
  }

  // Convenience: cold start from x0.
  template <class Clock = NullClock>
  static Status solve(const Problem& prob, const Settings& set, const Vec& x0, Workspace& w,
                      Result& res, const Clock& clock = Clock{}) {
    Start st;
    st.x = x0;
    return solve(prob, set, st, w, res, clock);
  }

 private:
  static Scalar inf() { return std::numeric_limits<Scalar>::infinity(); }
  static Scalar eps() { return std::numeric_limits<Scalar>::epsilon(); }

  // A cold start at least kappa max(1, |bound|), and at most kappa of the interval, inside each
  // finite bound of variable i (SqpSettings::bound_push).
  static void push_inside(Workspace& w, Scalar kappa, int i) {
    const Scalar width = w.xu(i) - w.xl(i);
    if (std::isfinite(w.xl(i)))
      w.x(i) = std::max(w.x(i), w.xl(i) + std::min(kappa * std::max(Scalar(1), std::abs(w.xl(i))), kappa * width));
    if (std::isfinite(w.xu(i)))
      w.x(i) = std::min(w.x(i), w.xu(i) - std::min(kappa * std::max(Scalar(1), std::abs(w.xu(i))), kappa * width));
  }

  template <class P = Problem>
  static bool exact_hessian(const P& prob, Workspace& w) {
    if constexpr (sqp_detail::has_hessian<P>::value) {
      if (!prob.hessian(w.x, w.lE, w.lI, w.B) || !w.B.allFinite()) return false;
      symmetrize(w.B);
      return true;
    } else {
      static_cast<void>(prob);
      static_cast<void>(w);
      return false;
    }
  }
  // A line-search trial: values only when the problem offers that, else a full evaluation.
  static bool evaluate_trial(const Problem& prob, const Vec& x, Eval& e) {
    if constexpr (sqp_detail::has_values<Problem>::value) {
      if (!prob.evaluate_values(x, e)) return false;
      return std::isfinite(e.f) && e.cE.allFinite() && e.cI.allFinite();
    } else {
      return evaluate(prob, x, e);
    }
  }
  // Derivatives at w.x into w.ev; with_hessian (and a problem that can): also w.B, in one pass.
  static bool full_evaluation(const Problem& prob, Workspace& w, bool with_hessian, bool& hessian_ready) {
    return full_evaluation(prob, w.x, w.lE, w.lI, w.ev, w.B, with_hessian, hessian_ready);
  }
  static bool full_evaluation(const Problem& prob, const Vec& x, const MultE& lE, const MultI& lI, Eval& e,
                              Hess& B, bool with_hessian, bool& hessian_ready) {
    hessian_ready = false;
    if constexpr (sqp_detail::has_fused<Problem>::value) {
      if (with_hessian) {
        if (!prob.evaluate_with_hessian(x, lE, lI, e, B) || !B.allFinite() || !finite(e)) return false;
        symmetrize(B);
        hessian_ready = true;
        return true;
      }
    } else {
      static_cast<void>(lE);
      static_cast<void>(lI);
      static_cast<void>(B);
    }
    static_cast<void>(with_hessian);
    return evaluate(prob, x, e);
  }
  static bool evaluate(const Problem& prob, const Vec& x, Eval& e) { return prob.evaluate(x, e) && finite(e); }
  static bool finite(const Eval& e) {
    return std::isfinite(e.f) && e.grad.allFinite() && e.cE.allFinite() && e.JE.allFinite() &&
           e.cI.allFinite() && e.JI.allFinite();
  }
  static Scalar violation_l1(const Eval& e) {
    Scalar v = Scalar(0);
    for (int i = 0; i < NE; ++i) v += std::abs(e.cE(i));
    for (int i = 0; i < NI; ++i) v += std::max(Scalar(0), -e.cI(i));
    return v;
  }
  // sum_i mu_i |c_i|^-: the l1 violation with a weight per row (equalities first).
  static Scalar weighted_violation(const Eval& e, const RowWeights& mu) {
    Scalar v = Scalar(0);
    for (int i = 0; i < NE; ++i) v += mu(i) * std::abs(e.cE(i));
    for (int i = 0; i < NI; ++i) v += mu(NE + i) * std::max(Scalar(0), -e.cI(i));
    return v;
  }
  // Powell's rule: each row's weight follows 1.5 times its multiplier (+ tol_opt) up at once and
  // down by halves, so that a row whose multiplier is small stops being priced at the largest.
  static void powell_weights(const Workspace& w, const Settings& set, RowWeights& mu) {
    for (int i = 0; i < NE + NI; ++i) {
      const Scalar lambda = i < NE ? w.lE(i) : w.lI(i - NE);
      const Scalar need = Scalar(1.5) * std::abs(lambda) + set.tol_opt;
      mu(i) = std::min(std::max(need, Scalar(0.5) * (mu(i) + need)), set.penalty_max);
    }
  }
  static Scalar violation_inf(const Workspace& w, const Eval& e) {
    Scalar v = Scalar(0);
    for (int i = 0; i < NE; ++i) v = std::max(v, std::abs(e.cE(i)));
    for (int i = 0; i < NI; ++i) v = std::max(v, -e.cI(i));
    for (int i = 0; i < NX; ++i) v = std::max({v, w.xl(i) - w.x(i), w.x(i) - w.xu(i)});
    return v;
  }
  static Scalar qp_max_multiplier(const Workspace& w) {
    Scalar m = Scalar(0);
    for (int i = 0; i < NE + NI; ++i) m = std::max(m, std::abs(w.qp_result.y_in(i)));
    return m;
  }
  static Scalar max_multiplier(const Workspace& w) {
    Scalar m = Scalar(0);
    for (int i = 0; i < NE; ++i) m = std::max(m, std::abs(w.lE(i)));
    for (int i = 0; i < NI; ++i) m = std::max(m, std::abs(w.lI(i)));
    return m;
  }
  static Vec lagrangian_gradient(const Eval& e, const Workspace& w) {
    Vec g = e.grad;
    for (int i = 0; i < NE; ++i)
      for (int j = 0; j < NX; ++j) g(j) -= e.JE(i, j) * w.lE(i);
    for (int i = 0; i < NI; ++i)
      for (int j = 0; j < NX; ++j) g(j) -= e.JI(i, j) * w.lI(i);
    return g;
  }
  // KKT test at w.x. Stationarity is relative to the largest multiplier and objective
  // gradient entry (at least 1): rounding in grad f and J scales with them, in float above all.
  // When it passes, w.z becomes the bound multipliers the test used, so the result's
  // multipliers satisfy the stationarity it reports.
  static bool converged(Workspace& w, const Settings& set, Result& res) {
    const Vec gl = lagrangian_gradient(w.ev, w);
    Scalar scale = Scalar(1);
    for (int i = 0; i < NX; ++i) scale = std::max({scale, std::abs(w.z(i)), std::abs(w.ev.grad(i))});
    scale = std::max(scale, max_multiplier(w));
    Scalar stat = Scalar(0), comp = Scalar(0);
    Vec z_used = w.z;
    for (int i = 0; i < NX; ++i) {
      // Bound multipliers: estimated as the part of grad L that the active bounds absorb.
      Scalar zi = w.z(i);
      const bool at_lo = std::isfinite(w.xl(i)) && w.x(i) - w.xl(i) <= set.tol_feas * (Scalar(1) + std::abs(w.xl(i)));
      const bool at_hi = std::isfinite(w.xu(i)) && w.xu(i) - w.x(i) <= set.tol_feas * (Scalar(1) + std::abs(w.xu(i)));
      if (at_lo && gl(i) > Scalar(0)) zi = gl(i);
      else if (at_hi && gl(i) < Scalar(0)) zi = gl(i);
      else if (!at_lo && !at_hi) zi = Scalar(0);
      z_used(i) = zi;
      stat = std::max(stat, std::abs(gl(i) - zi));
    }
    for (int i = 0; i < NI; ++i) comp = std::max(comp, std::abs(w.lI(i) * std::max(w.ev.cI(i), Scalar(0))));
    res.stationarity = stat / scale;
    res.complementarity = comp / scale;
    const bool ok = res.stationarity <= set.tol_opt && res.complementarity <= set.tol_opt &&
                    violation_inf(w, w.ev) <= set.tol_feas;
    if (ok) w.z = z_used;
    return ok;
  }
  static Status solve_qp(Workspace& w, const Settings& set, bool warm, const Deadline& deadline) {
    using QpE = typename Workspace::QpE;
    Status st = QpE::setup_from(w.qp, sqp_detail::RegularQp<Scalar, NX, NE, NI>{w}, set.qp);
    if (st != Status::solved) return st;
    const auto active = w.qp_result.active;
    return QpE::solve(w.qp, set.qp, w.qp_result, warm ? &active : nullptr, &deadline);
  }
  // Elastic QP. with_objective = false: pure feasibility (grad term dropped).
  static Status solve_elastic(Workspace& w, const Settings& set, typename Workspace::QpE::Result& out, Scalar weight,
                              bool with_objective, const Deadline& deadline) {
    Scalar bmax = Scalar(1);
    for (int i = 0; i < NX && with_objective; ++i) bmax = std::max(bmax, std::abs(w.B(i, i)));
    // The feasibility QP uses the identity metric: its reduction ~ |violation slope|^2 / 2
    // measures stationarity of the violation independently of the BFGS scaling.
    const Scalar delta = std::cbrt(eps()) * bmax;
    using QpE = typename Workspace::QpE;
    Status st = QpE::setup_from(w.qp, sqp_detail::ElasticQp<Scalar, NX, NE, NI>{w, weight, delta, with_objective}, set.qp);
    if (st != Status::solved) return st;
    const auto active = out.active;
    return QpE::solve(w.qp, set.qp, out, &active, &deadline);
  }
  static Scalar slack_sum(const typename Workspace::QpE::Result& r) {
    Scalar s = Scalar(0);
    for (int i = NX; i < Workspace::NXE; ++i) s += std::max(Scalar(0), r.x(i));
    return s;
  }
  // Each variable's unit for the BFGS model (SqpSettings::bfgs_box_scaling): max(1, its box's
  // width) relative to the smallest of them, so that boxes all alike keep the identity; all 1
  // when off. Recomputed from the bounds rather than kept, to keep the workspace small.
  static Vec bfgs_units(const Workspace& w, bool box_units) {
    Vec u = Vec::Ones();
    if (!box_units) return u;
    for (int i = 0; i < NX; ++i)
      if (std::isfinite(w.xu(i) - w.xl(i))) u(i) = std::max(Scalar(1), w.xu(i) - w.xl(i));
    return u / u.minCoeff();
  }
  // gamma times the identity in the units u: diag(gamma / u_i^2).
  static Hess bfgs_initial(const Vec& u, Scalar gamma) { return (gamma * u.cwiseAbs2().cwiseInverse()).asDiagonal(); }
  static Hess bfgs_initial(const Workspace& w, bool box_units, Scalar gamma) {
    return bfgs_initial(bfgs_units(w, box_units), gamma);
  }
  static void bfgs_update(Workspace& w, bool& scale_first, bool box_units) {
    const Scalar ss = w.s.squaredNorm();
    if (!(ss > Scalar(0))) return;
    Scalar sy = w.s.dot(w.y);
    if (scale_first && sy > Scalar(0)) {
      // Shanno-Phua y'y / s'y, in the variables' units.
      const Vec u = bfgs_units(w, box_units);
      const Scalar gamma = w.y.cwiseProduct(u).squaredNorm() / sy;
      if (std::isfinite(gamma) && gamma > Scalar(0)) w.B = bfgs_initial(u, gamma);
    }
    scale_first = false;
    w.Bs = w.B * w.s;
    const Scalar sBs = w.s.dot(w.Bs);
    if (!(sBs > Scalar(0))) return;
    if (sy < Scalar(0.2) * sBs) {  // Powell damping
      const Scalar theta = Scalar(0.8) * sBs / (sBs - sy);
      w.y = theta * w.y + (Scalar(1) - theta) * w.Bs;
      sy = w.s.dot(w.y);
    }
    if (!(sy > Scalar(0))) return;
    w.B.noalias() -= (w.Bs * w.Bs.transpose()) / sBs;
    w.B.noalias() += (w.y * w.y.transpose()) / sy;
    symmetrize(w.B);
    if (!w.B.allFinite()) w.B.setIdentity();
  }
  // A QP that failed (anything but solved): an iteration cap stays an iteration cap, a spent
  // time budget a time limit, the rest is a numerical failure of the SQP; the QP's status is
  // kept in the result.
  static Status qp_failure(Workspace& w, Result& res, Status qp, int it, int elastic_its) {
    res.qp_status = qp;
    const Status st = qp == Status::iteration_limit || qp == Status::time_limit ? qp : Status::numerical_failure;
    return finish(w, res, st, it, elastic_its);
  }
  static Status finish(Workspace& w, Result& res, Status st, int it, int elastic_its) {
    res.status = st;
    res.evaluation_us = w.evaluation_us;
    res.x = w.x;
    res.lambda_E = w.lE;
    res.lambda_I = w.lI;
    res.z = w.z;
    res.B = w.B;
    res.f = w.ev.f;
    res.max_violation = violation_inf(w, w.ev);
    res.iterations = it;
    res.elastic_iterations = elastic_its;
    return st;
  }
};

}  // namespace fmp
