// SQP contract: infeasible NLP declared with the least-violation point, iteration cap, time
// budget (fake clock, never real time), settings / input / evaluation failures.
#include <catch2/catch.hpp>

#include "hs_problems.hpp"

namespace {

// min (x-3)^2 + y^2  s.t.  1 - x^2 - y^2 >= 0  and  x - 2 >= 0: infeasible. The l1 violation
// max(0, x^2+y^2-1) + max(0, 2-x) is least at (1, 0) (value 1).
template <typename S>
struct Infeasible {
  using Scalar = S;
  static constexpr int NX = 2, NE = 0, NI = 2;
  void bounds(Eigen::Matrix<S, 2, 1>& l, Eigen::Matrix<S, 2, 1>& u) const {
    l.setConstant(-std::numeric_limits<S>::infinity());
    u.setConstant(std::numeric_limits<S>::infinity());
  }
  bool evaluate(const Eigen::Matrix<S, 2, 1>& x, fmp::NlpEvaluation<S, 2, 0, 2>& e) const {
    e.f = (x(0) - S(3)) * (x(0) - S(3)) + x(1) * x(1);
    e.grad << S(2) * (x(0) - S(3)), S(2) * x(1);
    e.cI << S(1) - x(0) * x(0) - x(1) * x(1), x(0) - S(2);
    e.JI << -S(2) * x(0), -S(2) * x(1), S(1), S(0);
    return true;
  }
};

// Evaluation goes non-finite away from the start.
struct Broken {
  using Scalar = double;
  static constexpr int NX = 1, NE = 0, NI = 0;
  void bounds(Eigen::Matrix<double, 1, 1>& l, Eigen::Matrix<double, 1, 1>& u) const {
    l(0) = -1e9;
    u(0) = 1e9;
  }
  bool evaluate(const Eigen::Matrix<double, 1, 1>& x, fmp::NlpEvaluation<double, 1, 0, 0>& e) const {
    e.f = std::log(x(0));  // NaN for x < 0
    e.grad(0) = 1 / x(0);
    return true;
  }
};

struct FakeClock {  // advances 10 us per call
  mutable std::uint64_t t = 0;
  std::uint64_t now_us() const { return t += 10; }
};

}  // namespace

TEMPLATE_TEST_CASE("SQP declares an infeasible NLP infeasible at the least-violation point",
                   "[sqp][infeasible]", float, double) {
  using P = Infeasible<TestType>;
  using Solver = fmp::SqpSolver<P>;
  static typename Solver::Workspace ws;
  typename Solver::Result r;
  Eigen::Matrix<TestType, 2, 1> x0(TestType(0.5), TestType(0.5));
  const fmp::Status st = Solver::solve(P{}, fmp::SqpSettings<TestType>{}, x0, ws, r);
  INFO("x " << r.x.transpose() << " viol " << r.max_violation << " its " << r.iterations);
  CHECK(st == fmp::Status::infeasible);
  CHECK(r.x(0) == Approx(1).margin(1e-3));
  CHECK(r.x(1) == Approx(0).margin(1e-3));
  CHECK(r.max_violation == Approx(1).margin(1e-3));
  CHECK(r.elastic_iterations >= 1);
}

