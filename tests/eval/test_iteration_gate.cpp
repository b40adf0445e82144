// Regression gate on the SQP's work (as DAQP gates its iteration counts): the double planner on
// the 1000 Table I tasks of `evaluate --tasks 1000 --seed 1`, every cell, default settings.
// Per cell, the total SQP iterations may not grow by more than 2 % over the committed baseline
// (tests/eval/sqp_iterations_baseline.csv), and the solved count may not fall by more than
// 0.5 % of the tasks (the baseline is exact for the portable host build with g++; the margin
// is for other floating-point environments, such as -march=x86-64-v3 with FMA).
// Each run writes its counts to sqp_iterations_measured.csv in the build tree; the baseline
// changes only by copying that file over it, in a commit that says why.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "eval/eval.hpp"

using namespace fmp;
using namespace fmp::eval;

namespace {

struct CellCount {
  int tasks = 0, solved = 0, infeasible = 0, other = 0;
  long iterations = 0;
};

constexpr double kIterationGrowth = 0.02;
constexpr double kSolvedLoss = 0.005;

// Empty when `now` is within the gate against `base`, else the reason.
std::string gate_violation(const CellCount& base, const CellCount& now) {
  if (now.tasks != base.tasks) return "task count " + std::to_string(now.tasks) + " != " + std::to_string(base.tasks);
  if (double(now.iterations) > double(base.iterations) * (1 + kIterationGrowth))
    return "iterations " + std::to_string(now.iterations) + " > " + std::to_string(base.iterations) + " + 2 %";
  if (double(base.solved - now.solved) > kSolvedLoss * base.tasks)
    return "solved " + std::to_string(now.solved) + " < " + std::to_string(base.solved) + " - 0.5 % of the tasks";
  return "";
}

const char* const kHeader = "cell,tasks,solved,infeasible,other,iterations";

// Reads the baseline; a malformed line fails the test with the file and line.
std::map<std::string, CellCount> read_baseline(const std::string& path) {
  std::ifstream in(path);
  INFO("baseline " << path);
  REQUIRE(in.good());
  std::string line;
  int row = 1;
  while (std::getline(in, line) && line.rfind('#', 0) == 0) ++row;  // provenance comments
  INFO(path << ":" << row << ": the header must be " << kHeader);
  REQUIRE(line == kHeader);
  std::map<std::string, CellCount> out;
  for (++row; std::getline(in, line); ++row) {
    if (line.empty()) continue;
    INFO(path << ":" << row << ": " << line);
    std::istringstream ss(line);
    std::string name, field;
    CellCount c;
    REQUIRE(std::getline(ss, name, ','));
    std::vector<long> v;
    while (std::getline(ss, field, ',')) v.push_back(std::stol(field));
    REQUIRE(v.size() == 5);
    c.tasks = int(v[0]);
    c.solved = int(v[1]);
    c.infeasible = int(v[2]);
    c.other = int(v[3]);
    c.iterations = v[4];
    out[name] = c;
  }
  return out;
}

}  // namespace

TEST_CASE("the gate rejects 2 % more iterations or 0.5 % fewer solved plans, and nothing less", "[eval][gate]") {
  const CellCount base{1000, 600, 390, 10, 5000};
  CHECK(gate_violation(base, base).empty());
  CellCount c = base;
  c.iterations = 5100;  // exactly +2 %
  CHECK(gate_violation(base, c).empty());
  c.iterations = 5101;
  CHECK_FALSE(gate_violation(base, c).empty());
  c = base;
  c.solved = 595;  // -0.5 % of the tasks
  CHECK(gate_violation(base, c).empty());
  c.solved = 594;
  CHECK_FALSE(gate_violation(base, c).empty());
  c = base;
  c.iterations = 2000;  // fewer iterations and more solved plans always pass
  c.solved = 700;
  CHECK(gate_violation(base, c).empty());
  c.tasks = 999;
  CHECK_FALSE(gate_violation(base, c).empty());
}

TEST_CASE("SQP iterations on the 1000 Table I tasks stay within the committed baseline", "[eval][gate]") {
  const auto baseline = read_baseline(std::string(FMP_SOURCE_DIR) + "/tests/eval/sqp_iterations_baseline.csv");
  const std::vector<Task> tasks = draw_tasks(1000, 1);
  const double epsilon = PlannerSettings<double>{}.epsilon;

  const std::string measured_path = std::string(FMP_BINARY_DIR) + "/tests/eval/sqp_iterations_measured.csv";
  std::ofstream measured(measured_path);
  measured << kHeader << '\n';
  for (const Cell& cell : table1_cells()) {
    const PlannerSettings<double> settings = cell_settings(cell, epsilon);
    CellCount now;
    for (const Task& t : tasks) {
      const host::PlanRecord r = host::plan_task<double>(cell.horizon, settings, t.y0, t.xd0, t.yg, t.xdg);
      ++now.tasks;
      now.iterations += r.iterations;
      if (r.status == Status::solved) ++now.solved;
      else if (r.status == Status::infeasible) ++now.infeasible;
      else ++now.other;
    }
    const std::string name = cell_name(cell);
    measured << name << ',' << now.tasks << ',' << now.solved << ',' << now.infeasible << ',' << now.other << ','
             << now.iterations << '\n';
    INFO("cell " << name << ": measured " << now.solved << " solved, " << now.iterations
                 << " iterations (all counts: " << measured_path << ")");
    const auto it = baseline.find(name);
    CHECK(it != baseline.end());
    if (it == baseline.end()) continue;
    std::printf("%-18s solved %4d (baseline %4d)  iterations %6ld (baseline %6ld, %+.2f %%)\n", name.c_str(),
                now.solved, it->second.solved, now.iterations, it->second.iterations,
                100.0 * (double(now.iterations) / double(it->second.iterations) - 1));
    CHECK(gate_violation(it->second, now) == "");
  }
  CHECK(baseline.size() == table1_cells().size());
}
