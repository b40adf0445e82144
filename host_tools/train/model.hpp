// A trained feed-forward network on the host (double, dynamic Eigen): the trainer's result,
// the exporter's input, and a reference evaluator for self-test vectors.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "fmp/mlp/activation.hpp"

namespace fmp::train {

using fmp::Activation;

// Parses "relu" | "tanh" | "softplus" | "silu"; throws std::invalid_argument otherwise.
Activation parse_activation(const std::string& name);

struct Model {
  int inputs = 0;
  int outputs = 0;
  int width = 0;
  int depth = 0;  // hidden layers
  Activation activation = Activation::tanh;
  // weights[l]: fan_out x fan_in, l = 0..depth (the last one is the linear output layer).
  std::vector<Eigen::MatrixXd> weights;
  std::vector<Eigen::VectorXd> biases;
  // x_s = (x - in_offset) ./ in_scale;  y = y_s .* out_scale + out_offset.
  Eigen::VectorXd in_offset, in_scale, out_offset, out_scale;

  // Rows are samples: X is N x inputs, the result N x outputs (original units).
  Eigen::MatrixXd predict(const Eigen::MatrixXd& X) const;
  // One sample.
  Eigen::VectorXd predict_one(const Eigen::VectorXd& x) const;
  // dy/dx at x (outputs x inputs, original units).
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& x) const;

  // Parameters in the firmware's layout (fmp/mlp.hpp): per layer W row-major, then b.
  std::vector<double> firmware_params() const;
  int param_count() const;
  // Throws std::invalid_argument when shapes are inconsistent or values non-finite.
  void validate() const;
};

// A model with standard scaling (offset 0, scale 1), Xavier (tanh) or He (relu, softplus,
// silu) uniform weights drawn from a seeded std::mt19937_64, zero biases.
Model make_model(int inputs, int outputs, int width, int depth, Activation activation,
                 std::uint64_t seed);

// Text serialisation (%.17g, round-trips exactly). Throw std::runtime_error on failure.
void save_model(const Model& model, const std::string& path);
Model load_model(const std::string& path);

}  // namespace fmp::train
