// API contract: settings validation, bad input, capacity, iteration cap, update, warm start.
#include <catch2/catch.hpp>
#include <cstdio>

#include "qp_test_util.hpp"

namespace {
using S = fmp::QpSolver<double, 3, 1, 2>;

S::Problem small_problem() {
  S::Problem p;  // min 1/2|x|^2 - x1 - x2 s.t. x1+x2+x3 = 1, 0 <= x1 - x2 <= 0.5, x >= -1
  p.H.setIdentity();
  p.g << -1, -1, 0;
  p.A_eq << 1, 1, 1;
  p.b_eq << 1;
  p.ni = 1;
  p.C.row(0) << 1, -1, 0;
  p.l(0) = 0;
  p.u(0) = 0.5;
  p.xl.setConstant(-1);
  return p;
}
}  // namespace

TEST_CASE("QP settings: every invalid setting is rejected with bad_settings", "[qp][api]") {
  using Set = fmp::QpSettings<double>;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(fmp::validate(Set{}) == fmp::Status::solved);
  CHECK(fmp::validate(fmp::QpSettings<float>{}) == fmp::Status::solved);
  auto bad = [](Set s) {
    static S solver;
    S::Result r;
    CHECK(fmp::validate(s) == fmp::Status::bad_settings);
    CHECK(solver.setup(small_problem(), s) == fmp::Status::bad_settings);
    CHECK(solver.solve(r) == fmp::Status::bad_settings);
    CHECK(r.status == fmp::Status::bad_settings);
  };
  Set s;
  s.max_iter = 0; bad(s); s = Set{};
  s.max_iter = -3; bad(s); s = Set{};
  s.max_outer = 0; bad(s); s = Set{};
  for (double v : {0.0, -1e-9, nan, inf}) {
    s.feas_tol = v; bad(s); s = Set{};
    s.opt_tol = v; bad(s); s = Set{};
    s.dep_tol = v; bad(s); s = Set{};
    s.pd_tol = v; bad(s); s = Set{};
  }
  s.dep_tol = 1; bad(s); s = Set{};
  s.pd_tol = 2; bad(s); s = Set{};
  s.prox_rho = -1; bad(s); s = Set{};
  s.prox_rho = nan; bad(s); s = Set{};
  s.prox_rho = inf; bad(s); s = Set{};
}

TEST_CASE("QP bad input and capacity", "[qp][api]") {
  S solver;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  S::Result r;
  CHECK(solver.solve(r) == fmp::Status::bad_input);  // before any setup
  auto expect = [&](const S::Problem& p, fmp::Status st) { CHECK(solver.setup(p, {}) == st); };
  S::Problem p = small_problem();
  expect(p, fmp::Status::solved);
  p.H(0, 1) = nan; p.H(1, 0) = nan; expect(p, fmp::Status::bad_input); p = small_problem();
  p.H(0, 1) = 0.5; expect(p, fmp::Status::bad_input); p = small_problem();  // not symmetric
  p.g(2) = inf; expect(p, fmp::Status::bad_input); p = small_problem();
  p.A_eq(0, 0) = nan; expect(p, fmp::Status::bad_input); p = small_problem();
  p.b_eq(0) = inf; expect(p, fmp::Status::bad_input); p = small_problem();
  p.C(0, 1) = inf; expect(p, fmp::Status::bad_input); p = small_problem();
  p.l(0) = nan; expect(p, fmp::Status::bad_input); p = small_problem();
  p.l(0) = inf; expect(p, fmp::Status::bad_input); p = small_problem();
  p.u(0) = -inf; expect(p, fmp::Status::bad_input); p = small_problem();
  p.xu(1) = nan; expect(p, fmp::Status::bad_input); p = small_problem();
  p.H(2, 2) = -1; expect(p, fmp::Status::bad_input); p = small_problem();  // not convex
  p.n = 0; expect(p, fmp::Status::bad_input); p = small_problem();
  p.ne = -1; expect(p, fmp::Status::bad_input); p = small_problem();
  p.n = 4; expect(p, fmp::Status::capacity_exceeded); p = small_problem();
  p.ne = 2; expect(p, fmp::Status::capacity_exceeded); p = small_problem();
  p.ni = 3; expect(p, fmp::Status::capacity_exceeded); p = small_problem();
  // Inconsistent l > u is a valid (empty) problem: infeasible.
  p.l(0) = 1; p.u(0) = 0;
  expect(p, fmp::Status::solved);
  CHECK(solver.solve(r) == fmp::Status::infeasible);
  // Data NaN in the unused capacity is not read.
  p = small_problem();
  p.C.row(1).setConstant(nan);
  expect(p, fmp::Status::solved);
  CHECK(solver.solve(r) == fmp::Status::solved);
}

