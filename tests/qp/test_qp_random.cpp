// Random strictly convex and semidefinite QPs checked against the KKT conditions, plus
// infeasible and degenerate (redundant / duplicated constraints) ones. Seeded.
// Tolerances: double 1e-7 (relative to the data scale), float 2e-3.
#include <catch2/catch.hpp>
#include <random>

#include "qp_test_util.hpp"

namespace {

constexpr int NV = 10, NE = 4, NI = 12;

template <typename Scalar>
using P = fmp::QpProblem<Scalar, NV, NE, NI>;

template <typename Scalar>
Scalar tol() {
  return std::is_same<Scalar, float>::value ? Scalar(2e-3) : Scalar(1e-7);
}

// A feasible random QP around a random point x0. rank < n gives a semidefinite H.
template <typename Scalar>
P<Scalar> random_qp(std::mt19937& rng, int n, int ne, int ni, int rank) {
  std::uniform_real_distribution<double> U(-1, 1);
  P<Scalar> p;
  p.n = n;
  p.ne = ne;
  p.ni = ni;
  Eigen::Matrix<double, NV, NV> M = Eigen::Matrix<double, NV, NV>::Zero();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < rank; ++j) M(i, j) = U(rng);
  const Eigen::Matrix<double, NV, NV> H = M * M.transpose();
  Eigen::Matrix<double, NV, 1> x0 = Eigen::Matrix<double, NV, 1>::Zero();
  for (int i = 0; i < n; ++i) x0(i) = U(rng);
  for (int i = 0; i < n; ++i) {
    p.g(i) = Scalar(3 * U(rng));
    for (int j = 0; j < n; ++j) p.H(i, j) = Scalar(H(i, j));
    p.xl(i) = Scalar(x0(i) - 0.5 - 0.5 * std::abs(U(rng)));
    p.xu(i) = Scalar(x0(i) + 0.5 + 0.5 * std::abs(U(rng)));
  }
  for (int e = 0; e < ne; ++e) {
    double b = 0;
    for (int j = 0; j < n; ++j) {
      p.A_eq(e, j) = Scalar(U(rng));
      b += double(p.A_eq(e, j)) * x0(j);
    }
    p.b_eq(e) = Scalar(b);
  }
  for (int c = 0; c < ni; ++c) {
    double ax = 0;
    for (int j = 0; j < n; ++j) {
      p.C(c, j) = Scalar(U(rng));
      ax += double(p.C(c, j)) * x0(j);
    }
    const int kind = c % 3;  // two-sided, lower only, upper only
    p.l(c) = kind == 2 ? -std::numeric_limits<Scalar>::infinity() : Scalar(ax - 0.1 * std::abs(U(rng)));
    p.u(c) = kind == 1 ? std::numeric_limits<Scalar>::infinity() : Scalar(ax + 0.1 * std::abs(U(rng)));
  }
  return p;
}

template <typename Scalar>
void expect_kkt(const P<Scalar>& p, const fmp::QpResult<Scalar, NV, NE, NI>& r) {
  const fmp::test::Kkt k = fmp::test::kkt(p, r);
  const double t = double(tol<Scalar>());
  double scale = 1;
  for (int i = 0; i < p.n; ++i) scale = std::max({scale, std::abs(double(p.g(i))), std::abs(double(r.y_bound(i)))});
  for (int c = 0; c < p.ni; ++c) scale = std::max(scale, std::abs(double(r.y_in(c))));
  for (int e = 0; e < p.ne; ++e) scale = std::max(scale, std::abs(double(r.y_eq(e))));
  INFO("stationarity " << k.stationarity << " primal " << k.primal << " dual " << k.dual
                       << " complementarity " << k.complementarity << " scale " << scale);
  CHECK(k.stationarity <= t * scale);
  CHECK(k.primal <= t);
  CHECK(k.dual <= t * scale);
  CHECK(k.complementarity <= t * scale);
}

}  // namespace

