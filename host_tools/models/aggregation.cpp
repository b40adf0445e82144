#include "models/aggregation.hpp"

#include <memory>
#include <stdexcept>
#include <string>

#include "common/csv.hpp"
#include "sim/aslip.hpp"

namespace fmp::models {

namespace {

// A generated-model struct (fmp/mlp.hpp) whose arrays are filled at run time from a host model.
// One instance per (outputs, width, role); filled before planning starts and only read during it.
template <int Out, int Width, int Role>
struct RuntimeModel {
  static constexpr int inputs = 4, outputs = Out, width = Width, depth = 2;
  static constexpr fmp::Activation activation = fmp::Activation::tanh;
  static constexpr int param_count = MlpShape<4, Out, Width, 2>::param_count;
  static inline double params[param_count];
  static inline double in_offset[4], in_scale[4], out_offset[Out], out_scale[Out];
  static inline RobotData robot{};

  static void load(const train::Model& m, const RobotData& r) {
    robot = r;
    if (m.inputs != 4 || m.outputs != Out || m.width != Width || m.depth != 2 || m.activation != activation)
      throw std::invalid_argument("aggregation: model shape does not match the planner's network");
    const std::vector<double> p = m.firmware_params();
    if (static_cast<int>(p.size()) != param_count) throw std::invalid_argument("aggregation: parameter count");
    std::copy(p.begin(), p.end(), params);
    for (int i = 0; i < 4; ++i) in_offset[i] = m.in_offset(i), in_scale[i] = m.in_scale(i);
    for (int i = 0; i < Out; ++i) out_offset[i] = m.out_offset(i), out_scale[i] = m.out_scale(i);
  }
};

template <int Width>
PlannedTasks plan_with(const robot::Description& description, const train::Model& P, const train::Model& M,
                       std::size_t count, double epsilon, std::uint64_t seed, unsigned threads) {
  using PM = RuntimeModel<3, Width, 0>;
  using MM = RuntimeModel<1, Width, 1>;
  using Planner = FootstepPlanner<double, kAggregationHorizon, PM, MM>;
  constexpr int N = kAggregationHorizon;
  PM::load(P, robot::robot_data(description));
  MM::load(M, robot::robot_data(description));
  {
    PlannerSettings<double> check;
    check.epsilon = epsilon;
    if (validate(check) != Status::solved) throw std::invalid_argument("aggregation: epsilon out of range");
  }
  using Box = typename Planner::Box;
  struct Slot {
    bool solved = false, invalid = false;
    Plan<double, N> plan;
  };
  std::vector<Slot> slots(count);
  const sim::Params sim_params = robot::nondimensional(description).params;
  host::parallel_for(count, threads, [&](std::size_t i) {
    thread_local std::unique_ptr<Planner> planner;
    if (!planner) planner = std::make_unique<Planner>();
    PlannerSettings<double> s;
    s.epsilon = epsilon;
    // The committed models were aggregated and calibrated by the planner before its restart at
    // the iteration cap; kept, so that `build_models --config full` regenerates them bit for bit.
    s.restart_on_iteration_limit = false;
    s.objective = i % 2 == 0 ? PlannerObjective::none : PlannerObjective::state;
    if (planner->setup(s) != Status::solved) return;  // validated above
    auto u = [&](unsigned c) { return data::uniform01(seed, i, c); };
    const typename Planner::Vec2 s0{Box::y_min() + (Box::y_max() - Box::y_min()) * u(0),
                                    Box::xd_min() + (Box::xd_max() - Box::xd_min()) * u(1)};
    const typename Planner::Vec2 goal{Box::y_min() + (Box::y_max() - Box::y_min()) * u(2),
                                      Box::xd_min() + (Box::xd_max() - Box::xd_min()) * u(3)};
    Slot& slot = slots[i];
    slot.solved = planner->plan(s0, goal, slot.plan) == Status::solved;
    if (!slot.solved) return;
    for (int n = 0; n < N && !slot.invalid; ++n) {
      const auto r = sim::step(sim_params, slot.plan.states(0, n), slot.plan.states(1, n), slot.plan.actions(0, n),
                               slot.plan.actions(1, n));
      slot.invalid = r.status != sim::StepStatus::valid;
    }
  });
  PlannedTasks out;
  out.tasks = count;
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const Slot& slot = slots[i];
    ++out.tasks_by_objective[i % 2];
    if (!slot.solved) continue;
    ++out.solved;
    out.invalid += slot.invalid;
    out.invalid_by_objective[i % 2] += slot.invalid;
    for (int n = 0; n < N; ++n)
      out.pairs.push_back({slot.plan.states(0, n), slot.plan.states(1, n), slot.plan.actions(0, n),
                           slot.plan.actions(1, n)});
  }
  return out;
}

}  // namespace

PlannedTasks plan_tasks(const robot::Description& robot, const train::Model& return_map,
                        const train::Model& margin, std::size_t count, double epsilon, std::uint64_t seed,
                        unsigned threads) {
  if (return_map.width != margin.width)
    throw std::invalid_argument("aggregation: P and M must have the same width");
  switch (margin.width) {
    case 16: return plan_with<16>(robot, return_map, margin, count, epsilon, seed, threads);
    case 64: return plan_with<64>(robot, return_map, margin, count, epsilon, seed, threads);
    default:
      throw std::invalid_argument("aggregation: width " + std::to_string(margin.width) +
                                  " is not supported (16 or 64)");
  }
}

}  // namespace fmp::models