TEST_CASE("QP known solution, update, iteration cap, warm start", "[qp][api]") {
  S solver;
  S::Problem p = small_problem();
  REQUIRE(solver.setup(p, {}) == fmp::Status::solved);
  S::Result r;
  REQUIRE(solver.solve(r) == fmp::Status::solved);
  // Unconstrained in the (x1,x2) plane the optimum of the eq-constrained problem: x1=x2=2/3,
  // x3=-1/3, inside 0 <= x1-x2 <= 0.5 and x >= -1.
  CHECK(r.x(0) == Approx(2.0 / 3));
  CHECK(r.x(1) == Approx(2.0 / 3));
  CHECK(r.x(2) == Approx(-1.0 / 3));
  // Push x1 - x2 up: g = (-3, 1, 0) -> the row's upper side (0.5) becomes active.
  p.g << -3, 1, 0;
  REQUIRE(solver.update(p) == fmp::Status::solved);
  REQUIRE(solver.solve(r) == fmp::Status::solved);
  CHECK(r.x(0) - r.x(1) == Approx(0.5));
  CHECK(r.active.ineq[0] == 1);
  CHECK(r.y_in(0) > 0);
  const fmp::test::Kkt k = fmp::test::kkt(p, r);
  CHECK(k.stationarity <= 1e-12);
  S::Result w;
  REQUIRE(solver.solve(w, r.active) == fmp::Status::solved);
  CHECK(w.iterations == 0);
  CHECK((w.x - r.x).norm() <= 1e-14);
  // A wrong warm start (lower side active) is repaired.
  S::ActiveSet wrong;
  wrong.ineq[0] = -1;
  wrong.bound[2] = -1;
  REQUIRE(solver.solve(w, wrong) == fmp::Status::solved);
  CHECK((w.x - r.x).norm() <= 1e-12);
  // Iteration cap.
  fmp::QpSettings<double> s;
  s.max_iter = 1;
  p.g << -30, 10, 5;
  REQUIRE(solver.setup(p, s) == fmp::Status::solved);
  CHECK(solver.solve(r) == fmp::Status::iteration_limit);
}

TEST_CASE("QP: an unbounded semidefinite problem is reported unbounded; a bounded one still solves", "[qp][api]") {
  {
    fmp::QpSolver<double, 2, 0, 0> solver;
    fmp::QpProblem<double, 2, 0, 0> p;
    p.H(0, 0) = 1;
    p.g << 0, -1;  // x2 -> +inf
    REQUIRE(solver.setup(p, {}) == fmp::Status::solved);
    fmp::QpResult<double, 2, 0, 0> r;
    CHECK(solver.solve(r) == fmp::Status::unbounded);
  }
  {
    // min x0^2 - x1 - x2  s.t.  x1 + x2 >= -1 (open towards the descent) and x1 - x2 = 0:
    // unbounded along (0, 1, 1).
    fmp::QpSolver<double, 3, 1, 1> solver;
    fmp::QpProblem<double, 3, 1, 1> p;
    p.H(0, 0) = 2;
    p.g << 0, -1, -1;
    p.A_eq << 0, 1, -1;
    p.b_eq << 0;
    p.C << 0, 1, 1;
    p.l << -1;
    REQUIRE(solver.setup(p, {}) == fmp::Status::solved);
    fmp::QpResult<double, 3, 1, 1> r;
    CHECK(solver.solve(r) == fmp::Status::unbounded);
    // Capped from above, the same problem has the optimum x1 = x2 = 2, f = -4.
    p.u << 4;
    REQUIRE(solver.setup(p, {}) == fmp::Status::solved);
    CHECK(solver.solve(r) == fmp::Status::solved);
    CHECK(std::abs(r.x(1) - 2) <= 1e-6);
    CHECK(std::abs(r.x(2) - 2) <= 1e-6);
  }
  {
    // Semidefinite but bounded by the box: min -x1 with x1 <= 5 is solved at x1 = 5.
    fmp::QpSolver<double, 2, 0, 0> solver;
    fmp::QpProblem<double, 2, 0, 0> p;
    p.H(0, 0) = 1;
    p.g << 0, -1;
    p.xu << 10, 5;
    REQUIRE(solver.setup(p, {}) == fmp::Status::solved);
    fmp::QpResult<double, 2, 0, 0> r;
    CHECK(solver.solve(r) == fmp::Status::solved);
    CHECK(std::abs(r.x(1) - 5) <= 1e-6);
  }
}

TEST_CASE("QP workspace sizes", "[qp][api]") {
  std::printf("sizeof QpWorkspace<double,12,10,4> = %zu, <float,12,10,4> = %zu, "
              "<double,32,16,32> = %zu, <double,16,4,512> = %zu\n",
              sizeof(fmp::QpWorkspace<double, 12, 10, 4>), sizeof(fmp::QpWorkspace<float, 12, 10, 4>),
              sizeof(fmp::QpWorkspace<double, 32, 16, 32>), sizeof(fmp::QpWorkspace<double, 16, 4, 512>));
  CHECK(sizeof(fmp::QpWorkspace<double, 12, 10, 4>) < 16384);
}
