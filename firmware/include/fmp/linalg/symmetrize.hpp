// The symmetric part (A + A')/2 of a square matrix, in place.
#pragma once
#include <Eigen/Core>

namespace fmp {

// Written out pairwise: `A = 0.5 * (A + A.transpose())` reads A while it writes it (Eigen
// evaluates the expression coefficient by coefficient into A), so it only shrinks the
// asymmetry instead of removing it.
template <class Derived>
void symmetrize(Eigen::MatrixBase<Derived>& A) noexcept {
  using Scalar = typename Derived::Scalar;
  using Index = Eigen::Index;
  for (Index j = 1; j < A.cols(); ++j)
    for (Index i = 0; i < j; ++i) {
      const Scalar v = Scalar(0.5) * (A(i, j) + A(j, i));
      A(i, j) = v;
      A(j, i) = v;
    }
}

}  // namespace fmp
