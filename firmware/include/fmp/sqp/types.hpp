// SQP problem concept, settings, start point, result.
//
// Problem concept (sizes compile-time):
//   struct MyNlp {
//     using Scalar = double;
//     static constexpr int NX = 2, NE = 1, NI = 1;   // variables, equalities, inequalities
//     // simple bounds (+-inf allowed)
//     void bounds(Eigen::Matrix<Scalar, NX, 1>& xl, Eigen::Matrix<Scalar, NX, 1>& xu) const;
//     // f, grad f, c_E(x) (= 0), J_E, c_I(x) (>= 0, the Hock-Schittkowski sign), J_I.
//     // Return false if x cannot be evaluated.
//     bool evaluate(const Eigen::Matrix<Scalar, NX, 1>& x, fmp::NlpEvaluation<Scalar, NX, NE, NI>& e) const;
//     // Optional (SqpSettings::hessian = SqpHessian::exact): a symmetric positive definite
//     // model of the Lagrangian Hessian grad^2 (f - lambda_E'c_E - lambda_I'c_I) at x, e.g. the
//     // exact one with its negative curvature removed. Return false if it cannot be evaluated.
//     bool hessian(const Eigen::Matrix<Scalar, NX, 1>& x, const Eigen::Matrix<Scalar, NE, 1>& lambda_E,
//                  const Eigen::Matrix<Scalar, NI, 1>& lambda_I, Eigen::Matrix<Scalar, NX, NX>& H) const;
//   };
// Multiplier convention: grad f = J_E' lambda_E + J_I' lambda_I + z, lambda_I >= 0, z >= 0 at
// an active lower bound and <= 0 at an active upper bound.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>

#include "fmp/qp/settings.hpp"
#include "fmp/status.hpp"

