// Planner-driven data aggregation (issue 15): plan seeded random tasks with the models just
// trained, so that the data gain samples exactly where the optimizer leans on the margin.
// The planner is the firmware's FootstepPlanner<double, 4>, run over the host-trained weights.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "data/dataset.hpp"
#include "fmp/footstep_planner.hpp"
#include "robot/description.hpp"
#include "train/model.hpp"

namespace fmp::models {

// Horizon of every aggregation plan: N = 4 is Table I's longer horizon, and its pairs cover
// N = 3's.
constexpr int kAggregationHorizon = 4;

struct PlannedTasks {
  std::size_t tasks = 0, solved = 0;
  std::size_t invalid = 0;            // solved plans with a planned pair that fails in the simulator
  // The same per objective (index: PlannerObjective none = 0, state = 1).
  std::size_t tasks_by_objective[2] = {0, 0}, invalid_by_objective[2] = {0, 0};
  std::vector<data::Pair> pairs;      // (s_n, a_n) of every solved plan, in task order
};

// Plans `count` tasks (s_0 and goal uniform in the robot's state box, task i drawn from
// (seed, i)) with margin threshold `epsilon`, objective alternating none/state by task, through
// P and M, and judges each plan with the robot's simulator.
// Supports the architectures the pipeline trains: depth 2, tanh, width 16 or 64; throws
// std::invalid_argument for others. Deterministic for any thread count.
PlannedTasks plan_tasks(const robot::Description& robot, const train::Model& return_map,
                        const train::Model& margin, std::size_t count, double epsilon, std::uint64_t seed,
                        unsigned threads);

}  // namespace fmp::models
