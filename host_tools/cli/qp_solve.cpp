// qp_solve FILE...: solves each QP text file (the tests/data/qp format, tests/data/README.md)
// with the firmware QP solver and prints one CSV row per file:
//   name,status,objective,iterations,max_violation,solve_us
// A file that cannot be read gives an error on stderr naming the file and the token; the
// other files are still processed and the exit status is 66 (the tool contract's bad input).
// Two capacities are compiled in (32 variables / 16 eq / 32 rows, and 16 / 4 / 512 rows); the
// smallest that fits is used. A file that fits neither gets status capacity_exceeded.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include "cli/args.hpp"
#include "cli/tool.hpp"
#include "common/csv.hpp"
#include "fmp/qp.hpp"
#include "qp_io/qp_io.hpp"

namespace {

using Small = fmp::QpSolver<double, 32, 16, 32>;
using Many = fmp::QpSolver<double, 16, 4, 512>;
Small small_solver;  // tool-level state (host side), too large for the stack
Many many_solver;
Small::Problem small_problem;
Many::Problem many_problem;

struct Row {
  fmp::Status status = fmp::Status::capacity_exceeded;
  double objective = 0, violation = 0;
  int iterations = 0;
  double us = 0;
};

template <class Solver>
Row run(Solver& solver, typename Solver::Problem& p, const fmp::host::QpData& d) {
  Row row;
  fmp::host::to_problem(d, p);
  typename Solver::Result r;
  const auto t0 = std::chrono::steady_clock::now();
  row.status = solver.setup(p, {});
  if (row.status == fmp::Status::solved) row.status = solver.solve(r);
  const auto t1 = std::chrono::steady_clock::now();
  row.us = std::chrono::duration<double, std::micro>(t1 - t0).count();
  row.iterations = r.iterations;
  row.objective = fmp::host::objective(d, r.x.data());
  row.violation = fmp::host::max_violation(d, r.x.data());
  return row;
}

const char* kUsage =
    "usage: qp_solve FILE...\n"
    "Solves each QP file (tests/data/README.md format) with the firmware QP solver; one CSV row\n"
    "per file: name,status,objective,iterations,max_violation,solve_us.\n";

}  // namespace

int main(int argc, char** argv) {
  return fmp::host::run_tool("qp_solve", kUsage, argc, argv, [&] {
    const fmp::host::Args args(argc, argv, 1, {}, {}, static_cast<std::size_t>(argc));
    if (args.positional().empty()) throw fmp::host::UsageError("no QP file given");
    std::cout << "name,status,objective,iterations,max_violation,solve_us\n";
    int rc = fmp::host::kExitOk;
    for (const std::string& file : args.positional()) {
      fmp::host::QpData d;
      try {
        d = fmp::host::read_qp_file(file);
      } catch (const fmp::host::QpReadError& e) {
        std::cerr << "qp_solve: " << e.what() << "\n";
        rc = fmp::host::kExitBadInput;
        continue;
      }
      const int ne = d.equality_rows();
      Row row;
      if (d.n <= 32 && ne <= 16 && d.m - ne <= 32) {
        row = run(small_solver, small_problem, d);
      } else if (d.n <= 16 && ne <= 4 && d.m - ne <= 512) {
        row = run(many_solver, many_problem, d);
      }
      using fmp::host::format_double;
      std::cout << d.name << ',' << fmp::to_string(row.status) << ',' << format_double(row.objective) << ','
                << row.iterations << ',' << format_double(row.violation) << ',' << format_double(row.us)
                << '\n';
    }
    return rc;
  });
}
