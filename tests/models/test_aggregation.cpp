// Planner-driven aggregation (host_tools/models/aggregation.hpp, issue 15).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "export/exporter.hpp"
#include "data/dataset.hpp"
#include "fmp/planner_instances.hpp"
#include "fmp/models/failure_margin.hpp"
#include "fmp/models/return_map.hpp"
#include "models/aggregation.hpp"
#include "models/pipeline.hpp"
#include "sim/aslip.hpp"

using namespace fmp;

namespace {

// The generated header's network as a host model (the inverse of Model::firmware_params).
template <class H>
train::Model from_header() {
  train::Model m;
  m.inputs = H::inputs;
  m.outputs = H::outputs;
  m.width = H::width;
  m.depth = H::depth;
  m.activation = H::activation;
  int off = 0;
  for (int l = 0; l <= H::depth; ++l) {
    const int fan_in = l == 0 ? H::inputs : H::width, fan_out = l == H::depth ? H::outputs : H::width;
    Eigen::MatrixXd W(fan_out, fan_in);
    for (int r = 0; r < fan_out; ++r)
      for (int c = 0; c < fan_in; ++c) W(r, c) = H::params[off + r * fan_in + c];
    off += fan_out * fan_in;
    Eigen::VectorXd b(fan_out);
    for (int r = 0; r < fan_out; ++r) b(r) = H::params[off + r];
    off += fan_out;
    m.weights.push_back(W);
    m.biases.push_back(b);
  }
  m.in_offset.resize(H::inputs), m.in_scale.resize(H::inputs);
  m.out_offset.resize(H::outputs), m.out_scale.resize(H::outputs);
  for (int i = 0; i < H::inputs; ++i) m.in_offset(i) = H::in_offset[i], m.in_scale(i) = H::in_scale[i];
  for (int i = 0; i < H::outputs; ++i) m.out_offset(i) = H::out_offset[i], m.out_scale(i) = H::out_scale[i];
  m.validate();
  return m;
}

}  // namespace

TEST_CASE("aggregation plans with run-time weights exactly as the firmware planner with the headers", "[models]") {
  const train::Model P = from_header<models::ReturnMapModel>(), M = from_header<models::FailureMarginModel>();
  constexpr std::size_t kTasks = 96;
  constexpr std::uint64_t kSeed = 77;
  const models::PlannedTasks a = models::plan_tasks(robot::builtin(), P, M, kTasks, 0.01, kSeed, 2);
  const models::PlannedTasks b = models::plan_tasks(robot::builtin(), P, M, kTasks, 0.01, kSeed, 1);
  REQUIRE(a.tasks == kTasks);
  CHECK(a.solved == b.solved);
  CHECK(a.pairs == b.pairs);  // thread count does not matter

  // The independent expectation: the firmware planner over the committed headers, on the
  // documented task draw, and the simulator's verdict on each planned pair.
  using Planner = FootstepPlanner<double, models::kAggregationHorizon>;
  auto planner = std::make_unique<Planner>();
  using Box = HopperBox<double>;
  std::vector<data::Pair> pairs;
  std::size_t solved = 0, invalid = 0;
  const sim::Params sp;  // the spec's parameters: the paper robot's
  for (std::size_t i = 0; i < kTasks; ++i) {
    PlannerSettings<double> s;
    s.epsilon = 0.01;
    s.objective = i % 2 == 0 ? PlannerObjective::none : PlannerObjective::state;
    REQUIRE(planner->setup(s) == Status::solved);
    auto u = [&](unsigned c) { return data::uniform01(kSeed, i, c); };
    const Planner::Vec2 s0{Box::y_min() + (Box::y_max() - Box::y_min()) * u(0), Box::xd_min() + (Box::xd_max() - Box::xd_min()) * u(1)};
    const Planner::Vec2 g{Box::y_min() + (Box::y_max() - Box::y_min()) * u(2), Box::xd_min() + (Box::xd_max() - Box::xd_min()) * u(3)};
    Plan<double, models::kAggregationHorizon> plan;
    if (planner->plan(s0, g, plan) != Status::solved) continue;
    ++solved;
    bool bad = false;
    for (int n = 0; n < models::kAggregationHorizon; ++n) {
      pairs.push_back({plan.states(0, n), plan.states(1, n), plan.actions(0, n), plan.actions(1, n)});
      bad = bad || sim::step(sp, plan.states(0, n), plan.states(1, n), plan.actions(0, n), plan.actions(1, n)).status !=
                       sim::StepStatus::valid;
    }
    invalid += bad;
  }
  CHECK(solved > kTasks / 4);  // not vacuous
  CHECK(a.solved == solved);
  CHECK(a.invalid == invalid);
  CHECK(a.pairs == pairs);

  train::Model narrow = M;
  narrow.width = 32;
  CHECK_THROWS_AS(models::plan_tasks(robot::builtin(), P, narrow, 4, 0.01, kSeed, 1), std::invalid_argument);
  CHECK_THROWS_AS(models::plan_tasks(robot::builtin(), P, M, 4, 5.0, kSeed, 1), std::invalid_argument);
}

namespace {
struct ModelWithoutThreshold {};
}  // namespace

TEST_CASE("the planner's default margin threshold is the margin header's calibrated one", "[models]") {
  CHECK(PlannerSettings<double>{}.epsilon == models::FailureMarginModel::planner_epsilon);
  CHECK(PlannerSettings<float>{}.epsilon == float(models::FailureMarginModel::planner_epsilon));
  CHECK(planner_detail::DefaultEpsilon<ModelWithoutThreshold>::value == 0.01);  // headers without one
  const std::string calibration = [] {
    for (const auto& kv : models::FailureMarginModel::provenance)
      if (std::string(kv[0]) == "planner_epsilon_calibration") return std::string(kv[1]);
    return std::string();
  }();
  CHECK(calibration.find("invalid/tasks per eps") != std::string::npos);
}

