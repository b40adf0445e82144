// Status vocabulary, the FPU and fixed-size Eigen on the target.
#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <limits>

#include "checks.hpp"
#include "fmp/status.hpp"

namespace fmp::selftest {

void check_status_strings(Checker& c) {
  struct Row {
    Status s;
    int value;
    const char* text;
  };
  constexpr Row rows[] = {
      {Status::solved, 0, "solved"},
      {Status::infeasible, 1, "infeasible"},
      {Status::unbounded, 2, "unbounded"},
      {Status::iteration_limit, 3, "iteration_limit"},
      {Status::time_limit, 4, "time_limit"},
      {Status::bad_input, 5, "bad_input"},
      {Status::bad_settings, 6, "bad_settings"},
      {Status::numerical_failure, 7, "numerical_failure"},
      {Status::capacity_exceeded, 8, "capacity_exceeded"},
  };
  for (const Row& r : rows) {
    c.expect(static_cast<int>(r.s) == r.value, r.text);
    c.expect(std::strcmp(to_string(r.s), r.text) == 0, r.text);
  }
  c.expect(is_ok(Status::solved) && !is_ok(Status::time_limit), "is_ok");
}

void check_fpu(Checker& c) {
  static_assert((__ARM_FP & 0x8) != 0, "built without a double-precision FPU");
  const std::uint32_t cpacr = *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);
  c.expect(((cpacr >> 20) & 0xFu) == 0xFu, "CPACR grants CP10/CP11");
  // Computed at run time (volatile input): hardware vsqrt.f64 / vsqrt.f32.
  volatile double two = 2.0;
  volatile float twof = 2.0f;
  const double r = std::sqrt(two);
  const float rf = std::sqrt(static_cast<float>(twof));
  c.near(r * r, 2.0, 4.0 * std::numeric_limits<double>::epsilon(), "sqrt(2)^2 double");
  c.near(static_cast<double>(rf * rf), 2.0, 4.0 * std::numeric_limits<float>::epsilon(),
         "sqrt(2)^2 float");
  c.expect(std::isinf(two / (two - 2.0)), "IEEE division by zero gives inf");
}

template <typename T>
static void check_ldlt(Checker& c) {
  // SPD system with the exact solution x = (1, -2, 3).
  Eigen::Matrix<T, 3, 3> a;
  a << T(4), T(1), T(0),  //
      T(1), T(3), T(1),   //
      T(0), T(1), T(2);
  const Eigen::Matrix<T, 3, 1> x_true(T(1), T(-2), T(3));
  const Eigen::Matrix<T, 3, 1> b = a * x_true;
  const Eigen::Matrix<T, 3, 1> x = a.ldlt().solve(b);
  const double tol = 64.0 * static_cast<double>(std::numeric_limits<T>::epsilon());
  c.near(static_cast<double>((x - x_true).template lpNorm<Eigen::Infinity>()), 0.0, tol,
         "|x - x*|_inf");
}

void check_eigen_ldlt_float(Checker& c) { check_ldlt<float>(c); }
void check_eigen_ldlt_double(Checker& c) { check_ldlt<double>(c); }

}  // namespace fmp::selftest
