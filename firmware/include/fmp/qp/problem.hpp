// The dense convex QP, in fixed-capacity storage:
//   minimize    1/2 x'H x + g'x
//   subject to  A_eq x  = b_eq            (ne rows)
//               l <= C x <= u             (ni rows, two-sided, +-inf allowed)
//               xl <= x <= xu             (n simple bounds, +-inf allowed)
// Capacities NV, NE, NI are compile-time; the actual n <= NV, ne <= NE, ni <= NI are data.
// Only the leading n x n / ne x n / ni x n blocks are read.
#pragma once
#include <Eigen/Core>
#include <limits>

namespace fmp {

template <typename Scalar, int NV, int NE, int NI>
struct QpProblem {
  static_assert(NV >= 1 && NE >= 0 && NI >= 0, "QP capacities");
  int n = NV;
  int ne = NE;
  int ni = NI;
  Eigen::Matrix<Scalar, NV, NV> H = Eigen::Matrix<Scalar, NV, NV>::Zero();
  Eigen::Matrix<Scalar, NV, 1> g = Eigen::Matrix<Scalar, NV, 1>::Zero();
  Eigen::Matrix<Scalar, NE, NV> A_eq = Eigen::Matrix<Scalar, NE, NV>::Zero();
  Eigen::Matrix<Scalar, NE, 1> b_eq = Eigen::Matrix<Scalar, NE, 1>::Zero();
  Eigen::Matrix<Scalar, NI, NV> C = Eigen::Matrix<Scalar, NI, NV>::Zero();
  Eigen::Matrix<Scalar, NI, 1> l =
      Eigen::Matrix<Scalar, NI, 1>::Constant(-std::numeric_limits<Scalar>::infinity());
  Eigen::Matrix<Scalar, NI, 1> u =
      Eigen::Matrix<Scalar, NI, 1>::Constant(std::numeric_limits<Scalar>::infinity());
  Eigen::Matrix<Scalar, NV, 1> xl =
      Eigen::Matrix<Scalar, NV, 1>::Constant(-std::numeric_limits<Scalar>::infinity());
  Eigen::Matrix<Scalar, NV, 1> xu =
      Eigen::Matrix<Scalar, NV, 1>::Constant(std::numeric_limits<Scalar>::infinity());
};

}  // namespace fmp
