#include "models/pipeline.hpp"

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "common/csv.hpp"
#include "export/exporter.hpp"

namespace fmp::models {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

train::TrainConfig base_train(std::uint64_t seed, int max_epochs, double time_limit) {
  train::TrainConfig c;
  c.width = 64;
  c.depth = 2;
  c.activation = train::Activation::tanh;
  c.lr = 1e-3;
  c.batch = 512;
  c.max_epochs = max_epochs;
  c.patience = 12;
  c.seed = seed;
  c.time_limit_s = time_limit;
  return c;
}

Eigen::MatrixXd to_matrix(const std::vector<data::Pair>& v, const std::vector<std::size_t>& rows) {
  Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), 4);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (int d = 0; d < 4; ++d) X(static_cast<Eigen::Index>(r), d) = v[rows[r]][static_cast<std::size_t>(d)];
  return X;
}

std::vector<std::size_t> all_rows(std::size_t n) {
  std::vector<std::size_t> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = i;
  return r;
}

train::TrainResult train_margin(const data::Dataset& ds, const train::TrainConfig& cfg) {
  const auto rows = all_rows(ds.size());
  Eigen::MatrixXd X = to_matrix(ds.inputs, rows);
  Eigen::MatrixXd Y(X.rows(), 1);
  for (Eigen::Index i = 0; i < X.rows(); ++i) Y(i, 0) = ds.margin[static_cast<std::size_t>(i)];
  return train::train(X, Y, cfg);
}

std::string fmt(double v) { return host::format_double(v); }

std::vector<std::pair<std::string, std::string>> provenance(const PipelineConfig& c, const data::Dataset& ds,
                                                            const train::TrainResult& r) {
  return {{"pipeline", "host_tools/models (issue 3), configuration '" + c.name + "'"},
          {"seed", std::to_string(c.seed)},
          {"samples", std::to_string(ds.size()) + " (" + std::to_string(ds.uniform_count) + " uniform + " +
                          std::to_string(ds.adaptive_count) + " boundary)"},
          {"data_hash", "fnv1a64:" + ds.hash()},
          {"activation", to_string(r.model.activation)},
          {"epochs", std::to_string(r.epochs) + " (best " + std::to_string(r.best_epoch) + ", " +
                         train::to_string(r.stop) + ")"},
          {"test_weighted_rms", fmt(r.test.weighted_rms_total)},
          {"project_version", FMP_VERSION}};
}
}  // namespace

PipelineConfig preset(const std::string& name) {
  PipelineConfig c;
  c.name = name;
  if (name == "tiny") {
    c.samples = 20000;
    c.test_samples = 20000;
    c.return_map = base_train(c.seed, 40, 0);
    c.margin = base_train(c.seed + 1, 40, 0);
    c.return_map.width = c.margin.width = 16;
  } else if (name == "default") {
    // The main job's configuration: capped epochs (no time limit), so the result is the same
    // on any machine; about 5 minutes on this 2-core machine.
    c.samples = 300000;
    c.test_samples = 100000;
    c.return_map = base_train(c.seed, 200, 0);
    c.margin = base_train(c.seed + 1, 40, 0);
  } else if (name == "full") {
    // The configuration of the committed models (firmware/models).
    c.samples = 1000000;
    c.test_samples = 200000;
    c.compare_uniform_only = false;
    c.return_map = base_train(c.seed, 300, 0);
    c.margin = base_train(c.seed + 1, 60, 0);
  } else {
    throw std::invalid_argument("unknown configuration '" + name + "' (tiny, default, full)");
  }
  c.return_map.output_weights.resize(3);  // P's weighted error of spec §6
  c.return_map.output_weights << 0.25, 6.25, 0.25;
  return c;
}

