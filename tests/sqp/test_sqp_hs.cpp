// The SQP on the Hock-Schittkowski set (hs_problems*.hpp) from the standard starts, default
// settings, in both Hessian modes:
//   double: |f - f*| <= 1e-6 max(1, |f*|) and violation <= 1e-6 on every problem but the listed
//           misses below;
//   float:  the same at 1e-3 on at least 90 % of them;
//   any precision: a `solved` point is a second-order point, checked here independently of the
//   solver (first-order KKT with the returned multipliers, and no negative curvature of the
//   exact Lagrangian Hessian on the null space of the strongly active constraints: a weakly
//   active one, with a zero multiplier, does not hide a saddle).
#include <catch2/catch.hpp>

#include <cstdio>
#include <tuple>

#include "hs_runner.hpp"

#ifndef FMP_HS_FULL_SET
#error "FMP_HS_FULL_SET (0 or 1) comes from tests/sqp/CMakeLists.txt"
#endif

namespace {

using hs::Tally;

void print_tally(const char* set, bool single, fmp::SqpHessian mode, const Tally& t) {
  std::printf("HS %s %s %s: %d / %d at the optimum, %d solved points that are not second-order points\n", set,
              single ? "float" : "double", mode == fmp::SqpHessian::exact ? "exact" : "bfgs", t.at_optimum,
              t.problems, t.wrong_solved);
}

}  // namespace

#if FMP_HS_FULL_SET
namespace {

// The whole set, in hs::AllProblems order, summed over the parts.
Tally run_all(bool single, fmp::SqpHessian mode, double tol) {
  Tally t;
  t += hs::run_part0(single, mode, tol);
  t += hs::run_part1(single, mode, tol);
  t += hs::run_part2(single, mode, tol);
  t += hs::run_part3(single, mode, tol);
  print_tally("all", single, mode, t);
  return t;
}

}  // namespace

TEST_CASE("SQP Hock-Schittkowski: the set is the extended one", "[sqp][hs]") {
  CHECK(std::tuple_size<hs::AllProblems>::value >= 52);
}

// Double misses the 1e-6 target on these, and only these (docs/design-notes.md, "SQP on the
// Hock-Schittkowski set", gives each cause). The lists are exact: a new miss fails the test,
// and so does a fixed one until it is taken off the list.
//   HS16        another local minimum from the standard start (a verified second-order point;
//               Ipopt's interior path reaches the global one)
// With one merit weight for every row, a row whose multiplier is small is priced at the
// largest: HS116's BFGS steps (0.1 long) bend such a row by 2e-3, priced at 2e4, and are cut to
// 1e-4 of their length until the cap; HS46's multipliers fall to 1e-9 while the weight stays 1,
// and its steps are cut the same way. Per-row weights by Powell's rule solve both. They also
// take HS116's exact mode to another local minimum (f = 97.59103 in 8 iterations, a verified
// second-order point), which one weight does not: SqpPenalty::automatic, the default, uses
// one weight with the exact Hessian.
namespace {
// Default settings but the Hessian mode and one more change.
template <class Change>
fmp::SqpSettings<double> settings(fmp::SqpHessian mode, Change change) {
  fmp::SqpSettings<double> s;
  s.hessian = mode;
  change(s);
  return s;
}
auto penalty(fmp::SqpPenalty p) {
  return [p](fmp::SqpSettings<double>& s) { s.penalty = p; };
}
}  // namespace

TEST_CASE("SQP per-row merit weights solve HS46 and HS116 with BFGS, one weight creeps to the cap", "[sqp][hs]") {
  using fmp::SqpHessian;
  using fmp::SqpPenalty;
  for (const SqpPenalty p : {SqpPenalty::per_row, SqpPenalty::monotone}) {
    const auto set = settings(SqpHessian::bfgs, penalty(p));
    for (const hs::Outcome& o : {hs::run_with<hs::HS46>(set), hs::run_with<hs::HS116>(set)}) {
      if (p == SqpPenalty::per_row) {
        CHECK(o.at_optimum);
        CHECK(o.second_order);
      } else {
        CHECK(o.status == fmp::Status::iteration_limit);
      }
    }
  }
  const hs::Outcome exact_rows = hs::run_with<hs::HS116>(settings(SqpHessian::exact, penalty(SqpPenalty::per_row)));
  const hs::Outcome exact_one = hs::run_with<hs::HS116>(settings(SqpHessian::exact, penalty(SqpPenalty::monotone)));
  CHECK(exact_one.at_optimum);
  CHECK(exact_rows.status == fmp::Status::solved);
  CHECK(exact_rows.second_order);
  CHECK(exact_rows.f > hs::HS116::fstar + 1e-3);
  // The default rule is one weight with the exact Hessian: the same iterates.
  const hs::Outcome exact_default = hs::run_with<hs::HS116>(settings(SqpHessian::exact, [](fmp::SqpSettings<double>&) {}));
  CHECK(exact_default.f == exact_one.f);
  CHECK(exact_default.iterations == exact_one.iterations);
}

