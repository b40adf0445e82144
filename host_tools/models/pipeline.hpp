// The learned-models pipeline (issue 3, spec §6): sample and label data, train the return map
// P and the failure margin M, judge them on fresh samples, export them as firmware headers,
// and write the model report. One function per stage, so tools and tests can run any part.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "data/dataset.hpp"
#include "train/train.hpp"

namespace fmp::models {

struct PipelineConfig {
  std::string name = "default";
  std::size_t samples = 300000;      // total simulated samples for training (uniform + boundary)
  double boundary_fraction = 0.3;    // share of `samples` placed by boundary bisection
  int bisections = 6;
  std::size_t test_samples = 100000; // fresh uniform samples for judging the models
  std::uint64_t seed = 1;
  bool compare_uniform_only = true;  // also train M on uniform-only data of the same size
  train::TrainConfig return_map;     // P: 4 -> 3, weights (0.25, 6.25, 0.25)
  train::TrainConfig margin;         // M: 4 -> 1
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

struct PipelineResult {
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
