// The dense QP (fmp/qp.hpp) on problems with a closed-form optimum, float and double.
#include "checks.hpp"

#ifdef FMP_SELFTEST_HAVE_QP
#include <limits>

#include "fmp/qp.hpp"

namespace fmp::selftest {
namespace {

// Nocedal & Wright, Example 16.4: min (x1-1)^2 + (x2-2.5)^2 s.t. three half-planes, x >= 0.
// Optimum x* = (1.4, 1.7), with the first row active; 1/2 x'Hx + g'x = -6.45 there.
template <typename T>
QpProblem<T, 2, 0, 3> nw_16_4() {
  QpProblem<T, 2, 0, 3> p;
  p.H << T(2), T(0), T(0), T(2);
  p.g << T(-2), T(-5);
  p.C << T(1), T(-2),  //
      T(-1), T(-2),    //
      T(-1), T(2);
  p.l << T(-2), T(-6), T(-2);
  p.xl.setZero();
  return p;
}

// min 1/2 |x|^2 s.t. x1 + x2 + x3 = 1: x* = (1/3, 1/3, 1/3), y_eq = -1/3, f* = 1/6.
template <typename T>
QpProblem<T, 3, 1, 0> simplex_projection() {
  QpProblem<T, 3, 1, 0> p;
  p.H.setIdentity();
  p.A_eq << T(1), T(1), T(1);
  p.b_eq << T(1);
  return p;
}

// min 1/2 |x - (2, -3)|^2 s.t. 0 <= x <= 1: x* = (1, 0), f* = 1/2 - 2 = -1.5.
template <typename T>
QpProblem<T, 2, 0, 0> box_projection() {
  QpProblem<T, 2, 0, 0> p;
  p.H.setIdentity();
  p.g << T(-2), T(3);
  p.xl.setZero();
  p.xu.setOnes();
  return p;
}

template <typename T>
double tol() {
  return std::numeric_limits<T>::epsilon() > 1e-10 ? 1e-4 : 1e-9;
}

template <typename T>
void check_qp(Checker& c) {
  const double t = tol<T>();
  {
    QpSolver<T, 2, 0, 3> solver;
    typename QpSolver<T, 2, 0, 3>::Result res;
    c.status(solver.setup(nw_16_4<T>(), QpSettings<T>{}), Status::solved, "N&W 16.4 setup");
    c.status(solver.solve(res), Status::solved, "N&W 16.4 solve");
    c.near(static_cast<double>(res.x(0)), 1.4, t, "N&W 16.4 x1");
    c.near(static_cast<double>(res.x(1)), 1.7, t, "N&W 16.4 x2");
    c.near(static_cast<double>(res.objective), -6.45, 10 * t, "N&W 16.4 objective");
  }
  {
    QpSolver<T, 3, 1, 0> solver;
    typename QpSolver<T, 3, 1, 0>::Result res;
    c.status(solver.setup(simplex_projection<T>(), QpSettings<T>{}), Status::solved,
             "simplex setup");
    c.status(solver.solve(res), Status::solved, "simplex solve");
    for (int i = 0; i < 3; ++i) c.near(static_cast<double>(res.x(i)), 1.0 / 3, t, "simplex x");
    c.near(static_cast<double>(res.y_eq(0)), -1.0 / 3, t, "simplex y_eq");
    c.near(static_cast<double>(res.objective), 1.0 / 6, t, "simplex objective");
  }
  {
    QpSolver<T, 2, 0, 0> solver;
    typename QpSolver<T, 2, 0, 0>::Result res;
    c.status(solver.setup(box_projection<T>(), QpSettings<T>{}), Status::solved, "box setup");
    c.status(solver.solve(res), Status::solved, "box solve");
    c.near(static_cast<double>(res.x(0)), 1.0, t, "box x1");
    c.near(static_cast<double>(res.x(1)), 0.0, t, "box x2");
    c.near(static_cast<double>(res.objective), -1.5, t, "box objective");
  }
  {
    QpSolver<T, 2, 0, 3> solver;
    QpSettings<T> bad;
    bad.max_iter = 0;
    c.status(solver.setup(nw_16_4<T>(), bad), Status::bad_settings, "invalid settings");
  }
}

template <typename T>
void measure_qp(Meter& m) {
  QpSolver<T, 2, 0, 3> solver;
  typename QpSolver<T, 2, 0, 3>::Result res;
  const auto problem = nw_16_4<T>();
  Status st = Status::numerical_failure;
  m.measure("setup", [&] { st = solver.setup(problem, QpSettings<T>{}); });
  m.measure("solve", [&] { st = solver.solve(res); });
  keep(st);
  keep(res);
}

}  // namespace

void check_qp_float(Checker& c) { check_qp<float>(c); }
void check_qp_double(Checker& c) { check_qp<double>(c); }
void measure_qp_float(Meter& m) { measure_qp<float>(m); }
void measure_qp_double(Meter& m) { measure_qp<double>(m); }

}  // namespace fmp::selftest
#endif
