// fmp::symmetric_eigen (cyclic Jacobi) against the definition and against Eigen's
// SelfAdjointEigenSolver (host only), float and double, including repeated eigenvalues.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>

#include "fmp/linalg/symmetric_eigen.hpp"

TEMPLATE_TEST_CASE("symmetric_eigen diagonalises symmetric matrices", "[linalg]", float, double) {
  using S = TestType;
  const double tol = sizeof(S) == 8 ? 1e-12 : 2e-5;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-3, 3);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<S, 4, 4> A;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j <= i; ++j) A(i, j) = A(j, i) = static_cast<S>(U(rng));
    if (trial % 10 == 0) A = Eigen::Matrix<S, 4, 4>::Identity() * S(2);  // repeated eigenvalues
    if (trial % 10 == 1) A.setZero();
    Eigen::Matrix<S, 4, 1> d;
    Eigen::Matrix<S, 4, 4> V;
    REQUIRE(fmp::symmetric_eigen<S, 4>(A, d, V));
    const double scale = std::max(1.0, static_cast<double>(A.cwiseAbs().maxCoeff()));
    CHECK(static_cast<double>((V * d.asDiagonal() * V.transpose() - A).cwiseAbs().maxCoeff()) <= 10 * tol * scale);
    CHECK(static_cast<double>((V.transpose() * V - Eigen::Matrix<S, 4, 4>::Identity()).cwiseAbs().maxCoeff()) <=
          10 * tol);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 4, 4>> ref(A.template cast<double>());
    Eigen::Matrix<double, 4, 1> sorted = d.template cast<double>();
    std::sort(sorted.data(), sorted.data() + 4);
    CHECK((sorted - ref.eigenvalues()).cwiseAbs().maxCoeff() <= 10 * tol * scale);
  }
  // Not finite: refused.
  Eigen::Matrix<S, 2, 2> B = Eigen::Matrix<S, 2, 2>::Identity();
  B(0, 1) = B(1, 0) = std::numeric_limits<S>::quiet_NaN();
  Eigen::Matrix<S, 2, 1> d2;
  Eigen::Matrix<S, 2, 2> V2;
  CHECK_FALSE(fmp::symmetric_eigen<S, 2>(B, d2, V2));
}
