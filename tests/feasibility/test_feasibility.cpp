// The simulator-only ground truth (host_tools/feasibility): witnesses that replay, certificates
// that the simulator confirms, determinism, refused settings.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <thread>

#include "../support/spec_box.hpp"
#include "feasibility/feasibility.hpp"

using namespace fmp;
using fmp::feasibility::Verdict;

namespace {

// Replays a witness with sim::step directly (not through feasibility::rollout): every step
// valid, every action in the box, s_1..s_{N-1} in the state box, s_N within the tolerance.
void check_witness(double y0, double xd0, double yg, double xdg, const feasibility::Result& r) {
  REQUIRE(r.verdict == Verdict::feasible);
  REQUIRE(r.alpha.size() == r.dL.size());
  double y = y0, xd = xd0;
  for (std::size_t n = 0; n < r.alpha.size(); ++n) {
    CHECK(fmp::test::SpecBox::contains(y, xd, r.alpha[n], r.dL[n]));
    const sim::StepResult s = sim::step({}, y, xd, r.alpha[n], r.dL[n]);
    REQUIRE(s.status == sim::StepStatus::valid);
    y = s.y1;
    xd = s.xd1;
    if (n + 1 < r.alpha.size()) CHECK(fmp::test::SpecBox::contains_state(y, xd));
  }
  CHECK(std::abs(y - yg) <= 0.01);
  CHECK(std::abs(xd - xdg) <= 0.02);
  CHECK(y == r.y);
  CHECK(xd == r.xd);
}

// Uniform actions from a fixed splitmix64 stream, for checks that do not use the search.
struct Actions {
  std::uint64_t state = 20261218;
  double unit() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
  double alpha() { return fmp::test::SpecBox::alpha_min + (fmp::test::SpecBox::alpha_max - fmp::test::SpecBox::alpha_min) * unit(); }
  double dL() { return fmp::test::SpecBox::dL_min + (fmp::test::SpecBox::dL_max - fmp::test::SpecBox::dL_min) * unit(); }
};

}  // namespace

TEST_CASE("feasibility: an easy task has a witness that replays, for every horizon", "[feasibility]") {
  for (int n = 1; n <= 6; ++n) {
    const double yg = n == 1 ? 1.0577 : 1.08, xdg = n == 1 ? 0.37 : 0.6;  // one hop cannot go far
    const auto r = feasibility::decide(1.05, 0.3, yg, xdg, n);
    INFO("horizon " << n);
    CHECK(int(r.alpha.size()) == n);
    check_witness(1.05, 0.3, yg, xdg, r);
  }
}

TEST_CASE("feasibility: the random seeds alone find a witness too", "[feasibility]") {
  feasibility::Settings s;
  s.planner_seeds = false;
  const auto r = feasibility::decide(1.05, 0.3, 1.08, 0.6, 3, s);
  CHECK_FALSE(r.found_by_planner);
  check_witness(1.05, 0.3, 1.08, 0.6, r);
}

TEST_CASE("feasibility: below the touchdown height no action is valid, as the simulator confirms", "[feasibility]") {
  const double y0 = 0.82;  // < cos(0.6) = 0.8253
  const auto r = feasibility::decide(y0, 0.2, 1.0, 0.0, 3);
  CHECK(r.verdict == Verdict::below_touchdown_height);
  Actions a;
  for (int i = 0; i < 500; ++i) CHECK(sim::step({}, y0, 0.2, a.alpha(), a.dL()).status != sim::StepStatus::valid);
}

TEST_CASE("feasibility: no valid first action, as random actions confirm", "[feasibility]") {
  // Found by the search on evaluate's tasks (seed 1): a low, fast backward apex.
  const double y0 = 0.82808232675170634, xd0 = -0.97396118341419191;
  const auto r = feasibility::decide(y0, xd0, 1.110103198804252, 0.69301738948015745, 4);
  CHECK(r.verdict == Verdict::no_valid_first_action);
  Actions a;
  int valid_in_box = 0;
  for (int i = 0; i < 2000; ++i) {
    const sim::StepResult s = sim::step({}, y0, xd0, a.alpha(), a.dL());
    valid_in_box += s.status == sim::StepStatus::valid && fmp::test::SpecBox::contains_state(s.y1, s.xd1);
  }
  CHECK(valid_in_box == 0);
}

TEST_CASE("feasibility: one hop cannot reverse the speed", "[feasibility]") {
  const auto r = feasibility::decide(1.0, -0.9, 1.0, 0.9, 1);
  CHECK(r.verdict == Verdict::not_found);
  CHECK(r.seeds_tried > 0);
  Actions a;  // the closest any of 5000 random actions lands is far from the goal's speed
  for (int i = 0; i < 5000; ++i) {
    const sim::StepResult s = sim::step({}, 1.0, -0.9, a.alpha(), a.dL());
    if (s.status == sim::StepStatus::valid) CHECK(s.xd1 < 0.5);
  }
}

TEST_CASE("feasibility: the same task gives the same verdict and witness, on any thread", "[feasibility]") {
  const auto a = feasibility::decide(0.95, -0.4, 1.1, 0.5, 4);
  feasibility::Result b;
  std::thread t([&] { b = feasibility::decide(0.95, -0.4, 1.1, 0.5, 4); });
  t.join();
  CHECK(a.verdict == b.verdict);
  CHECK(a.alpha == b.alpha);
  CHECK(a.dL == b.dL);
  CHECK(a.seeds_tried == b.seeds_tried);
  CHECK(a.simulator_steps == b.simulator_steps);
}

TEST_CASE("feasibility: invalid settings and horizons are refused", "[feasibility]") {
  feasibility::Settings s;
  CHECK(feasibility::validate(s).empty());
  s.lm_iterations = 0;
  CHECK(feasibility::validate(s).find("lm_iterations") != std::string::npos);
  CHECK_THROWS_AS(feasibility::decide(1.05, 0.3, 1.08, 0.6, 3, s), std::invalid_argument);
  s = {};
  s.robot.goal_tolerance_y = 0;
  CHECK(feasibility::validate(s).find("tolerance") != std::string::npos);
  s = {};
  s.first_step_grid_dl = 1;
  CHECK_FALSE(feasibility::validate(s).empty());
  CHECK_THROWS_AS(feasibility::decide(1.05, 0.3, 1.08, 0.6, 0), std::invalid_argument);
  CHECK_THROWS_AS(feasibility::decide(1.05, 0.3, 1.08, 0.6, 7), std::invalid_argument);
}