TEMPLATE_TEST_CASE("SQP early abandon: after elastic iterations with the violation still high",
                   "[sqp][infeasible]", float, double) {
  using P = Infeasible<TestType>;
  using Solver = fmp::SqpSolver<P>;
  static typename Solver::Workspace ws;
  typename Solver::Result full, r;
  const Eigen::Matrix<TestType, 2, 1> x0(TestType(0.5), TestType(0.5));
  fmp::SqpSettings<TestType> s;
  REQUIRE(Solver::solve(P{}, s, x0, ws, full) == fmp::Status::infeasible);  // off by default
  REQUIRE(full.iterations > 3);
  // Where the solve stands at the first iteration k after an elastic one.
  fmp::SqpSettings<TestType> capped;
  typename Solver::Result at3;
  int k = 1;
  for (; k < full.iterations; ++k) {
    capped.max_iter = k;
    REQUIRE(Solver::solve(P{}, capped, x0, ws, at3) == fmp::Status::iteration_limit);
    if (at3.elastic_iterations >= 1) break;
  }
  REQUIRE(k < full.iterations);
  REQUIRE(at3.max_violation > TestType(0.1));
  // Abandon at iteration k after that many elastic iterations with that much violation left.
  s.abandon_iter = k;
  s.abandon_elastic = at3.elastic_iterations;
  s.abandon_violation = at3.max_violation;
  CHECK(Solver::solve(P{}, s, x0, ws, r) == fmp::Status::infeasible);
  CHECK(r.iterations == k);
  CHECK(r.x == at3.x);
  // A threshold above what is left, or more elastic iterations than there were: no abandon,
  // the same verdict and point as without the rule.
  const int e3 = at3.elastic_iterations;
  const double v3 = static_cast<double>(at3.max_violation);
  for (const auto& [elastic, violation] : {std::pair<int, double>{e3, 2 * v3}, {e3 + 1, v3}}) {
    s.abandon_elastic = elastic;
    s.abandon_violation = TestType(violation);
    CHECK(Solver::solve(P{}, s, x0, ws, r) == fmp::Status::infeasible);
    CHECK(r.iterations == full.iterations);
    CHECK(r.x == full.x);
  }
}

TEST_CASE("SQP iteration cap and time budget (fake clock)", "[sqp][limits]") {
  using P = hs::Nlp<double, hs::HS100>;
  using Solver = fmp::SqpSolver<P>;
  static Solver::Workspace ws;
  Solver::Result r;
  fmp::SqpSettings<double> s;
  s.max_iter = 2;
  CHECK(Solver::solve(P{}, s, P::x0(), ws, r) == fmp::Status::iteration_limit);
  CHECK(r.iterations == 2);
  CHECK(r.status == fmp::Status::iteration_limit);
  s = {};
  // Every reading is 10 us of "work": the solve stops at the first reading at or past the
  // deadline (t0 + budget), or earlier when the next iteration would not fit; none after.
  s.time_budget_us = 200;
  FakeClock clock;
  CHECK(Solver::solve(P{}, s, P::x0(), ws, r, clock) == fmp::Status::time_limit);
  const std::uint64_t t0 = 10;  // the solve's first reading
  CHECK(clock.t <= t0 + s.time_budget_us + 10);
  CHECK(r.iterations >= 2);  // it did work until then
  CHECK(r.x.allFinite());
  // Without a budget the same fake clock changes nothing.
  s.time_budget_us = 0;
  CHECK(Solver::solve(P{}, s, P::x0(), ws, r, clock) == fmp::Status::solved);
}

namespace {
// A clock that only the problem's work advances.
struct WorkClock {
  const std::uint64_t* t;
  std::uint64_t now_us() const { return *t; }
};
// Rosenbrock in 4 variables with sum(x) = 4 (optimum x = 1, f = 0), whose every evaluation is
// 10 parts of one time unit each. It watches the deadline (as FootstepNlp does per network):
// a part is not started once the deadline has passed, and the evaluation then fails as cut.
struct PartedRosenbrock {
  using Scalar = double;
  static constexpr int NX = 4, NE = 1, NI = 0;
  using Vec = Eigen::Matrix<double, 4, 1>;
  std::uint64_t* time = nullptr;
  bool watch = true;  // false: ignores the deadline (an evaluation then runs to its end)
  mutable const fmp::Deadline* deadline = nullptr;
  mutable bool cut = false;
  mutable int watched = 0;  // solves that handed this problem their deadline
  void watch_deadline(const fmp::Deadline* d) const {
    deadline = watch ? d : nullptr;
    watched += d != nullptr;
  }
  bool evaluation_cut() const { return cut; }
  void bounds(Vec& l, Vec& u) const {
    l.setConstant(-5);
    u.setConstant(5);
  }
  static double f(const Vec& x) {
    double v = 0;
    for (int i = 0; i < 3; ++i) v += 10 * (x(i + 1) - x(i) * x(i)) * (x(i + 1) - x(i) * x(i)) + (1 - x(i)) * (1 - x(i));
    return v;
  }
  bool evaluate(const Vec& x, fmp::NlpEvaluation<double, 4, 1, 0>& e) const {
    cut = false;
    for (int k = 0; k < 10; ++k) {
      if (deadline != nullptr && deadline->passed()) {
        cut = true;
        return false;
      }
      ++*time;
    }
    e.f = f(x);
    e.grad.setZero();
    for (int i = 0; i < 3; ++i) {
      const double r = x(i + 1) - x(i) * x(i);
      e.grad(i) += -40 * x(i) * r - 2 * (1 - x(i));
      e.grad(i + 1) += 20 * r;
    }
    e.cE(0) = x.sum() - 4;
    e.JE.setOnes();
    return true;
  }
};
}  // namespace

