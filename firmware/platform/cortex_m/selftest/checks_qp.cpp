// The dense QP (fmp/qp.hpp) on problems with a closed-form optimum, float and double, and its
// instructions per solve on random QPs of the planner's sizes.
#include "checks.hpp"

#ifdef FMP_SELFTEST_HAVE_QP
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "fmp/qp.hpp"
#include "splitmix.hpp"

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

// Random dense QPs of the planner's sizes, on the recipe of bench_qp_peers (issue 18): n
// variables, n/2 dense equalities, n dense inequalities C x >= d, bounds -1 <= x <= 1;
// H = M M'/n + 0.1 I with M normal, g normal (sd 2), rows normal and consistent at a point
// uniform in [-0.5, 0.5]^n, each inequality with a slack uniform in [0, 0.5] there.
// splitmix64 and Box-Muller from a fixed seed (splitmix.hpp): every run solves the same problems.
template <typename T, int N>
void random_qp(std::uint64_t& rng, QpProblem<T, N, N / 2, N>& p) {
  double M[N][N], xf[N];
  for (auto& row : M)
    for (double& v : row) v = splitmix_normal(rng) / std::sqrt(double(N));
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      double h = i == j ? 0.1 : 0.0;
      for (int k = 0; k < N; ++k) h += M[i][k] * M[j][k];
      p.H(i, j) = static_cast<T>(h);
    }
  for (int i = 0; i < N; ++i) p.g(i) = static_cast<T>(2 * splitmix_normal(rng));
  for (double& v : xf) v = splitmix_uniform(rng) - 0.5;
  p.xl.setConstant(T(-1));
  p.xu.setConstant(T(1));
  for (int e = 0; e < N / 2; ++e) {
    double b = 0;
    for (int j = 0; j < N; ++j) {
      const double a = splitmix_normal(rng);
      p.A_eq(e, j) = static_cast<T>(a);
      b += static_cast<double>(p.A_eq(e, j)) * xf[j];
    }
    p.b_eq(e) = static_cast<T>(b);
  }
  for (int c = 0; c < N; ++c) {
    double d = 0;
    for (int j = 0; j < N; ++j) {
      p.C(c, j) = static_cast<T>(splitmix_normal(rng));
      d += static_cast<double>(p.C(c, j)) * xf[j];
    }
    p.l(c) = static_cast<T>(d - 0.5 * splitmix_uniform(rng));
    p.u(c) = std::numeric_limits<T>::infinity();
  }
}

// The largest violation of the problem's constraints at x.
template <typename T, int N>
double violation(const QpProblem<T, N, N / 2, N>& p, const Eigen::Matrix<T, N, 1>& x) {
  double v = 0;
  for (int e = 0; e < N / 2; ++e) v = std::max(v, std::abs(double(p.A_eq.row(e).dot(x)) - double(p.b_eq(e))));
  for (int c = 0; c < N; ++c) v = std::max(v, double(p.l(c)) - double(p.C.row(c).dot(x)));
  for (int i = 0; i < N; ++i) v = std::max({v, double(p.xl(i)) - double(x(i)), double(x(i)) - double(p.xu(i))});
  return v;
}

constexpr int kRandomQps = 50;

// Instructions per cold solve (setup + solve) over kRandomQps problems of size N. Each must be
// solved at a feasible point; any other outcome is a failure of the measurement.
template <typename T, int N>
void measure_qp_random(Meter& m) {
  using Solver = QpSolver<T, N, N / 2, N>;
  static Solver solver;
  static typename Solver::Problem problem;
  static typename Solver::Result res;
  static std::uint64_t counts[kRandomQps];
  std::uint64_t rng = 0x51A7E5EEDull + N;
  int iterations[kRandomQps];
  int solved = 0;
  for (int k = 0; k < kRandomQps; ++k) {
    random_qp<T, N>(rng, problem);
    Status st = Status::numerical_failure;
    counts[k] = m.count([&] {
      st = solver.setup(problem, QpSettings<T>{});
      if (st == Status::solved) st = solver.solve(res);
    });
    keep(res);
    iterations[k] = res.iterations;
    const double tol = std::numeric_limits<T>::epsilon() > 1e-10 ? 1e-3 : 1e-8;
    if (st == Status::solved && violation<T, N>(problem, res.x) <= tol) ++solved;
  }
  if (solved != kRandomQps) m.fail("a random QP was not solved at a feasible point");
  std::sort(counts, counts + kRandomQps);
  std::sort(iterations, iterations + kRandomQps);
  cortex_m::Line line;
  line << "  measure " << m.name() << "/n = " << N << ", " << N / 2 << " equalities, " << N
       << " inequalities, bounds, setup + solve: " << static_cast<unsigned>(solved) << " of "
       << static_cast<unsigned>(kRandomQps) << " solved, median " << counts[kRandomQps / 2] << ", p90 "
       << counts[(9 * kRandomQps) / 10] << ", max " << counts[kRandomQps - 1]
       << (m.icount() ? " instructions" : " ticks") << "; active-set changes median "
       << iterations[kRandomQps / 2] << ", max " << iterations[kRandomQps - 1];
  line.flush();
}

template <typename T>
void measure_qp_random_sizes(Meter& m) {
  measure_qp_random<T, 14>(m);
  measure_qp_random<T, 20>(m);
  measure_qp_random<T, 26>(m);
}

}  // namespace

void check_qp_float(Checker& c) { check_qp<float>(c); }
void check_qp_double(Checker& c) { check_qp<double>(c); }
void measure_qp_float(Meter& m) { measure_qp<float>(m); }
void measure_qp_double(Meter& m) { measure_qp<double>(m); }
void measure_qp_random_float(Meter& m) { measure_qp_random_sizes<float>(m); }
void measure_qp_random_double(Meter& m) { measure_qp_random_sizes<double>(m); }

}  // namespace fmp::selftest
#endif