// HS106's variables have boxes 990 to 9900 wide: a BFGS model that starts as a multiple of the
// identity stalls at f = 8171 until the cap; started in units of the boxes, it is solved.
// (One merit weight: per-row weights solve HS106 in the identity's units too.)
TEST_CASE("SQP BFGS in the units of the variables' boxes solves HS106, the identity does not", "[sqp][hs]") {
  auto boxes = [](bool on) {
    return settings(fmp::SqpHessian::bfgs, [on](fmp::SqpSettings<double>& s) {
      s.bfgs_box_scaling = on;
      s.penalty = fmp::SqpPenalty::monotone;
    });
  };
  const hs::Outcome scaled = hs::run_with<hs::HS106>(boxes(true)), unscaled = hs::run_with<hs::HS106>(boxes(false));
  CHECK(scaled.at_optimum);
  CHECK(scaled.second_order);
  CHECK(unscaled.status == fmp::Status::iteration_limit);
  CHECK(unscaled.f > hs::HS106::fstar + 100);
}

// HS56's objective is the cubic -x1 x2 x3. The floored exact Hessian is flat along its negative
// curvature, and the first QP step (length 11) runs away: the l1 merit with penalty 1 is
// unbounded below along it, and the next step is 2.8e8 long. Limited to 1 + |x|_inf, the first
// trial stays where the model means something.
TEST_CASE("SQP exact-Hessian step limit solves HS56, the unlimited step runs away", "[sqp][hs]") {
  auto limit = [](double l) {
    return settings(fmp::SqpHessian::exact, [l](fmp::SqpSettings<double>& s) { s.exact_step_limit = l; });
  };
  const hs::Outcome limited = hs::run_with<hs::HS56>(limit(1.0)), unlimited = hs::run_with<hs::HS56>(limit(0.0));
  CHECK(limited.at_optimum);
  CHECK(limited.second_order);
  CHECK(!unlimited.at_optimum);
  CHECK(unlimited.status == fmp::Status::infeasible);
  CHECK(std::abs(unlimited.f) > 1e6);
}

TEST_CASE("SQP Hock-Schittkowski, double, BFGS: at the optimum except the listed misses", "[sqp][hs]") {
  const Tally t = run_all(false, fmp::SqpHessian::bfgs, 1e-6);
  CHECK(t.problems == int(std::tuple_size<hs::AllProblems>::value));  // the parts cover the set
  CHECK(hs::joined(t.not_second_order) == "");  // names them on failure
  CHECK(hs::joined(t.misses) == "HS16");
  CHECK(t.at_optimum == t.problems - 1);
}

TEST_CASE("SQP Hock-Schittkowski, double, exact Hessian: at the optimum except the listed misses", "[sqp][hs]") {
  const Tally t = run_all(false, fmp::SqpHessian::exact, 1e-6);
  CHECK(hs::joined(t.not_second_order) == "");  // names them on failure
  CHECK(hs::joined(t.misses) == "HS16");
  CHECK(t.at_optimum == t.problems - 1);
}

TEST_CASE("SQP Hock-Schittkowski, float, both modes: >= 90 % at the optimum (1e-3)", "[sqp][hs][float]") {
  for (const auto mode : {fmp::SqpHessian::bfgs, fmp::SqpHessian::exact}) {
    const Tally t = run_all(true, mode, 1e-3);
    CHECK(hs::joined(t.not_second_order) == "");
    CHECK(t.at_optimum >= (9 * t.problems + 9) / 10);
  }
}

#else
TEST_CASE("SQP Hock-Schittkowski, one problem per shape, both precisions and modes: at the optimum", "[sqp][hs]") {
  for (const bool single : {false, true})
    for (const auto mode : {fmp::SqpHessian::bfgs, fmp::SqpHessian::exact}) {
      const Tally t = hs::run_shapes(single, mode, single ? 1e-3 : 1e-6);
      print_tally("shapes", single, mode, t);
      CHECK(t.problems == 4);
      CHECK(hs::joined(t.misses) == "");
      CHECK(t.wrong_solved == 0);
    }
}
#endif

TEST_CASE("SQP Hock-Schittkowski: a warm start from the solution takes <= 2 iterations", "[sqp][hs]") {
  using Def = hs::HS71;
  using P = hs::NlpBfgs<double, Def>;
  using Solver = fmp::SqpSolver<P>;
  static Solver::Workspace ws;
  Solver::Result r, w;
  const P prob;
  REQUIRE(Solver::solve(prob, fmp::SqpSettings<double>{}, hs::Nlp<double, Def>::x0(), ws, r) == fmp::Status::solved);
  REQUIRE(Solver::solve(prob, fmp::SqpSettings<double>{}, Solver::Start::from(r), ws, w) == fmp::Status::solved);
  CHECK(w.iterations <= 2);
  CHECK(w.f == Approx(r.f).epsilon(1e-9));
}
