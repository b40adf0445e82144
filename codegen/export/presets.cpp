#include "export/presets.hpp"

#include <cmath>
#include <cstdio>
#include <random>

#include "export/exporter.hpp"
#include "train/rng.hpp"
#include "train/train.hpp"

namespace fmp::codegen {

std::string fnv1a64_hex(const Eigen::MatrixXd& M) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  const auto* p = reinterpret_cast<const unsigned char*>(M.data());
  const std::size_t n = static_cast<std::size_t>(M.size()) * sizeof(double);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void synthetic_data(Eigen::Index n, std::uint64_t seed, bool margin, Eigen::MatrixXd& X,
                    Eigen::MatrixXd& Y) {
  std::mt19937_64 rng(seed);
  X.resize(n, 4);
  Y.resize(n, margin ? 1 : 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double y = train::uniform(rng, 0.8, 1.2), xd = train::uniform(rng, -1.0, 1.0);
    const double a = train::uniform(rng, -0.6, 0.6), dl = train::uniform(rng, -0.05, 0.15);
    X.row(i) << y, xd, a, dl;
    if (margin) {
      Y(i, 0) = 0.08 - 2.0 * (y - 1.05) * (y - 1.05) - 0.4 * (a - 0.25 * xd) * (a - 0.25 * xd) +
                0.3 * (dl - 0.03) - 2.0 * (dl - 0.03) * (dl - 0.03);
    } else {
      Y(i, 0) = xd * std::sqrt(2.0 * std::abs(y - std::cos(a)) + 0.1) + std::sin(a);
      Y(i, 1) = y + 0.5 * dl - 0.3 * a * a + 0.05 * xd * a;
      Y(i, 2) = xd - 0.8 * std::sin(a) + 0.3 * dl * xd;
    }
  }
}

namespace {

std::string metric_string(const train::SplitMetrics& m) {
  std::string s;
  char buf[48];
  for (Eigen::Index k = 0; k < m.rms.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%s%.6g", k ? " " : "", m.rms(k));
    s += buf;
  }
  std::snprintf(buf, sizeof buf, "; weighted total %.6g", m.weighted_rms_total);
  return s + buf;
}

GeneratedFile make(const std::string& path, const std::string& struct_name,
                   const std::string& model_name, bool margin, int width, Activation act,
                   Eigen::Index samples, int epochs, int batch, std::uint64_t seed, bool placeholder,
                   const std::string& command, const std::string& version) {
  Eigen::MatrixXd X, Y;
  synthetic_data(samples, seed, margin, X, Y);
  train::TrainConfig cfg;
  cfg.width = width;
  cfg.depth = 2;
  cfg.activation = act;
  cfg.max_epochs = epochs;
  cfg.batch = batch;
  cfg.patience = 10;
  cfg.seed = seed;
  cfg.threads = 1;
  cfg.progress = false;
  if (!margin) cfg.output_weights = Eigen::Vector3d(0.25, 6.25, 0.25);
  const train::TrainResult r = train::train(X, Y, cfg);
  ExportOptions opt;
  opt.struct_name = struct_name;
  opt.model_name = model_name;
  opt.name_space = placeholder ? "fmp::models" : "fmp::test_models";
  opt.regenerate_command = command;
  opt.input_names = {"y", "xd", "alpha", "dL"};
  opt.output_names = margin ? std::vector<std::string>{"margin"}
                            : std::vector<std::string>{"dx", "y1", "xd1"};
  opt.description =
      placeholder
          ? "PLACEHOLDER MODEL: trained on a smooth synthetic function of the state-action box,\n"
            "NOT on the aSLIP simulator. It has the final shape so that the planner compiles;\n"
            "the learned-model pipeline (issue 3) overwrites this file with the real model."
          : "Tiny test network for tests/mlp (synthetic data; not a real model).";
  opt.provenance = {
      {"status", placeholder ? "PLACEHOLDER (synthetic data, not the aSLIP simulator)" : "test model"},
      {"data", margin ? "codegen synthetic_data(margin)" : "codegen synthetic_data(return_map)"},
      {"seed", std::to_string(seed)},
      {"samples", std::to_string(samples)},
      {"data_hash", "fnv1a64:" + fnv1a64_hex(X) + ":" + fnv1a64_hex(Y)},
      {"epochs", std::to_string(r.epochs) + " (best " + std::to_string(r.best_epoch) + ", " +
                     train::to_string(r.stop) + ")"},
      {"train_rms", metric_string(r.train)},
      {"validation_rms", metric_string(r.validation)},
      {"test_rms", metric_string(r.test)},
      {"project_version", version},
  };
  return {path, export_header(r.model, opt)};
}

}  // namespace

std::vector<GeneratedFile> make_test_models(const std::string& command, const std::string& version) {
  return {
      make("tests/mlp/generated/fmp_test_models/tiny_tanh.hpp", "TinyTanh", "tiny_tanh", false, 8,
           Activation::tanh, 2000, 200, 64, 7, false, command, version),
      make("tests/mlp/generated/fmp_test_models/tiny_relu.hpp", "TinyRelu", "tiny_relu", false, 8,
           Activation::relu, 2000, 200, 64, 8, false, command, version),
  };
}

std::vector<GeneratedFile> make_placeholder_models(const std::string& command,
                                                   const std::string& version) {
  return {
      make("firmware/models/fmp/models/return_map.hpp", "ReturnMapModel", "return_map", false, 64,
           Activation::tanh, 20000, 150, 256, 1, true, command, version),
      make("firmware/models/fmp/models/failure_margin.hpp", "FailureMarginModel", "failure_margin",
           true, 64, Activation::tanh, 20000, 150, 256, 2, true, command, version),
  };
}

}  // namespace fmp::codegen
