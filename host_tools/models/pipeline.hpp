// The learned-models pipeline (issue 3, spec §6): sample and label data, train the return map
// P and the failure margin M, judge them on fresh samples, export them as firmware headers,
// and write the model report. One function per stage, so tools and tests can run any part.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "data/dataset.hpp"
#include "robot/description.hpp"
#include "train/train.hpp"

namespace fmp::models {

struct PipelineConfig {
  std::string name = "default";
  robot::Description robot = robot::builtin();  // what is sampled, simulated and exported
  std::size_t samples = 300000;      // total simulated samples for training (uniform + boundary)
  double boundary_fraction = 0.3;    // share of `samples` placed by boundary bisection
  int bisections = 6;
  std::size_t test_samples = 100000; // fresh uniform samples for judging the models
  std::uint64_t seed = 1;
  bool compare_uniform_only = true;  // also train M on uniform-only data of the same size
  train::TrainConfig return_map;     // P: 4 -> 3, weights (0.25, 6.25, 0.25)
  train::TrainConfig margin;         // M: 4 -> 1
  // Planner-driven aggregation (issue 15): after the first training, each of
  // `aggregation_rounds` rounds plans seeded tasks with the current models at margin threshold
  // `aggregation_epsilon`, adds every planned pair and `bisections` midpoints from it towards the
  // other class, relabels and retrains M (P keeps the uniform and boundary samples). Its
  // samples (aggregation_fraction of `samples`, split evenly over the rounds) come out of the
  // uniform share, so the total stays `samples`.
  int aggregation_rounds = 0;
  double aggregation_fraction = 0.0;
  double aggregation_epsilon = 0.0;
  std::size_t heldout_tasks = 2000;  // tasks of the per-round check (seeded apart from Table I's)
  double heldout_epsilon = 0.01;     // its margin threshold, and planner_epsilon without a calibration
  // eps calibration on planned pairs: the smallest candidate whose held-out plans (N = 4,
  // planner defaults otherwise) are invalid in at most this share of the tasks, for each
  // objective (Table I's target holds per cell). Half of that 1 % target, so the held-out
  // estimate's sampling error does not reach it.
  double calibration_max_invalid = 0.005;
  std::vector<double> calibration_epsilons = {0.0, 0.0025, 0.005, 0.0075, 0.01, 0.0125, 0.015, 0.02};
  unsigned threads = 0;
  std::string out_dir = "out/models";      // dataset, report, and the exported headers
  std::string export_dir;                  // also write headers here (e.g. firmware/models)
  std::string regenerate_command;          // recorded in the headers' banner
};

// Named configurations: "tiny" (tests), "default" (the main job, <= 10 min on 2 cores) and
// "full" (reproduces the committed models). Throws std::invalid_argument for other names.
PipelineConfig preset(const std::string& name);

// Precision and inclusion of M >= eps on samples whose truth is known (spec §6).
struct MarginQuality {
  double epsilon;
  double precision;  // P(valid | M >= eps)
  double inclusion;  // P(M >= eps | valid)
  std::size_t accepted;
};
std::vector<MarginQuality> margin_quality(const std::vector<double>& predicted,
                                          const std::vector<bool>& truly_valid,
                                          const std::vector<double>& epsilons);
// The smallest eps of the curve with precision >= target (the last entry if none reaches it).
MarginQuality choose_epsilon(const std::vector<MarginQuality>& curve, double target_precision);

// Held-out plans at one margin threshold.
struct EpsilonCheck {
  double epsilon = 0;
  std::size_t tasks = 0, solved = 0, invalid = 0;
  double worst_invalid_share = 0;  // the larger of the two objectives' invalid shares
};

// The models of one aggregation round (0: before aggregation), judged on fresh data.
struct RoundQuality {
  int round = 0;
  std::size_t samples = 0, planned_samples = 0;
  MarginQuality at_plan_epsilon;     // M on fresh uniform samples at the planner's default eps
  MarginQuality chosen;              // the smallest eps with precision >= 99 % there
  // Held-out tasks, N = 4, planner defaults: solved plans, and those with a pair that fails.
  std::size_t heldout_tasks = 0, heldout_solved = 0, heldout_invalid = 0;
  // The round's own aggregation plans (at aggregation_epsilon), when it ran one.
  std::size_t aggregation_tasks = 0, aggregation_solved = 0, aggregation_invalid = 0;
  std::size_t anchors_failed = 0, anchors = 0;
  std::vector<EpsilonCheck> sweep;   // held-out plans at each calibration candidate
  double calibrated_epsilon = 0;     // the sweep's choice (calibration_max_invalid)
  bool calibration_met = false;      // false: no candidate met it, the largest was taken
};

struct PipelineResult {
  std::vector<RoundQuality> rounds;  // one per aggregation round, plus round 0
  train::TrainResult return_map, margin, margin_uniform_only;
  bool has_uniform_only = false;
  data::Dataset training_data;
  // On fresh uniform samples:
  std::vector<MarginQuality> quality, quality_uniform_only;
  MarginQuality chosen, chosen_uniform_only;
  train::SplitMetrics return_map_test;   // on fresh valid samples
  std::vector<double> return_map_abs_error_percentiles;  // weighted error: 50, 90, 99 %
  std::string return_map_header, margin_header;  // header paths written
  double seconds = 0;
};

PipelineResult run_pipeline(const PipelineConfig& config);

// Writes OUT/report.md, OUT/report.json and the PNG figures (margin quality vs eps, and
// slices at y = 1.05, dL = 0.05 of truth beside learned, as the paper's Fig. 2-4).
void write_report(const PipelineConfig& config, const PipelineResult& result);

}  // namespace fmp::models
