// What a QP solve returns, and the active set used for warm starts.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "fmp/status.hpp"

namespace fmp {

// Which side of each inequality row / bound is active: -1 lower, +1 upper, 0 inactive.
// Equalities (and rows / bounds with l == u) are always active and not listed here.
template <int NV, int NI>
struct QpActiveSet {
  std::array<std::int8_t, NI> ineq{};
  std::array<std::int8_t, NV> bound{};
  void clear() {
    ineq.fill(0);
    bound.fill(0);
  }
};

// Multiplier convention (as OSQP): H x + g + A_eq' y_eq + C' y_in + y_bound = 0, with
// y_in, y_bound <= 0 where the lower side is active and >= 0 where the upper side is.
template <typename Scalar, int NV, int NE, int NI>
struct QpResult {
  Status status = Status::numerical_failure;
  Eigen::Matrix<Scalar, NV, 1> x = Eigen::Matrix<Scalar, NV, 1>::Zero();
  Eigen::Matrix<Scalar, NE, 1> y_eq = Eigen::Matrix<Scalar, NE, 1>::Zero();
  Eigen::Matrix<Scalar, NI, 1> y_in = Eigen::Matrix<Scalar, NI, 1>::Zero();
  Eigen::Matrix<Scalar, NV, 1> y_bound = Eigen::Matrix<Scalar, NV, 1>::Zero();
  Scalar objective = Scalar(0);   // 1/2 x'Hx + g'x at x
  Scalar max_violation = Scalar(0);  // largest absolute constraint violation at x
  int iterations = 0;             // active-set changes
  int outer_iterations = 0;       // proximal iterations (1 when H is positive definite)
  QpActiveSet<NV, NI> active{};
};

}  // namespace fmp