namespace fmp {

template <typename Scalar, int NX, int NE, int NI>
struct NlpEvaluation {
  Scalar f = Scalar(0);
  Eigen::Matrix<Scalar, NX, 1> grad = Eigen::Matrix<Scalar, NX, 1>::Zero();
  Eigen::Matrix<Scalar, NE, 1> cE = Eigen::Matrix<Scalar, NE, 1>::Zero();
  Eigen::Matrix<Scalar, NE, NX> JE = Eigen::Matrix<Scalar, NE, NX>::Zero();
  Eigen::Matrix<Scalar, NI, 1> cI = Eigen::Matrix<Scalar, NI, 1>::Zero();
  Eigen::Matrix<Scalar, NI, NX> JI = Eigen::Matrix<Scalar, NI, NX>::Zero();
};

// Where the QP's Hessian comes from: a damped BFGS approximation (any problem), or the
// problem's own hessian() (second derivatives; far fewer iterations where they are cheap).
enum class SqpHessian : std::uint8_t { bfgs = 0, exact = 1 };

// The weights of the l1 merit function: one weight for every row, never decreased, or one
// weight per row that follows its own multiplier by Powell's rule (as SLSQP does), or the
// rule that measured best with the Hessian mode (automatic: per row with BFGS, one weight
// with the exact Hessian).
enum class SqpPenalty : std::uint8_t { monotone = 0, per_row = 1, automatic = 2 };

template <typename Scalar>
struct SqpSettings {
  static Scalar eps() { return std::numeric_limits<Scalar>::epsilon(); }
  // SQP iterations (QP solves + line search). A general-purpose cap: HS106 with the exact
  // Hessian converges linearly and needs 269. Real-time callers set their own (the planner: 100).
  int max_iter = 500;
  SqpHessian hessian = SqpHessian::bfgs;
  // Stationarity and complementarity, relative to max(1, |multipliers|_inf).
  // double: ~1.5e-8, float: ~3.5e-4.
  Scalar tol_opt = std::sqrt(eps());
  // Max constraint violation (absolute). double: ~4e-10, float: ~7e-5.
  Scalar tol_feas = std::pow(eps(), Scalar(0.6));
  std::uint64_t time_budget_us = 0;  // 0: no time budget
  Scalar penalty_init = Scalar(1);   // initial l1 penalty weight (raised as needed; per row also lowered)
  // Per row: a row whose multiplier is small is not priced at the largest one, so the steps
  // that bend it slightly are not cut to nothing (HS116 with BFGS crept for 500 iterations
  // with one weight of 2e4 on every row), and weights fall as the multipliers do (HS46 with
  // BFGS, multipliers near 1e-9). The exact Hessian's Newton steps do not creep, and per-row
  // weights let HS116's exact first steps cross to another local minimum: automatic uses one
  // weight there. Elastic steps keep the one weight of their QP either way.
  SqpPenalty penalty = SqpPenalty::automatic;
  // Cap on the penalty weight; multipliers beyond it switch to elastic mode.
  // double: ~6.7e7, float: ~2.9e3.
  Scalar penalty_max = Scalar(1) / std::sqrt(eps());
  Scalar armijo = Scalar(1e-4);      // sufficient decrease factor, in (0, 0.5)
  int max_backtracks = 40;           // line search halvings
  // Stall test of elastic mode: after stall_iters consecutive elastic iterations whose l1
  // violation fell by less than the fraction stall_reduction in total, the point is taken as
  // a (local) least-violation point and the problem is declared Status::infeasible.
  // stall_iters = 0 disables the test.
  // Elastic mode also declares Status::infeasible when the best linearised reduction of the
  // l1 violation is at most tol_infeasible times the violation (a stationary point of the
  // violation to that relative accuracy).
  Scalar tol_infeasible = Scalar(1e-6);
  int stall_iters = 6;
  Scalar stall_reduction = Scalar(0.02);
  // Early abandon (off unless abandon_violation is finite): at iteration abandon_iter, a solve
  // that has spent at least abandon_elastic iterations in elastic mode and whose max violation
  // is still >= abandon_violation stops with Status::infeasible. For a second attempt at a
  // problem already declared infeasible: it is heading for the same least-violation point.
  int abandon_iter = 3;
  int abandon_elastic = 3;
  Scalar abandon_violation = std::numeric_limits<Scalar>::infinity();
  // Exact Hessian, with a problem that has evaluate_with_hessian: the full-step trial of each
  // line search is evaluated with its derivatives and Hessian in one pass. Accepted (most
  // steps are), it is the next iteration's evaluation, and the values-only trial pass is
  // saved; rejected, it costs a Hessian pass more than a values-only trial. Same iterates
  // either way.
  bool speculative_step = true;
  // Cold starts (no multipliers): the start is moved this far inside each finite bound,
  // relative to max(1, |bound|) and at most this fraction of the interval, as Ipopt does. A
  // start on a bound along which the objective is flat is otherwise never moved off it, even
  // where that bound is a saddle. 0: the start is only projected onto the bounds.
  Scalar bound_push = Scalar(0.01);
  // BFGS: the initial and reset model is diag(gamma / u_i^2), u_i = max(1, xu_i - xl_i) for a
  // variable with both bounds finite (1 otherwise), divided by the smallest u_j: a variable
  // with a wide box is measured in units of its box, and a problem whose boxes are all alike
  // keeps gamma times the identity. Boxes narrower than 1 count as 1 (raising their curvature
  // instead cost HS116 its first QP in float). Off: gamma times the identity.
  bool bfgs_box_scaling = true;
  // Exact Hessian: the line search's first trial moves no variable by more than
  // exact_step_limit (1 + |x|_inf), like SNOPT's major step limit. hessian() floors negative
  // curvature, so along such a direction the QP model is nearly flat and its step length says
  // nothing about the function: HS56 runs away on its first step without the limit. BFGS
  // curvature is measured, and it needs its long steps (a limit cost HS64 its optimum), so it
  // is not limited. 0: no limit.
  Scalar exact_step_limit = Scalar(1);
  QpSettings<Scalar> qp{};           // settings of the QP subproblems
};

template <typename Scalar>
Status validate(const SqpSettings<Scalar>& s) {
  if (s.max_iter < 1 || s.max_backtracks < 1 || s.stall_iters < 0) return Status::bad_settings;
  if (s.abandon_iter < 1 || s.abandon_elastic < 0 || std::isnan(s.abandon_violation)) return Status::bad_settings;
  if (s.hessian != SqpHessian::bfgs && s.hessian != SqpHessian::exact) return Status::bad_settings;
  if (s.penalty != SqpPenalty::monotone && s.penalty != SqpPenalty::per_row && s.penalty != SqpPenalty::automatic)
    return Status::bad_settings;
  if (!(s.stall_reduction >= Scalar(0) && s.stall_reduction < Scalar(1))) return Status::bad_settings;
  if (!(s.tol_infeasible >= Scalar(0) && s.tol_infeasible < Scalar(1))) return Status::bad_settings;
  if (!qp_finite_positive(s.tol_opt) || !qp_finite_positive(s.tol_feas)) return Status::bad_settings;
  if (!qp_finite_positive(s.penalty_init) || !qp_finite_positive(s.penalty_max) ||
      s.penalty_init > s.penalty_max)
    return Status::bad_settings;
  if (!(s.armijo > Scalar(0) && s.armijo < Scalar(0.5))) return Status::bad_settings;
  if (!(s.bound_push >= Scalar(0) && s.bound_push < Scalar(0.5))) return Status::bad_settings;
  if (!(s.exact_step_limit >= Scalar(0))) return Status::bad_settings;  // NaN too
  return validate(s.qp);
}

// Start point; optional multipliers and Hessian approximation (warm start, e.g. from a
// previous SqpResult shifted by one step: see SqpStart::from).
template <typename Scalar, int NX, int NE, int NI>
struct SqpStart {
  Eigen::Matrix<Scalar, NX, 1> x = Eigen::Matrix<Scalar, NX, 1>::Zero();
  bool has_multipliers = false;
  Eigen::Matrix<Scalar, NE, 1> lambda_E = Eigen::Matrix<Scalar, NE, 1>::Zero();
  Eigen::Matrix<Scalar, NI, 1> lambda_I = Eigen::Matrix<Scalar, NI, 1>::Zero();
  Eigen::Matrix<Scalar, NX, 1> z = Eigen::Matrix<Scalar, NX, 1>::Zero();
  bool has_hessian = false;  // B must be symmetric positive definite
  Eigen::Matrix<Scalar, NX, NX> B = Eigen::Matrix<Scalar, NX, NX>::Identity();