TEST_CASE("anchored samples bisect from each anchor towards the other class", "[models][data]") {
  const robot::Model p = robot::nondimensional(robot::builtin());
  data::Dataset a = data::sample_uniform(3000, 9, p, 1), b = data::sample_uniform(3000, 9, p, 2);
  std::vector<data::Pair> anchors;
  for (std::uint64_t i = 0; i < 200; ++i) anchors.push_back(data::uniform_pair(p, 1234, i));
  const std::size_t failed_a = data::add_anchored_samples(a, anchors, 5, p, 1);
  const std::size_t failed_b = data::add_anchored_samples(b, anchors, 5, p, 2);
  REQUIRE(a.size() == 3000 + 200 * 6);
  CHECK(a.planned_count == 1200);
  CHECK(a.adaptive_count == 1200);
  CHECK(a.hash() == b.hash());
  CHECK(failed_a == failed_b);
  std::size_t failed = 0;
  for (std::size_t k = 0; k < anchors.size(); ++k) {
    CHECK(a.inputs[3000 + 6 * k] == anchors[k]);  // the anchor itself is kept, first
    failed += !a.valid(3000 + 6 * k);
  }
  CHECK(failed == failed_a);
  CHECK(failed > 0);
  CHECK(failed < anchors.size());
  data::label_margins(a, p.margin_weights, 2);
  double uniform_abs = 0, bisected_abs = 0;
  for (std::size_t i = 0; i < 3000; ++i) uniform_abs += std::fabs(a.margin[i]);
  for (std::size_t k = 0; k < anchors.size(); ++k) bisected_abs += std::fabs(a.margin[3000 + 6 * k + 5]);
  // The last midpoint of each anchor sits at the boundary, far closer than a uniform sample.
  CHECK(bisected_abs / double(anchors.size()) < 0.1 * uniform_abs / 3000.0);
  CHECK_THROWS_AS(data::add_anchored_samples(a, anchors, -1, p, 1), std::invalid_argument);
}

TEST_CASE("the pipeline's aggregation rounds keep the sample count and are deterministic", "[models]") {
  auto run = [](unsigned threads) {
    auto c = models::preset("tiny");
    c.aggregation_rounds = 2;
    c.aggregation_fraction = 0.2;
    c.heldout_tasks = 200;
    c.compare_uniform_only = false;
    c.threads = threads;
    c.return_map.progress = c.margin.progress = false;
    c.out_dir = (std::filesystem::temp_directory_path() / ("fmp_aggregation_" + std::to_string(threads))).string();
    return std::make_pair(c, models::run_pipeline(c));
  };
  const auto [c, r] = run(1);
  const auto [c2, r2] = run(2);
  const data::Dataset& d = r.training_data;
  REQUIRE(r.rounds.size() == 3);
  CHECK(r.rounds[0].planned_samples == 0);
  CHECK(r.rounds[1].planned_samples > 0);
  CHECK(r.rounds[2].planned_samples > r.rounds[1].planned_samples);
  CHECK(d.planned_count == r.rounds[2].planned_samples);
  CHECK(d.size() <= c.samples);
  CHECK(d.size() > c.samples - 2 * 7);  // at most one anchor's worth short per round
  CHECK(d.uniform_count == c.samples - std::size_t(0.3 * double(c.samples)) - std::size_t(0.2 * double(c.samples)));
  for (const auto& q : r.rounds) CHECK(q.heldout_tasks == 200);
  // The calibration takes the smallest candidate within the invalid-share target.
  const models::RoundQuality& last = r.rounds.back();
  REQUIRE(last.sweep.size() == c.calibration_epsilons.size());
  double expected = c.calibration_epsilons.back();
  for (const auto& e : last.sweep) {
    CHECK(e.tasks == 200);
    CHECK(e.invalid <= e.solved);
    CHECK(e.worst_invalid_share >= double(e.invalid) / double(e.tasks) - 1e-12);  // a max is >= the mean
    if (e.worst_invalid_share <= c.calibration_max_invalid) {
      expected = e.epsilon;
      break;
    }
  }
  CHECK(last.calibrated_epsilon == expected);
  {
    std::ifstream h(c.out_dir + "/headers/fmp/models/failure_margin.hpp");
    std::stringstream text;
    text << h.rdbuf();
    CHECK(text.str().find("static constexpr double planner_epsilon = " + codegen::format_double(expected) + ";") !=
          std::string::npos);
    CHECK(text.str().find("planner_epsilon_calibration") != std::string::npos);
  }
  // P learns from the uniform and boundary samples only (they come first), M from all.
  std::size_t valid_before_aggregation = 0;
  for (std::size_t i = 0; i + d.planned_count < d.size(); ++i) valid_before_aggregation += d.valid(i);
  CHECK(std::size_t(r.return_map.train.samples + r.return_map.validation.samples + r.return_map.test.samples) ==
        valid_before_aggregation);
  CHECK(std::size_t(r.margin.train.samples + r.margin.validation.samples + r.margin.test.samples) == d.size());
  CHECK(d.hash() == r2.training_data.hash());
  CHECK(r.margin.model.firmware_params() == r2.margin.model.firmware_params());

  auto bad = c;
  bad.aggregation_fraction = 0.8;  // with boundary 0.3, nothing uniform would be left
  CHECK_THROWS_AS(models::run_pipeline(bad), std::invalid_argument);
}
