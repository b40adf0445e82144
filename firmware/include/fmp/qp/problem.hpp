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

// What QpSolver::setup reads: QpProblem through this view, or any other type with the same
// accessors, e.g. one that assembles the data from the caller's own storage (the SQP's
// subproblems) so that no QpProblem copy of it has to exist. Entries are read once each.
//   int n(), ne(), ni();  Scalar H(i, j), g(i), A_eq(i, j), b_eq(i), C(i, j), l(i), u(i),
//   xl(i), xu(i)   (i, j < n, ne, ni as applicable)
template <typename Scalar, int NV, int NE, int NI>
struct QpProblemView {
  const QpProblem<Scalar, NV, NE, NI>& p;
  int n() const { return p.n; }
  int ne() const { return p.ne; }
  int ni() const { return p.ni; }
  Scalar H(int i, int j) const { return p.H(i, j); }
  Scalar g(int i) const { return p.g(i); }
  Scalar A_eq(int i, int j) const { return p.A_eq(i, j); }
  Scalar b_eq(int i) const { return p.b_eq(i); }
  Scalar C(int i, int j) const { return p.C(i, j); }
  Scalar l(int i) const { return p.l(i); }
  Scalar u(int i) const { return p.u(i); }
  Scalar xl(int i) const { return p.xl(i); }
  Scalar xu(int i) const { return p.xu(i); }
};

}  // namespace fmp