TEMPLATE_TEST_CASE("QP random strictly convex: KKT holds, warm start is ~free", "[qp][random]",
                   float, double) {
  static fmp::QpSolver<TestType, NV, NE, NI> s;
  std::mt19937 rng(42);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 3 + trial % 8, ne = trial % 3, ni = 2 + trial % 11;
    const P<TestType> p = random_qp<TestType>(rng, n, ne, ni, n);
    INFO("trial " << trial);
    REQUIRE(s.setup(p, {}) == fmp::Status::solved);
    fmp::QpResult<TestType, NV, NE, NI> r;
    REQUIRE(s.solve(r) == fmp::Status::solved);
    expect_kkt(p, r);
    fmp::QpResult<TestType, NV, NE, NI> w;
    REQUIRE(s.solve(w, r.active) == fmp::Status::solved);
    CHECK(w.iterations <= 1);
    CHECK((w.x - r.x).template lpNorm<Eigen::Infinity>() <= tol<TestType>() * 10);
  }
}

// H = [dense block, 0; 0, diagonal] (an elastic QP's shape: its slacks have a diagonal
// block), which the factorisation exploits; also with zeros on that diagonal (semidefinite).
TEMPLATE_TEST_CASE("QP random with a trailing diagonal block of H: KKT holds", "[qp][random]", float, double) {
  static fmp::QpSolver<TestType, NV, NE, NI> s;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.1, 2);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 4 + trial % 7, ne = trial % 3, ni = 2 + trial % 11;
    const int lead = 1 + trial % (n - 1);  // rows lead.. form the diagonal block
    P<TestType> p = random_qp<TestType>(rng, n, ne, ni, n);
    for (int i = lead; i < n; ++i) {
      for (int j = 0; j < n; ++j) p.H(i, j) = p.H(j, i) = TestType(0);
      p.H(i, i) = (trial % 4 == 3 && i == n - 1) ? TestType(0) : TestType(U(rng));
    }
    INFO("trial " << trial << " n " << n << " block from " << lead);
    REQUIRE(s.setup(p, {}) == fmp::Status::solved);
    fmp::QpResult<TestType, NV, NE, NI> r;
    REQUIRE(s.solve(r) == fmp::Status::solved);
    expect_kkt(p, r);
  }
}

TEMPLATE_TEST_CASE("QP random semidefinite (rank-deficient H, LP-like): KKT holds",
                   "[qp][random][psd]", float, double) {
  static fmp::QpSolver<TestType, NV, NE, NI> s;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 3 + trial % 8, ne = trial % 3, ni = 2 + trial % 11;
    const int rank = trial % 4 == 0 ? 0 : (n / 2);  // rank 0: a pure LP (bounded by the box)
    const P<TestType> p = random_qp<TestType>(rng, n, ne, ni, rank);
    INFO("trial " << trial << " rank " << rank);
    REQUIRE(s.setup(p, {}) == fmp::Status::solved);
    fmp::QpResult<TestType, NV, NE, NI> r;
    REQUIRE(s.solve(r) == fmp::Status::solved);
    expect_kkt(p, r);
  }
}

TEMPLATE_TEST_CASE("QP random infeasible problems are reported infeasible", "[qp][random][infeasible]",
                   float, double) {
  static fmp::QpSolver<TestType, NV, NE, NI> s;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 3 + trial % 6;
    P<TestType> p = random_qp<TestType>(rng, n, 1, 6, trial % 2 ? n : 1);
    const int kind = trial % 3;
    if (kind == 0) {  // a row and its copy with disjoint ranges
      p.C.row(1) = p.C.row(0);
      p.l(1) = p.u(0) + TestType(0.5);
      p.u(1) = std::numeric_limits<TestType>::infinity();
    } else if (kind == 1) {  // sum of x beyond what the box allows
      TestType sum = TestType(0.25);
      for (int j = 0; j < NV; ++j) {
        p.C(2, j) = j < n ? TestType(1) : TestType(0);
        if (j < n) sum += p.xu(j);
      }
      p.l(2) = sum;
      p.u(2) = std::numeric_limits<TestType>::infinity();
    } else {  // two inconsistent (scaled) copies of the equality
      p.ne = 2;
      p.A_eq.row(1) = TestType(2) * p.A_eq.row(0);
      p.b_eq(1) = TestType(2) * p.b_eq(0) + TestType(1);
    }
    INFO("trial " << trial << " kind " << kind);
    REQUIRE(s.setup(p, {}) == fmp::Status::solved);
    fmp::QpResult<TestType, NV, NE, NI> r;
    CHECK(s.solve(r) == fmp::Status::infeasible);
    CHECK(r.status == fmp::Status::infeasible);
  }
}