TEST_CASE("a problem that watches the deadline holds the budget to one part of an evaluation", "[sqp][limits]") {
  using Solver = fmp::SqpSolver<PartedRosenbrock>;
  static Solver::Workspace ws;
  Solver::Result r;
  std::uint64_t t = 0;
  PartedRosenbrock prob;
  prob.time = &t;
  const WorkClock clock{&t};
  const PartedRosenbrock::Vec x0(-1.2, 1, -1.2, 1);
  fmp::SqpSettings<double> s;
  REQUIRE(Solver::solve(prob, s, x0, ws, r, clock) == fmp::Status::solved);
  const std::uint64_t full = t;  // the whole solve's work
  REQUIRE(full > 100);
  CHECK(prob.watched == 0);  // no budget, no deadline handed over
  int cut_short = 0, overran_unwatched = 0;
  for (std::uint64_t budget = 3; budget < full; budget += 7) {
    s.time_budget_us = budget;
    for (const bool watch : {true, false}) {
      prob.watch = watch;
      t = 0;
      const fmp::Status st = Solver::solve(prob, s, x0, ws, r, clock);
      INFO("budget " << budget << (watch ? ", watched" : ", not watched") << ": " << fmp::to_string(st) << " after "
                     << t << " units, " << r.iterations << " iterations");
      CHECK((st == fmp::Status::time_limit || st == fmp::Status::solved));
      CHECK(prob.deadline == nullptr);  // taken back on return: it points at this solve's clock
      if (watch) {
        CHECK(t <= budget);  // the grain is one part, and a part never starts past the deadline
        cut_short += st == fmp::Status::time_limit;
        CHECK(r.x.allFinite());
        // The result describes its own point: f is f(x), unless no point was evaluated at all.
        if (std::isfinite(r.f)) CHECK(r.f == Approx(PartedRosenbrock::f(r.x)).margin(1e-12));
        else CHECK(r.iterations == 0);
      } else {
        overran_unwatched += t > budget;
      }
    }
  }
  CHECK(cut_short > 5);
  // The same budgets with evaluations that cannot be cut: those that end inside an evaluation
  // overrun it (budgets 3, 24, 31 and 38 of these); the others stop early by the look-ahead.
  CHECK(overran_unwatched >= 4);
  s.time_budget_us = 3;
  prob.watch = false;
  t = 0;
  CHECK(Solver::solve(prob, s, x0, ws, r, clock) == fmp::Status::time_limit);
  CHECK(t == 10);  // the whole first evaluation
  prob.watch = true;
  t = 0;
  CHECK(Solver::solve(prob, s, x0, ws, r, clock) == fmp::Status::time_limit);
  CHECK(t == 3);  // three of its parts
  CHECK(std::isnan(r.f));  // no point was evaluated
}