std::vector<MarginQuality> margin_quality(const std::vector<double>& predicted,
                                          const std::vector<bool>& truly_valid,
                                          const std::vector<double>& epsilons) {
  if (predicted.size() != truly_valid.size()) throw std::invalid_argument("margin_quality: size mismatch");
  std::size_t valid_total = 0;
  for (bool v : truly_valid) valid_total += v;
  std::vector<MarginQuality> out;
  for (double eps : epsilons) {
    std::size_t accepted = 0, accepted_valid = 0;
    for (std::size_t i = 0; i < predicted.size(); ++i) {
      if (predicted[i] >= eps) {
        ++accepted;
        accepted_valid += truly_valid[i];
      }
    }
    out.push_back({eps, accepted ? double(accepted_valid) / double(accepted) : 1.0,
                   valid_total ? double(accepted_valid) / double(valid_total) : 0.0, accepted});
  }
  return out;
}

MarginQuality choose_epsilon(const std::vector<MarginQuality>& curve, double target_precision) {
  if (curve.empty()) throw std::invalid_argument("choose_epsilon: empty curve");
  for (const auto& q : curve)
    if (q.precision >= target_precision && q.accepted > 0) return q;
  return curve.back();
}

PipelineResult run_pipeline(const PipelineConfig& c) {
  const auto t0 = std::chrono::steady_clock::now();
  const sim::Params params;
  PipelineResult res;
  std::filesystem::create_directories(c.out_dir);
  auto log = [&](const std::string& s) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cerr << "[models " << static_cast<int>(t) << " s] " << s << '\n';
  };

  // 1. Data: uniform + boundary samples, labelled.
  const std::size_t boundary = static_cast<std::size_t>(c.boundary_fraction * double(c.samples));
  data::Dataset& ds = res.training_data;
  ds = data::sample_uniform(c.samples - boundary, c.seed, params, c.threads);
  data::add_boundary_samples(ds, boundary, c.bisections, params, c.threads);
  data::label_margins(ds, c.threads);
  data::save_dataset(c.out_dir + "/data", ds, params);
  {
    const auto n = ds.counts();
    log("data: " + std::to_string(ds.size()) + " samples (" + std::to_string(ds.uniform_count) + " uniform, " +
        std::to_string(ds.adaptive_count) + " boundary), " + std::to_string(n[0]) + " valid");
  }

  // 2. P on valid samples, M on all.
  std::vector<std::size_t> valid_rows;
  for (std::size_t i = 0; i < ds.size(); ++i)
    if (ds.valid(i)) valid_rows.push_back(i);
  {
    Eigen::MatrixXd X = to_matrix(ds.inputs, valid_rows);
    Eigen::MatrixXd Y(X.rows(), 3);
    for (std::size_t r = 0; r < valid_rows.size(); ++r)
      for (int k = 0; k < 3; ++k) Y(static_cast<Eigen::Index>(r), k) = ds.next[valid_rows[r]][static_cast<std::size_t>(k)];
    log("training the return map P on " + std::to_string(X.rows()) + " valid samples");
    auto cfg = c.return_map;
    cfg.threads = static_cast<int>(c.threads);
    res.return_map = train::train(X, Y, cfg);
  }
  log("training the failure margin M on " + std::to_string(ds.size()) + " samples");
  {
    auto cfg = c.margin;
    cfg.threads = static_cast<int>(c.threads);
    res.margin = train_margin(ds, cfg);
    if (c.compare_uniform_only) {
      data::Dataset du = data::sample_uniform(c.samples, c.seed, params, c.threads);
      data::label_margins(du, c.threads);
      log("training M on uniform-only data of the same size, for comparison");
      res.margin_uniform_only = train_margin(du, cfg);
      res.has_uniform_only = true;
    }
  }

  // 3. Judge both on fresh samples never used in training.
  const data::Dataset test = data::sample_uniform(c.test_samples, c.seed * 7919 + 104729, params, c.threads);
  const Eigen::MatrixXd Xt = to_matrix(test.inputs, all_rows(test.size()));
  std::vector<bool> truth(test.size());
  for (std::size_t i = 0; i < test.size(); ++i) truth[i] = test.valid(i);
  std::vector<double> eps;
  for (int k = -10; k <= 60; ++k) eps.push_back(0.005 * k);
  auto judge = [&](const train::Model& m, std::vector<MarginQuality>& curve, MarginQuality& chosen) {
    const Eigen::MatrixXd pred = m.predict(Xt);
    std::vector<double> p(test.size());
    for (std::size_t i = 0; i < test.size(); ++i) p[i] = pred(static_cast<Eigen::Index>(i), 0);
    curve = margin_quality(p, truth, eps);
    chosen = choose_epsilon(curve, 0.99);
  };
  judge(res.margin.model, res.quality, res.chosen);
  if (res.has_uniform_only) judge(res.margin_uniform_only.model, res.quality_uniform_only, res.chosen_uniform_only);
  {
    std::vector<std::size_t> tv;
    for (std::size_t i = 0; i < test.size(); ++i)
      if (test.valid(i)) tv.push_back(i);
    Eigen::MatrixXd X = to_matrix(test.inputs, tv), Y(X.rows(), 3);
    for (std::size_t r = 0; r < tv.size(); ++r)
      for (int k = 0; k < 3; ++k) Y(static_cast<Eigen::Index>(r), k) = test.next[tv[r]][static_cast<std::size_t>(k)];
    res.return_map_test = train::evaluate(res.return_map.model, X, Y, c.return_map.output_weights);
    const Eigen::MatrixXd P = res.return_map.model.predict(X);
    std::vector<double> e(tv.size());
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += c.return_map.output_weights(k) * std::pow(P(i, k) - Y(i, k), 2);
      e[static_cast<std::size_t>(i)] = std::sqrt(s);
    }
    std::sort(e.begin(), e.end());
    for (double q : {0.5, 0.9, 0.99})
      res.return_map_abs_error_percentiles.push_back(e.empty() ? kNaN : e[static_cast<std::size_t>(q * double(e.size() - 1))]);
  }
  {
    char line[160];
    std::snprintf(line, sizeof line, "M on fresh samples: precision %.2f %%, inclusion %.2f %% at eps %.3f",
                  100 * res.chosen.precision, 100 * res.chosen.inclusion, res.chosen.epsilon);
    log(line);
  }

  // 4. Export.
  auto export_pair = [&](const std::string& root) {
    codegen::ExportOptions p;
    p.struct_name = "ReturnMapModel";
    p.model_name = "return_map";
    p.regenerate_command = c.regenerate_command;
    p.description = "The learned return map P(y, xd, alpha, dL) -> (dx, y', xd') of spec §6.";
    p.input_names = {"y", "xd", "alpha", "dL"};
    p.output_names = {"dx", "y1", "xd1"};
    p.provenance = provenance(c, ds, res.return_map);
    codegen::ExportOptions m = p;
    m.struct_name = "FailureMarginModel";
    m.model_name = "failure_margin";
    m.description = "The learned failure margin M(y, xd, alpha, dL) of spec §6: a signed weighted distance "
                    "to the failure set, positive where the step is valid.";
    m.output_names = {"margin"};
    m.provenance = provenance(c, ds, res.margin);
    m.provenance.push_back({"chosen_epsilon", fmt(res.chosen.epsilon)});
    m.provenance.push_back({"precision_at_epsilon", fmt(res.chosen.precision)});
    m.provenance.push_back({"inclusion_at_epsilon", fmt(res.chosen.inclusion)});
    const std::string rp = root + "/fmp/models/return_map.hpp", mp = root + "/fmp/models/failure_margin.hpp";
    codegen::write_file(rp, codegen::export_header(res.return_map.model, p));
    codegen::write_file(mp, codegen::export_header(res.margin.model, m));
    res.return_map_header = rp;
    res.margin_header = mp;
  };
  export_pair(c.out_dir + "/headers");
  if (!c.export_dir.empty()) export_pair(c.export_dir);
  train::save_model(res.return_map.model, c.out_dir + "/return_map.model");
  train::save_model(res.margin.model, c.out_dir + "/failure_margin.model");
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace fmp::models
