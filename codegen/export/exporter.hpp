// Model exporter: writes a trained host model (fmp::train::Model) as a C++ header of
// constexpr weights that fmp::Mlp (firmware/include/fmp/mlp.hpp) instantiates.
// The text depends only on the inputs: identical model + options => byte-identical header.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fmp/robot.hpp"
#include "train/model.hpp"

namespace fmp::codegen {

struct ExportOptions {
  std::string struct_name = "Model";       // C++ identifier of the generated struct
  std::string model_name = "model";        // ::name string
  std::string name_space = "fmp::models";  // namespace of the struct
  std::string regenerate_command;          // printed in the banner ("how to regenerate")
  std::string description;                 // optional one-paragraph comment
  std::vector<std::string> input_names;    // optional; default x0.., y0..
  std::vector<std::string> output_names;
  // Key/value provenance in the given order (seed, samples, metrics, data hash, version...).
  std::vector<std::pair<std::string, std::string>> provenance;
  // Named constants written as `static constexpr double NAME = value;` (e.g. the margin
  // threshold calibrated for the planner). Names must be identifiers; values finite.
  std::vector<std::pair<std::string, double>> constants;
  // The robot the model was trained for, written as `static constexpr fmp::RobotData robot`
  // (the planner takes its box, tolerance and weights from it). `robot_source` names the
  // description in the comment above it. Without one, the header has no robot (a model a
  // planner cannot use, e.g. a test network).
  std::optional<RobotData> robot;
  std::string robot_name;    // owns the text robot->name points to
  std::string robot_source;
  // Self-test inputs, one per row. Empty: self_test_count points drawn uniformly from
  // in_offset +- sqrt(3) in_scale (the box a uniform training set standardises to) with
  // a std::mt19937_64 seeded with self_test_seed.
  Eigen::MatrixXd self_test_inputs;
  int self_test_count = 16;
  std::uint64_t self_test_seed = 20240601;
};

// The header text. Throws std::invalid_argument for an invalid model/options (non-finite
// values, bad identifiers, wrong self-test shape).
std::string export_header(const train::Model& model, const ExportOptions& options);

// Writes text to path (creating parent directories); rewrites only when the content
// differs, so unchanged models do not trigger rebuilds. Throws std::runtime_error.
void write_file(const std::string& path, const std::string& text);

// %.17g, always with a '.' or exponent so it reads as a double literal. Throws on non-finite.
std::string format_double(double v);

}  // namespace fmp::codegen