TEST_CASE("SQP bad settings, bad input, numerical failure", "[sqp][api]") {
  using P = hs::Nlp<double, hs::HS71>;
  using Solver = fmp::SqpSolver<P>;
  static Solver::Workspace ws;
  Solver::Result r;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto bad = [&](fmp::SqpSettings<double> s) {
    CHECK(fmp::validate(s) == fmp::Status::bad_settings);
    CHECK(Solver::solve(P{}, s, P::x0(), ws, r) == fmp::Status::bad_settings);
  };
  fmp::SqpSettings<double> s;
  s.max_iter = 0; bad(s); s = {};
  s.max_backtracks = 0; bad(s); s = {};
  s.tol_opt = 0; bad(s); s = {};
  s.tol_opt = nan; bad(s); s = {};
  s.tol_feas = -1; bad(s); s = {};
  s.penalty_init = 0; bad(s); s = {};
  s.armijo = 0.5; bad(s); s = {};
  s.armijo = 0; bad(s); s = {};
  s.bound_push = -0.01; bad(s); s = {};
  s.bound_push = 0.5; bad(s); s = {};
  s.bound_push = nan; bad(s); s = {};
  s.qp.max_iter = 0; bad(s); s = {};
  s.tol_infeasible = -1; bad(s); s = {};
  s.tol_infeasible = nan; bad(s); s = {};
  s.hessian = static_cast<fmp::SqpHessian>(7); bad(s); s = {};
  s.abandon_iter = 0; bad(s); s = {};
  s.abandon_elastic = -1; bad(s); s = {};
  s.abandon_violation = nan; bad(s); s = {};
  s.exact_step_limit = -1; bad(s); s = {};
  s.exact_step_limit = nan; bad(s); s = {};
  s.penalty = static_cast<fmp::SqpPenalty>(9); bad(s); s = {};
  // The exact Hessian is asked of a problem that has none.
  s.hessian = fmp::SqpHessian::exact;
  {
    using PB = hs::NlpBfgs<double, hs::HS71>;
    static fmp::SqpSolver<PB>::Workspace wsb;
    fmp::SqpSolver<PB>::Result rb;
    CHECK(fmp::SqpSolver<PB>::solve(PB{}, s, P::x0(), wsb, rb) == fmp::Status::bad_settings);
  }
  s = {};
  Eigen::Matrix<double, 4, 1> x0 = P::x0();
  x0(2) = nan;
  CHECK(Solver::solve(P{}, s, x0, ws, r) == fmp::Status::bad_input);
  Solver::Start st;
  st.x = P::x0();
  st.has_multipliers = true;
  st.lambda_E(0) = std::numeric_limits<double>::infinity();
  CHECK(Solver::solve(P{}, s, st, ws, r) == fmp::Status::bad_input);
  // Non-finite evaluation at the start: numerical_failure.
  using B = fmp::SqpSolver<Broken>;
  static B::Workspace bws;
  B::Result br;
  Eigen::Matrix<double, 1, 1> xb(-1.0);
  CHECK(B::solve(Broken{}, fmp::SqpSettings<double>{}, xb, bws, br) == fmp::Status::numerical_failure);
  // From a valid start the line search backs off from the non-finite region (min at the
  // lower bound is not reached: log decreases towards 0+, bounded by the box at -1e9 -> the
  // iterate approaches 0 from above but never evaluates NaN as accepted).
  xb(0) = 1.0;
  const fmp::Status bst = B::solve(Broken{}, fmp::SqpSettings<double>{}, xb, bws, br);
  CHECK(bst != fmp::Status::solved);
  CHECK(std::isfinite(br.f));
}

