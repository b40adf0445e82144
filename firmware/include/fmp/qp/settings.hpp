// QP solver settings: tolerances derived from the Scalar type, caps on the work.
#pragma once
#include <cmath>
#include <limits>

#include "fmp/status.hpp"

namespace fmp {

template <typename Scalar>
struct QpSettings {
  static Scalar eps() { return std::numeric_limits<Scalar>::epsilon(); }

  // Cap on active-set changes (each add or drop is one iteration), summed over the
  // proximal outer iterations. Reaching it gives Status::iteration_limit.
  int max_iter = 2000;
  // Cap on proximal-point outer iterations (only used when H is merely semidefinite).
  int max_outer = 1000;
  // Primal feasibility: a row is satisfied when its violation (in units of the row norm)
  // is <= feas_tol * (1 + |bound|).  double: ~4e-10, float: ~7e-5.
  Scalar feas_tol = std::pow(eps(), Scalar(0.6));
  // Dual (stationarity) tolerance of the proximal outer loop, relative to max(1, |g|, |Hx|).
  Scalar opt_tol = std::pow(eps(), Scalar(0.6));
  // A new constraint normal counts as linearly dependent on the active ones when the part of
  // it outside their span is <= dep_tol times its size (in the H metric).
  Scalar dep_tol = std::pow(eps(), Scalar(0.7));
  // Cholesky pivots below pd_tol * max|H_ii| mean "H is only semidefinite": proximal
  // iterations are used then.
  Scalar pd_tol = std::pow(eps(), Scalar(0.5));
  // Proximal weight. 0 = automatic (sqrt(eps) * max(1, max|H_ii|)); > 0 forces it, and forces
  // proximal iterations even for a positive definite H.
  Scalar prox_rho = Scalar(0);
};

template <typename Scalar>
constexpr bool qp_finite_positive(Scalar v) {
  return std::isfinite(v) && v > Scalar(0);
}

// Status::solved when every setting is valid, Status::bad_settings otherwise.
template <typename Scalar>
Status validate(const QpSettings<Scalar>& s) {
  if (s.max_iter < 1 || s.max_outer < 1) return Status::bad_settings;
  if (!qp_finite_positive(s.feas_tol) || !qp_finite_positive(s.opt_tol)) return Status::bad_settings;
  if (!qp_finite_positive(s.dep_tol) || !(s.dep_tol < Scalar(1))) return Status::bad_settings;
  if (!qp_finite_positive(s.pd_tol) || !(s.pd_tol < Scalar(1))) return Status::bad_settings;
  if (!std::isfinite(s.prox_rho) || s.prox_rho < Scalar(0)) return Status::bad_settings;
  return Status::solved;
}

}  // namespace fmp