  template <class Result>
  static SqpStart from(const Result& r) {
    SqpStart s;
    s.x = r.x;
    s.has_multipliers = true;
    s.lambda_E = r.lambda_E;
    s.lambda_I = r.lambda_I;
    s.z = r.z;
    s.has_hessian = true;
    s.B = r.B;
    return s;
  }
};

template <typename Scalar, int NX, int NE, int NI>
struct SqpResult {
  Status status = Status::numerical_failure;
  Eigen::Matrix<Scalar, NX, 1> x = Eigen::Matrix<Scalar, NX, 1>::Zero();
  Eigen::Matrix<Scalar, NE, 1> lambda_E = Eigen::Matrix<Scalar, NE, 1>::Zero();
  Eigen::Matrix<Scalar, NI, 1> lambda_I = Eigen::Matrix<Scalar, NI, 1>::Zero();
  Eigen::Matrix<Scalar, NX, 1> z = Eigen::Matrix<Scalar, NX, 1>::Zero();  // bound multipliers
  Eigen::Matrix<Scalar, NX, NX> B = Eigen::Matrix<Scalar, NX, NX>::Identity();  // final BFGS
  Scalar f = Scalar(0);
  Scalar max_violation = Scalar(0);  // max |c_E|, max(0, -c_I), bound violation
  Scalar stationarity = Scalar(0);   // |grad L|_inf / max(1, |multipliers|_inf)
  Scalar complementarity = Scalar(0);
  Scalar penalty = Scalar(0);        // final l1 penalty weight (per row: the largest, or the elastic one)
  int iterations = 0;
  int elastic_iterations = 0;
  // When a QP subproblem failed and ended the solve (status iteration_limit or
  // numerical_failure), the QP's own status; solved otherwise.
  Status qp_status = Status::solved;
  // Budgeted solves: how long the last evaluation of the derivatives took on the solve's
  // clock (0 otherwise). A caller can skip a solve that its remaining budget cannot start.
  std::uint64_t evaluation_us = 0;
};

}  // namespace fmp