TEST_CASE("SQP warm start with a shifted solution converges quickly", "[sqp][warm]") {
  using P = hs::Nlp<double, hs::HS71>;
  using Solver = fmp::SqpSolver<P>;
  static Solver::Workspace ws;
  Solver::Result r, w;
  REQUIRE(Solver::solve(P{}, fmp::SqpSettings<double>{}, P::x0(), ws, r) == fmp::Status::solved);
  auto start = Solver::Start::from(r);
  CHECK(Solver::solve(P{}, fmp::SqpSettings<double>{}, start, ws, w) == fmp::Status::solved);
  CHECK(w.iterations <= 2);
  // Perturbed start (as a receding-horizon shift would give): still converges, fewer its.
  start.x(1) += 0.01;
  start.x(2) -= 0.01;
  CHECK(Solver::solve(P{}, fmp::SqpSettings<double>{}, start, ws, w) == fmp::Status::solved);
  CHECK(w.iterations < r.iterations);
  CHECK(w.f == Approx(r.f).epsilon(1e-8));
}

namespace {
// min (x-1)^2 + (y-2)^2  s.t.  x^2 + y^2 = 1: the optimum is (1, 2)/sqrt(5), lambda = 1 - sqrt(5)
// (grad f = lambda grad c). grad^2 L = (2 - 2 lambda) I, given to the SQP with a floor.
struct Circle {
  using Scalar = double;
  static constexpr int NX = 2, NE = 1, NI = 0;
  int* hessian_calls = nullptr;
  void bounds(Eigen::Vector2d& l, Eigen::Vector2d& u) const {
    l.setConstant(-10);
    u.setConstant(10);
  }
  bool evaluate(const Eigen::Vector2d& x, fmp::NlpEvaluation<double, 2, 1, 0>& e) const {
    e.f = (x(0) - 1) * (x(0) - 1) + (x(1) - 2) * (x(1) - 2);
    e.grad << 2 * (x(0) - 1), 2 * (x(1) - 2);
    e.cE << x.squaredNorm() - 1;
    e.JE << 2 * x(0), 2 * x(1);
    return true;
  }
  bool hessian(const Eigen::Vector2d&, const Eigen::Matrix<double, 1, 1>& lE, const Eigen::Matrix<double, 0, 1>&,
               Eigen::Matrix2d& H) const {
    if (hessian_calls) ++*hessian_calls;
    H = std::max(2 - 2 * lE(0), 1e-3) * Eigen::Matrix2d::Identity();
    return true;
  }
};

// The same problem with the optional fast paths: values-only line-search trials and value +
// derivatives + Hessian in one call. It counts which entry points the SQP uses.
struct FastCircle : Circle {
  int* full_calls = nullptr;
  int* values_calls = nullptr;
  int* fused_calls = nullptr;
  bool evaluate(const Eigen::Vector2d& x, fmp::NlpEvaluation<double, 2, 1, 0>& e) const {
    if (full_calls) ++*full_calls;
    return Circle::evaluate(x, e);
  }
  bool evaluate_values(const Eigen::Vector2d& x, fmp::NlpEvaluation<double, 2, 1, 0>& e) const {
    if (values_calls) ++*values_calls;
    e.grad.setConstant(std::numeric_limits<double>::quiet_NaN());  // must not be read
    e.JE.setConstant(std::numeric_limits<double>::quiet_NaN());
    e.f = (x(0) - 1) * (x(0) - 1) + (x(1) - 2) * (x(1) - 2);
    e.cE << x.squaredNorm() - 1;
    return true;
  }
  bool evaluate_with_hessian(const Eigen::Vector2d& x, const Eigen::Matrix<double, 1, 1>& lE,
                             const Eigen::Matrix<double, 0, 1>& lI, fmp::NlpEvaluation<double, 2, 1, 0>& e,
                             Eigen::Matrix2d& H) const {
    if (fused_calls) ++*fused_calls;
    return Circle::evaluate(x, e) && Circle::hessian(x, lE, lI, H);
  }
};
}  // namespace