TEMPLATE_TEST_CASE("QP degenerate: duplicated and redundant constraints", "[qp][random][degenerate]",
                   float, double) {
  static fmp::QpSolver<TestType, NV, NE, NI> s;
  std::mt19937 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 4 + trial % 6;
    P<TestType> p = random_qp<TestType>(rng, n, 2, 8, trial % 2 ? n : n / 2);
    // duplicated equality (consistent), a scaled copy, and rows duplicated in C
    p.ne = 4;
    p.A_eq.row(2) = p.A_eq.row(0);
    p.b_eq(2) = p.b_eq(0);
    p.A_eq.row(3) = TestType(3) * (p.A_eq.row(0) + p.A_eq.row(1));
    p.b_eq(3) = TestType(3) * (p.b_eq(0) + p.b_eq(1));
    p.C.row(3) = p.C.row(0);
    p.l(3) = p.l(0);
    p.u(3) = p.u(0);
    p.C.row(4) = TestType(2) * p.C.row(1);
    p.l(4) = TestType(2) * p.l(1);
    p.u(4) = TestType(2) * p.u(1);
    p.C.row(5) = p.C.row(6) + p.C.row(7);  // implied by rows 6 (two-sided) and 7 (lower)
    p.l(5) = p.l(6) + p.l(7);
    p.u(5) = std::numeric_limits<TestType>::infinity();
    // push the unconstrained minimiser far out so that many rows become active
    p.g.head(n) *= TestType(20);
    INFO("trial " << trial);
    REQUIRE(s.setup(p, {}) == fmp::Status::solved);
    fmp::QpResult<TestType, NV, NE, NI> r;
    REQUIRE(s.solve(r) == fmp::Status::solved);
    expect_kkt(p, r);
  }
}

namespace {
// Each reading advances one tick: time counts the deadline's checks.
struct TickClock {
  mutable std::uint64_t t = 0;
  std::uint64_t now_us() const noexcept { return ++t; }
};
}  // namespace

TEMPLATE_TEST_CASE("QP deadline: checked on entry and every few active-set changes, time_limit once passed",
                   "[qp][random][deadline]", float, double) {
  using Solver = fmp::QpSolver<TestType, NV, NE, NI>;
  static typename Solver::Workspace w;
  std::mt19937 rng(7);
  int long_solves = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const P<TestType> p = random_qp<TestType>(rng, NV, trial % 3, NI, NV);
    INFO("trial " << trial);
    REQUIRE(Solver::setup(w, p, {}) == fmp::Status::solved);
    fmp::QpResult<TestType, NV, NE, NI> free_run, r;
    REQUIRE(Solver::solve(w, {}, free_run, nullptr) == fmp::Status::solved);
    // A deadline that never passes changes nothing.
    TickClock never;
    const fmp::Deadline far = fmp::Deadline::on(never, ~std::uint64_t(0));
    REQUIRE(Solver::solve(w, {}, r, nullptr, &far) == fmp::Status::solved);
    CHECK(r.iterations == free_run.iterations);
    CHECK(r.x == free_run.x);
    // Passed before the start: no work at all.
    TickClock late;
    const fmp::Deadline gone = fmp::Deadline::on(late, 0);
    CHECK(Solver::solve(w, {}, r, nullptr, &gone) == fmp::Status::time_limit);
    CHECK(r.iterations == 0);
    // Passing at the second reading (the entry check is the first): the solve stops at the
    // first check after it, kDeadlineCheckInterval changes in, if it had not converged by then.
    TickClock tick;
    const fmp::Deadline soon = fmp::Deadline::on(tick, 2);
    const fmp::Status st = Solver::solve(w, {}, r, nullptr, &soon);
    if (free_run.iterations > fmp::kDeadlineCheckInterval) {
      ++long_solves;
      CHECK(st == fmp::Status::time_limit);
      CHECK(r.iterations == fmp::kDeadlineCheckInterval);
    } else {
      CHECK(st == fmp::Status::solved);
    }
  }
  CHECK(long_solves >= 5);  // the cut-short case is exercised
}
