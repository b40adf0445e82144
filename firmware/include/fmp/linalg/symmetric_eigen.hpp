// Eigendecomposition of a small symmetric matrix by cyclic Jacobi rotations: A = V diag(d) V'.
// Fixed size, no heap (Eigen's SelfAdjointEigenSolver references malloc through its
// dynamic-size code paths, which the bare-metal no-heap link check rejects), bounded work.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace fmp {

// Returns false if the off-diagonal part did not vanish (relative to |A|) within max_sweeps
// sweeps or A is not finite; d and V are then still the last (finite) iterate.
template <typename Scalar, int N>
bool symmetric_eigen(const Eigen::Matrix<Scalar, N, N>& A, Eigen::Matrix<Scalar, N, 1>& d,
                     Eigen::Matrix<Scalar, N, N>& V, int max_sweeps = 16) noexcept {
  static_assert(N >= 1, "size");
  Eigen::Matrix<Scalar, N, N> a = Scalar(0.5) * (A + A.transpose());
  V.setIdentity();
  if (!a.allFinite()) {
    d = a.diagonal();
    return false;
  }
  const Scalar scale = std::max(a.cwiseAbs().maxCoeff(), std::numeric_limits<Scalar>::min());
  const Scalar tol = std::numeric_limits<Scalar>::epsilon() * scale;
  bool converged = false;
  for (int sweep = 0; sweep < max_sweeps && !converged; ++sweep) {
    converged = true;
    for (int p = 0; p < N - 1; ++p) {
      for (int q = p + 1; q < N; ++q) {
        const Scalar apq = a(p, q);
        if (std::abs(apq) <= tol) continue;
        converged = false;
        // Rotation that zeroes a(p, q) (Golub & Van Loan, Algorithm 8.5.1).
        const Scalar theta = (a(q, q) - a(p, p)) / (Scalar(2) * apq);
        const Scalar t = (theta >= Scalar(0) ? Scalar(1) : Scalar(-1)) /
                         (std::abs(theta) + std::sqrt(Scalar(1) + theta * theta));
        const Scalar c = Scalar(1) / std::sqrt(Scalar(1) + t * t), s = t * c;
        for (int k = 0; k < N; ++k) {  // a = J' a J, columns then rows
          const Scalar akp = a(k, p), akq = a(k, q);
          a(k, p) = c * akp - s * akq;
          a(k, q) = s * akp + c * akq;
        }
        for (int k = 0; k < N; ++k) {
          const Scalar apk = a(p, k), aqk = a(q, k);
          a(p, k) = c * apk - s * aqk;
          a(q, k) = s * apk + c * aqk;
        }
        a(p, q) = a(q, p) = Scalar(0);
        for (int k = 0; k < N; ++k) {
          const Scalar vkp = V(k, p), vkq = V(k, q);
          V(k, p) = c * vkp - s * vkq;
          V(k, q) = s * vkp + c * vkq;
        }
      }
    }
  }
  d = a.diagonal();
  return converged;
}

}  // namespace fmp