TEST_CASE("values-only trials and the fused evaluation give the same iterates as the plain problem", "[sqp][hessian]") {
  int calls_speculative = -1, calls_plain_trials = -1;  // values + fused calls, exact Hessian
  for (const auto hess : {fmp::SqpHessian::exact, fmp::SqpHessian::bfgs}) {
    for (const bool speculative : {false, true}) {
      if (hess == fmp::SqpHessian::bfgs && speculative) continue;  // exact Hessian only
      CAPTURE(static_cast<int>(hess), speculative);
      fmp::SqpSettings<double> s;
      s.hessian = hess;
      s.speculative_step = speculative;
      const Eigen::Vector2d x0(2.0, -1.0);
      static fmp::SqpSolver<Circle>::Workspace ws_plain;
      static fmp::SqpSolver<FastCircle>::Workspace ws_fast;
      fmp::SqpSolver<Circle>::Result plain;
      fmp::SqpSolver<FastCircle>::Result fast;
      REQUIRE(fmp::SqpSolver<Circle>::solve(Circle{}, s, x0, ws_plain, plain) == fmp::Status::solved);
      int full = 0, values = 0, fused = 0;
      FastCircle prob;
      prob.full_calls = &full;
      prob.values_calls = &values;
      prob.fused_calls = &fused;
      REQUIRE(fmp::SqpSolver<FastCircle>::solve(prob, s, x0, ws_fast, fast) == fmp::Status::solved);
      CHECK(fast.iterations == plain.iterations);
      CHECK(fast.x.isApprox(plain.x, 1e-12));
      CHECK(fast.lambda_E.isApprox(plain.lambda_E, 1e-10));
      if (hess == fmp::SqpHessian::exact) {
        CHECK(full == 0);  // never the plain evaluation
        if (speculative) {
          // The start point, then each full-step trial with its Hessian: an accepted one is
          // the next iteration's evaluation.
          CHECK(fused >= 1 + fast.iterations);
          calls_speculative = values + fused;
        } else {
          CHECK(values >= fast.iterations);  // every trial is values-only
          CHECK(fused >= fast.iterations);   // the start point and after each accepted trial
          calls_plain_trials = values + fused;
        }
      } else {
        CHECK(values >= fast.iterations);  // every trial is values-only
        CHECK(fused == 0);
        CHECK(full == 1 + fast.iterations);  // BFGS needs grad L at each accepted trial
      }
    }
  }
  // Speculation saves the values-only pass of every accepted full step.
  CHECK(calls_speculative < calls_plain_trials);
}

TEST_CASE("SQP with the problem's exact Hessian converges to the optimum, faster than BFGS", "[sqp][hessian]") {
  using Solver = fmp::SqpSolver<Circle>;
  static Solver::Workspace ws;
  Solver::Result exact_r, bfgs_r;
  int calls = 0;
  Circle prob;
  prob.hessian_calls = &calls;
  fmp::SqpSettings<double> s;
  s.hessian = fmp::SqpHessian::exact;
  const Eigen::Vector2d x0(2.0, -1.0);
  REQUIRE(Solver::solve(prob, s, x0, ws, exact_r) == fmp::Status::solved);
  const double r5 = std::sqrt(5.0);
  CHECK(exact_r.x(0) == Approx(1 / r5).margin(1e-8));
  CHECK(exact_r.x(1) == Approx(2 / r5).margin(1e-8));
  CHECK(exact_r.lambda_E(0) == Approx(1 - r5).margin(1e-6));
  CHECK(calls >= exact_r.iterations);
  s.hessian = fmp::SqpHessian::bfgs;
  calls = 0;
  REQUIRE(Solver::solve(prob, s, x0, ws, bfgs_r) == fmp::Status::solved);
  CHECK(calls == 0);
  CHECK(bfgs_r.x.isApprox(exact_r.x, 1e-7));
  CHECK(exact_r.iterations < bfgs_r.iterations);
}

