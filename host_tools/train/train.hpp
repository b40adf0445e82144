// Training of feed-forward networks: Adam, mini-batches, train/validation/test split, early
// stopping, weighted MSE, standardisation fitted on the training split. Deterministic: the
// same data, configuration and seed give bit-identical weights for any thread count.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "train/model.hpp"

namespace fmp::train {

struct TrainConfig {
  int width = 64;
  int depth = 2;  // hidden layers
  Activation activation = Activation::tanh;
  double lr = 1e-3;  // Adam step size (beta1 0.9, beta2 0.999, eps 1e-8)
  int batch = 512;
  int max_epochs = 200;
  int patience = 10;           // epochs without validation improvement before stopping
  double min_delta = 1e-4;     // relative improvement that counts as improvement
  double val_fraction = 0.1;
  double test_fraction = 0.1;
  std::uint64_t seed = 1;
  // Per-output weights w_k of the loss sum_k w_k (y_k - t_k)^2 in ORIGINAL output units
  // (e.g. P: (0.25, 6.25, 0.25)). Empty = all ones.
  Eigen::VectorXd output_weights;
  int threads = 0;             // 0 = std::thread::hardware_concurrency()
  double time_limit_s = 0.0;   // 0 = none; checked after every mini-batch
  bool progress = true;        // progress line on stderr
};

// Errors on one split, original output units. e = prediction - target.
struct SplitMetrics {
  Eigen::Index samples = 0;
  Eigen::VectorXd rms;           // sqrt(mean e_k^2) per output
  Eigen::VectorXd weighted_rms;  // sqrt(w_k mean e_k^2) per output
  double weighted_rms_total = 0; // sqrt(mean sum_k w_k e_k^2); its square is the loss
};

enum class StopReason { early_stopping, max_epochs, time_limit, non_finite };
const char* to_string(StopReason r);

struct TrainResult {
  Model model;  // the parameters with the best validation loss
  SplitMetrics train, validation, test;
  int epochs = 0;          // epochs run (including the patience epochs)
  int best_epoch = 0;      // 1-based epoch of the returned parameters
  long long iterations = 0;
  StopReason stop = StopReason::max_epochs;
  double seconds = 0.0;
  double samples_per_second = 0.0;  // training samples processed (forward+backward) per s
};

// X: N x inputs, Y: N x outputs, one sample per row. Throws std::invalid_argument on bad
// shapes, non-finite data or invalid settings.
TrainResult train(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, const TrainConfig& config);

// Errors of a model on data (rows = samples); weights empty = ones.
SplitMetrics evaluate(const Model& model, const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
                      const Eigen::VectorXd& output_weights = Eigen::VectorXd());

// For the gradient check: the loss sum_n sum_k w_k (y_nk - t_nk)^2 / N of the model on
// standardised data (columns = samples, Xs: inputs x N, Ys: outputs x N, the model's own
// scaling ignored) and its gradient in the firmware parameter order (Model::firmware_params).
double loss_and_gradient(const Model& model, const Eigen::MatrixXd& Xs, const Eigen::MatrixXd& Ys,
                         const Eigen::VectorXd& weights, Eigen::VectorXd& gradient);

}  // namespace fmp::train
