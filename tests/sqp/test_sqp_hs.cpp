// Every problem of ../shared/testdata/nlp/hock-schittkowski.md from its standard start:
// |f - f*| <= 1e-6 max(1, |f*|) with f* the "computed" value, violation <= 1e-6 (double).
// Float on a few: |f - f*| <= 1e-3 max(1, |f*|), violation <= 1e-3.
#include <catch2/catch.hpp>

#include "hs_problems.hpp"

namespace {

template <typename S, class Def>
fmp::SqpResult<S, Def::n, Def::me, Def::mi> run(double ftol, double vtol) {
  using P = hs::Nlp<S, Def>;
  using Solver = fmp::SqpSolver<P>;
  static typename Solver::Workspace ws;
  typename Solver::Result r;
  const P prob;
  const fmp::Status st = Solver::solve(prob, fmp::SqpSettings<S>{}, P::x0(), ws, r);
  INFO(Def::name << " status " << fmp::to_string(st) << " f " << double(r.f) << " f* " << Def::fstar
                 << " viol " << double(r.max_violation) << " its " << r.iterations << " stat "
                 << double(r.stationarity));
  CHECK(st == fmp::Status::solved);
  CHECK(std::abs(double(r.f) - Def::fstar) <= ftol * std::max(1.0, std::abs(Def::fstar)));
  CHECK(double(r.max_violation) <= vtol);
  // Warm start from the solution (x, multipliers, Hessian): <= 2 iterations.
  typename Solver::Result w;
  const auto start = Solver::Start::from(r);
  CHECK(Solver::solve(prob, fmp::SqpSettings<S>{}, start, ws, w) == fmp::Status::solved);
  CHECK(w.iterations <= 2);
  CHECK(std::abs(double(w.f) - double(r.f)) <= ftol * std::max(1.0, std::abs(Def::fstar)));
  return r;
}

}  // namespace

TEST_CASE("SQP Hock-Schittkowski, double", "[sqp][hs]") {
  SECTION("HS6") { run<double, hs::HS6>(1e-6, 1e-6); }
  SECTION("HS7") { run<double, hs::HS7>(1e-6, 1e-6); }
  SECTION("HS14") { run<double, hs::HS14>(1e-6, 1e-6); }
  SECTION("HS32") { run<double, hs::HS32>(1e-6, 1e-6); }
  SECTION("HS39") { run<double, hs::HS39>(1e-6, 1e-6); }
  SECTION("HS40") { run<double, hs::HS40>(1e-6, 1e-6); }
  SECTION("HS71") { run<double, hs::HS71>(1e-6, 1e-6); }
  SECTION("HS77") { run<double, hs::HS77>(1e-6, 1e-6); }
  SECTION("HS78") { run<double, hs::HS78>(1e-6, 1e-6); }
  SECTION("HS79") { run<double, hs::HS79>(1e-6, 1e-6); }
  SECTION("HS100") { run<double, hs::HS100>(1e-6, 1e-6); }
  SECTION("HS111") { run<double, hs::HS111>(1e-6, 1e-6); }
}

TEST_CASE("SQP Hock-Schittkowski, float (looser: 1e-3 relative, violation 1e-3)", "[sqp][hs][float]") {
  SECTION("HS6") { run<float, hs::HS6>(1e-3, 1e-3); }
  SECTION("HS14") { run<float, hs::HS14>(1e-3, 1e-3); }
  SECTION("HS32") { run<float, hs::HS32>(1e-3, 1e-3); }
  SECTION("HS71") { run<float, hs::HS71>(1e-3, 1e-3); }
  SECTION("HS40") { run<float, hs::HS40>(1e-3, 1e-3); }
}