namespace {
// min 0.5 |x|^2 - (1, 2, 3).x, whose hessian() hands back I + K with K skew-symmetric: the SQP
// must work with the symmetric part, I, exactly (the QP rejects an asymmetric Hessian).
struct SkewHessian {
  using Scalar = double;
  static constexpr int NX = 3, NE = 0, NI = 0;
  void bounds(Eigen::Vector3d& l, Eigen::Vector3d& u) const {
    l.setConstant(-10);
    u.setConstant(10);
  }
  bool evaluate(const Eigen::Vector3d& x, fmp::NlpEvaluation<double, 3, 0, 0>& e) const {
    const Eigen::Vector3d c(1, 2, 3);
    e.f = 0.5 * x.squaredNorm() - c.dot(x);
    e.grad = x - c;
    return true;
  }
  bool hessian(const Eigen::Vector3d&, const Eigen::Matrix<double, 0, 1>&, const Eigen::Matrix<double, 0, 1>&,
               Eigen::Matrix3d& H) const {
    H << 1, 0.4, 0.25, -0.4, 1, 0.1, -0.25, -0.1, 1;
    return true;
  }
};

// min x0^2 + x1^2  s.t.  x0 >= 1, x1 >= 1 (general rows, not bounds), from (0, 0): the first QP
// needs two active-set changes.
struct TwoActive {
  using Scalar = double;
  static constexpr int NX = 2, NE = 0, NI = 2;
  void bounds(Eigen::Vector2d& l, Eigen::Vector2d& u) const {
    l.setConstant(-10);
    u.setConstant(10);
  }
  bool evaluate(const Eigen::Vector2d& x, fmp::NlpEvaluation<double, 2, 0, 2>& e) const {
    e.f = x.squaredNorm();
    e.grad = 2 * x;
    e.cI << x(0) - 1, x(1) - 1;
    e.JI.setIdentity();
    return true;
  }
};
}  // namespace

TEST_CASE("the exact Hessian is symmetrised exactly, not only made less asymmetric", "[sqp][hessian]") {
  using Solver = fmp::SqpSolver<SkewHessian>;
  static Solver::Workspace ws;
  Solver::Result r;
  fmp::SqpSettings<double> s;
  s.hessian = fmp::SqpHessian::exact;
  const fmp::Status st = Solver::solve(SkewHessian{}, s, Eigen::Vector3d::Zero(), ws, r);
  CHECK(st == fmp::Status::solved);
  CHECK((r.x - Eigen::Vector3d(1, 2, 3)).cwiseAbs().maxCoeff() <= 1e-9);
  CHECK((ws.B - ws.B.transpose()).cwiseAbs().maxCoeff() == 0.0);
  CHECK((ws.B - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-15);
  // The helper itself: the symmetric part of a random matrix, exactly symmetric.
  Eigen::Matrix4d A = Eigen::Matrix4d::Random();
  const Eigen::Matrix4d want = 0.5 * (A + A.transpose()).eval();
  fmp::symmetrize(A);
  CHECK(A == A.transpose());
  CHECK((A - want).cwiseAbs().maxCoeff() <= 1e-15);
}

TEST_CASE("a QP that hits its iteration cap ends the SQP at iteration_limit, with the cause, not in elastic mode",
          "[sqp]") {
  using Solver = fmp::SqpSolver<TwoActive>;
  static Solver::Workspace ws;
  Solver::Result r;
  fmp::SqpSettings<double> s;
  s.qp.max_iter = 1;
  CHECK(Solver::solve(TwoActive{}, s, Eigen::Vector2d::Zero(), ws, r) == fmp::Status::iteration_limit);
  CHECK(r.qp_status == fmp::Status::iteration_limit);
  CHECK(r.elastic_iterations == 0);
  // With the default cap the same problem solves, and no QP failure is reported.
  CHECK(Solver::solve(TwoActive{}, fmp::SqpSettings<double>{}, Eigen::Vector2d::Zero(), ws, r) == fmp::Status::solved);
  CHECK(r.qp_status == fmp::Status::solved);
  CHECK((r.x - Eigen::Vector2d(1, 1)).cwiseAbs().maxCoeff() <= 1e-8);
}
