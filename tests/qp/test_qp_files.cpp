// Every Maros-Meszaros file of tests/data/qp (and many-rows/) solves to the
// published optimum: |f - f*| <= 1e-6 max(1, |f*|) (HS268, S268: |f| <= 1e-6 absolutely,
// the exact optimum being 0), max violation <= 1e-6.
#include <catch2/catch.hpp>
#include <memory>

#include "qp_io/qp_io.hpp"
#include "qp_test_util.hpp"

namespace {

using Small = fmp::QpSolver<double, 32, 16, 32>;
using Many = fmp::QpSolver<double, 16, 4, 512>;

template <typename Solver>
void check_file(const std::string& rel, Solver& solver) {
  const std::string path = fmp::test::qp_dir() + "/" + rel;
  INFO(path);
  const fmp::host::QpData d = fmp::host::read_qp_file(path);
  typename Solver::Problem p;
  REQUIRE(fmp::host::to_problem(d, p));
  REQUIRE(solver.setup(p, typename Solver::Settings{}) == fmp::Status::solved);
  typename Solver::Result r;
  const fmp::Status st = solver.solve(r);
  INFO("status " << fmp::to_string(st) << " iterations " << r.iterations << " outer "
                 << r.outer_iterations);
  REQUIRE(st == fmp::Status::solved);
  const double f = fmp::host::objective(d, r.x.data());
  const double viol = fmp::host::max_violation(d, r.x.data());
  INFO("f " << f << " published " << d.f_opt << " violation " << viol);
  if (d.name == "HS268" || d.name == "S268") {
    CHECK(std::abs(f) <= 1e-6);
  } else {
    CHECK(std::abs(f - d.f_opt) <= 1e-6 * std::max(1.0, std::abs(d.f_opt)));
  }
  CHECK(viol <= 1e-6);
  CHECK(std::abs(r.objective + d.r - f) <= 1e-9 * std::max(1.0, std::abs(f)));
  CHECK(r.max_violation <= 1e-6);
  // Warm start from the optimal active set: ~0-1 iterations and the same answer.
  typename Solver::Result w;
  REQUIRE(solver.solve(w, r.active) == fmp::Status::solved);
  CHECK(w.iterations <= 1 + 2 * (r.outer_iterations > 1 ? 1 : 0));
  const double fw = fmp::host::objective(d, w.x.data());
  CHECK(std::abs(fw - f) <= 1e-7 * std::max(1.0, std::abs(f)));
}

}  // namespace

TEST_CASE("QP: every small Maros-Meszaros file", "[qp][files]") {
  static Small solver;
  const char* files[] = {"HS21.txt",  "TAME.txt",  "ZECEVIC2.txt", "QPTEST.txt", "HS35.txt",
                         "HS35MOD.txt", "HS76.txt", "HS51.txt",  "HS52.txt",     "HS53.txt",
                         "HS268.txt", "S268.txt",  "GENHS28.txt", "LOTSCHD.txt", "HS118.txt",
                         "QAFIRO.txt"};
  for (const char* f : files) {
    SECTION(f) { check_file(f, solver); }
  }
}

TEST_CASE("QP: many-rows Maros-Meszaros files", "[qp][files]") {
  static Many solver;  // ~70 KiB: static, not on the stack
  const char* files[] = {"many-rows/DUALC1.txt", "many-rows/DUALC2.txt", "many-rows/DUALC5.txt",
                         "many-rows/DUALC8.txt"};
  for (const char* f : files) {
    SECTION(f) { check_file(f, solver); }
  }
}

TEST_CASE("QP: float on well-conditioned files (relative tolerance 1e-4, violation 1e-4)",
          "[qp][files][float]") {
  static fmp::QpSolver<float, 32, 16, 32> solver;
  const char* files[] = {"HS21.txt", "QPTEST.txt", "HS35.txt", "HS35MOD.txt", "HS76.txt", "HS118.txt"};
  for (const char* f : files) {
    SECTION(f) {
      const fmp::host::QpData d = fmp::host::read_qp_file(fmp::test::qp_dir() + "/" + f);
      fmp::QpProblem<float, 32, 16, 32> p;
      REQUIRE(fmp::host::to_problem(d, p));
      REQUIRE(solver.setup(p, {}) == fmp::Status::solved);
      fmp::QpResult<float, 32, 16, 32> r;
      REQUIRE(solver.solve(r) == fmp::Status::solved);
      double x[32] = {};
      for (int i = 0; i < d.n; ++i) x[i] = double(r.x(i));
      const double f_val = fmp::host::objective(d, x);
      INFO(f << ": f " << f_val << " published " << d.f_opt);
      CHECK(std::abs(f_val - d.f_opt) <= 1e-4 * std::max(1.0, std::abs(d.f_opt)));
      CHECK(fmp::host::max_violation(d, x) <= 1e-4 * std::max(1.0, std::abs(d.f_opt)));
    }
  }
}
