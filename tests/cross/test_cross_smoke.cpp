// Target smoke test: runs natively on the host and under qemu-aarch64 in the aarch64 build,
// so the cross toolchain, the emulator hook and the firmware's dependencies (Eigen
// fixed-size, no heap) are proven on the target before the planner's own tests land.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cstring>
#include <limits>

#include "fmp/status.hpp"

TEST_CASE("status strings and values are stable on the target", "[cross]") {
  CHECK(std::strcmp(fmp::to_string(fmp::Status::solved), "solved") == 0);
  CHECK(std::strcmp(fmp::to_string(fmp::Status::capacity_exceeded), "capacity_exceeded") == 0);
  CHECK(static_cast<int>(fmp::Status::numerical_failure) == 7);
  CHECK(fmp::is_ok(fmp::Status::solved));
  CHECK_FALSE(fmp::is_ok(fmp::Status::iteration_limit));
}

TEMPLATE_TEST_CASE("fixed-size Eigen LDLT solve on the target (no heap)", "[cross]", float,
                   double) {
  using T = TestType;
  // SPD system with the exact solution x = (1, -2, 3).
  Eigen::Matrix<T, 3, 3> a;
  a << T(4), T(1), T(0),  //
      T(1), T(3), T(1),   //
      T(0), T(1), T(2);
  const Eigen::Matrix<T, 3, 1> x_true(T(1), T(-2), T(3));
  const Eigen::Matrix<T, 3, 1> b = a * x_true;
  const Eigen::Matrix<T, 3, 1> x = a.ldlt().solve(b);
  const T tol = T(64) * std::numeric_limits<T>::epsilon();
  CHECK((x - x_true).template lpNorm<Eigen::Infinity>() <= tol);
}

TEST_CASE("target data model", "[cross]") {
  CHECK(sizeof(float) == 4);
  CHECK(sizeof(double) == 8);
  CHECK(std::numeric_limits<double>::is_iec559);
  CHECK(std::numeric_limits<float>::is_iec559);
}
