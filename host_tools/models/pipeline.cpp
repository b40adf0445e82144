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
#include "models/aggregation.hpp"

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
// For text a person reads (logs, provenance lines): 4 significant digits.
std::string short_num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// `with_planned`: whether the model learned from the planner-driven samples (M) or only from the
// uniform and boundary samples before them (P).
std::vector<std::pair<std::string, std::string>> provenance(const PipelineConfig& c, const data::Dataset& ds,
                                                            const train::TrainResult& r, bool with_planned) {
  std::string planned;
  if (ds.planned_count > 0)
    planned = with_planned ? " + " + std::to_string(ds.planned_count) + " planner-driven"
                           : "; not the " + std::to_string(ds.planned_count) + " planner-driven that follow them";
  std::vector<std::pair<std::string, std::string>> p = {
      {"pipeline", "host_tools/models (issue 3), configuration '" + c.name + "'"},
      {"robot", robot::identify(c.robot)},
      {"seed", std::to_string(c.seed)},
      {"samples", std::to_string(with_planned ? ds.size() : ds.size() - ds.planned_count) + " (" +
                      std::to_string(ds.uniform_count) + " uniform + " +
                      std::to_string(ds.adaptive_count - ds.planned_count) + " boundary" + planned + ")"},
      {"data_hash", "fnv1a64:" + ds.hash()},
      {"activation", to_string(r.model.activation)},
      {"epochs", std::to_string(r.epochs) + " (best " + std::to_string(r.best_epoch) + ", " +
                     train::to_string(r.stop) + ")"},
      {"test_weighted_rms", fmt(r.test.weighted_rms_total)},
      {"project_version", FMP_VERSION}};
  if (c.aggregation_rounds > 0)
    p.insert(p.begin() + 4, {"aggregation", std::to_string(c.aggregation_rounds) + " rounds at eps " +
                                                fmt(c.aggregation_epsilon) + " (horizon " +
                                                std::to_string(kAggregationHorizon) + ")"});
  return p;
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
    c.aggregation_rounds = 1;
    c.aggregation_fraction = 0.1;
    c.heldout_tasks = 500;
  } else if (name == "default") {
    // The main job's configuration: capped epochs (no time limit), so the result is the same
    // on any machine.
    c.samples = 300000;
    c.test_samples = 100000;
    c.return_map = base_train(c.seed, 200, 0);
    c.margin = base_train(c.seed + 1, 40, 0);
    c.aggregation_rounds = 2;  // the full pipeline's shape, smaller
    c.aggregation_fraction = 0.1;
    c.aggregation_epsilon = 0.0;
  } else if (name == "full") {
    // The configuration of the committed models (firmware/models).
    c.samples = 1000000;
    c.test_samples = 200000;
    c.compare_uniform_only = false;
    c.return_map = base_train(c.seed, 300, 0);
    c.margin = base_train(c.seed + 1, 60, 0);
    // 150000 of the million from three rounds of planner-driven aggregation at eps 0, where
    // the planner leans on the margin hardest (docs/design-notes.md, "Planner-driven aggregation").
    c.aggregation_rounds = 3;
    c.aggregation_fraction = 0.15;
    c.aggregation_epsilon = 0.0;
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
  const robot::Model robot = robot::nondimensional(c.robot);
  PipelineResult res;
  std::filesystem::create_directories(c.out_dir);
  auto log = [&](const std::string& s) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cerr << "[models " << static_cast<int>(t) << " s] " << s << '\n';
  };

  // 1. Data: uniform + boundary samples, labelled.
  if (c.aggregation_rounds < 0 || !(c.aggregation_fraction >= 0 && c.aggregation_fraction < 1) ||
      !(c.boundary_fraction >= 0 && c.boundary_fraction + c.aggregation_fraction < 1))
    throw std::invalid_argument("aggregation_rounds must be >= 0 and boundary + aggregation fractions < 1");
  const std::size_t boundary = static_cast<std::size_t>(c.boundary_fraction * double(c.samples));
  const std::size_t aggregated =
      c.aggregation_rounds > 0 ? static_cast<std::size_t>(c.aggregation_fraction * double(c.samples)) : 0;
  data::Dataset& ds = res.training_data;
  ds = data::sample_uniform(c.samples - boundary - aggregated, c.seed, robot, c.threads);
  data::add_boundary_samples(ds, boundary, c.bisections, robot, c.threads);
  data::label_margins(ds, robot.margin_weights, c.threads);
  {
    const auto n = ds.counts();
    log("data: " + std::to_string(ds.size()) + " samples (" + std::to_string(ds.uniform_count) + " uniform, " +
        std::to_string(ds.adaptive_count) + " boundary), " + std::to_string(n[0]) + " valid");
  }

  // Fresh uniform samples, never trained on, judge every round's models.
  const data::Dataset test = data::sample_uniform(c.test_samples, c.seed * 7919 + 104729, robot, c.threads);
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

  // 2. P on valid samples, M on all.
  // P is trained once, on the uniform and boundary samples only: planner-driven samples
  // crowd the failure boundary, where P is not used, and cost it accuracy along the plans
  // (docs/design-notes.md, "Planner-driven aggregation").
  {
    std::vector<std::size_t> valid_rows;
    for (std::size_t i = 0; i < ds.size(); ++i)
      if (ds.valid(i)) valid_rows.push_back(i);
    Eigen::MatrixXd X = to_matrix(ds.inputs, valid_rows);
    Eigen::MatrixXd Y(X.rows(), 3);
    for (std::size_t r = 0; r < valid_rows.size(); ++r)
      for (int k = 0; k < 3; ++k)
        Y(static_cast<Eigen::Index>(r), k) = ds.next[valid_rows[r]][static_cast<std::size_t>(k)];
    log("training the return map P on " + std::to_string(X.rows()) + " valid samples");
    auto cfg = c.return_map;
    cfg.threads = static_cast<int>(c.threads);
    res.return_map = train::train(X, Y, cfg);
  }
  auto retrain_margin = [&] {
    log("training the failure margin M on " + std::to_string(ds.size()) + " samples");
    auto cfg = c.margin;
    cfg.threads = static_cast<int>(c.threads);
    res.margin = train_margin(ds, cfg);
  };
  retrain_margin();

  // 2b. Planner-driven aggregation rounds, each judged before the next.
  const double plan_epsilon = c.heldout_epsilon;
  auto judge_round = [&](RoundQuality& q) {
    std::vector<MarginQuality> curve;
    judge(res.margin.model, curve, q.chosen);
    q.at_plan_epsilon = margin_quality(
        [&] {
          const Eigen::MatrixXd pred = res.margin.model.predict(Xt);
          return std::vector<double>(pred.data(), pred.data() + pred.size());
        }(),
        truth, {plan_epsilon})[0];
    q.samples = ds.size();
    q.planned_samples = ds.planned_count;
    if (c.heldout_tasks > 0) {
      const std::uint64_t heldout_seed = c.seed * 0x9E3779B97F4A7C15ULL + 0xA66;
      const PlannedTasks h =
          plan_tasks(c.robot, res.return_map.model, res.margin.model, c.heldout_tasks, plan_epsilon, heldout_seed, c.threads);
      q.heldout_tasks = h.tasks;
      q.heldout_solved = h.solved;
      q.heldout_invalid = h.invalid;
      q.calibrated_epsilon = c.calibration_epsilons.empty() ? plan_epsilon : c.calibration_epsilons.back();
      bool chosen = false;
      for (double e : c.calibration_epsilons) {
        const PlannedTasks t = e == plan_epsilon ? h
                                                 : plan_tasks(c.robot, res.return_map.model, res.margin.model, c.heldout_tasks,
                                                              e, heldout_seed, c.threads);
        double worst = 0;
        for (int o = 0; o < 2; ++o)
          if (t.tasks_by_objective[o] > 0)
            worst = std::max(worst, double(t.invalid_by_objective[o]) / double(t.tasks_by_objective[o]));
        q.sweep.push_back({e, t.tasks, t.solved, t.invalid, worst});
        if (!chosen && worst <= c.calibration_max_invalid) {
          q.calibrated_epsilon = e;
          chosen = q.calibration_met = true;
        }
      }
    }
    char line[200];
    std::snprintf(line, sizeof line,
                  "round %d: M precision %.2f %%, inclusion %.2f %% at eps %.4g; held-out plans solved %zu, "
                  "invalid %zu of %zu",
                  q.round, 100 * q.at_plan_epsilon.precision, 100 * q.at_plan_epsilon.inclusion, plan_epsilon,
                  q.heldout_solved, q.heldout_invalid, q.heldout_tasks);
    log(line);
    std::string sweep = "round " + std::to_string(q.round) + " eps sweep (solved/invalid):";
    for (const auto& e : q.sweep)
      sweep += " " + short_num(e.epsilon) + ": " + std::to_string(e.solved) + "/" + std::to_string(e.invalid) + " (worst " +
               short_num(100 * e.worst_invalid_share) + " %)";
    log(sweep + "; calibrated eps " + short_num(q.calibrated_epsilon) +
        (q.calibration_met ? "" : " (no candidate meets the invalid-share target)"));
  };
  if (c.aggregation_rounds > 0 || c.heldout_tasks > 0) {
    RoundQuality q0;
    judge_round(q0);
    res.rounds.push_back(q0);
  }
  std::size_t aggregated_so_far = 0;
  for (int round = 1; round <= c.aggregation_rounds; ++round) {
    const std::size_t quota = aggregated * static_cast<std::size_t>(round) / static_cast<std::size_t>(c.aggregation_rounds) -
                              aggregated_so_far;
    const std::size_t per_anchor = 1 + static_cast<std::size_t>(c.bisections);
    const std::size_t anchors_wanted = quota / per_anchor;
    RoundQuality q;
    q.round = round;
    std::vector<data::Pair> anchors;
    // Plan in chunks of fresh tasks until there are enough planned pairs (capped: a model
    // that solves almost nothing ends the round with what it has).
    constexpr std::size_t kChunk = 1000;
    for (std::size_t chunk = 0; anchors.size() < anchors_wanted && chunk < 64; ++chunk) {
      const PlannedTasks t = plan_tasks(c.robot, res.return_map.model, res.margin.model, kChunk, c.aggregation_epsilon,
                                        (c.seed * 1000003ULL + static_cast<std::uint64_t>(round)) * 4099ULL + chunk,
                                        c.threads);
      q.aggregation_tasks += t.tasks;
      q.aggregation_solved += t.solved;
      q.aggregation_invalid += t.invalid;
      for (const auto& p : t.pairs) {
        if (anchors.size() == anchors_wanted) break;
        anchors.push_back(p);
      }
    }
    q.anchors = anchors.size();
    q.anchors_failed = data::add_anchored_samples(ds, anchors, c.bisections, robot, c.threads);
    aggregated_so_far += anchors.size() * per_anchor;
    data::label_margins(ds, robot.margin_weights, c.threads);
    log("aggregation round " + std::to_string(round) + ": " + std::to_string(anchors.size()) + " planned pairs from " +
        std::to_string(q.aggregation_solved) + " solved of " + std::to_string(q.aggregation_tasks) + " tasks, " +
        std::to_string(q.anchors_failed) + " of them fail in the simulator");
    retrain_margin();
    judge_round(q);
    res.rounds.push_back(q);
  }
  data::save_dataset(c.out_dir + "/data", ds, c.robot);
  if (c.compare_uniform_only) {
    data::Dataset du = data::sample_uniform(c.samples, c.seed, robot, c.threads);
    data::label_margins(du, robot.margin_weights, c.threads);
    log("training M on uniform-only data of the same size, for comparison");
    auto cfg = c.margin;
    cfg.threads = static_cast<int>(c.threads);
    res.margin_uniform_only = train_margin(du, cfg);
    res.has_uniform_only = true;
  }

  // 3. Judge the final models on fresh samples never used in training.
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
    p.provenance = provenance(c, ds, res.return_map, false);
    p.robot = robot::robot_data(c.robot);
    p.robot_name = c.robot.name;
    p.robot_source = "description '" + c.robot.name + "' version " + std::to_string(c.robot.version);
    codegen::ExportOptions m = p;
    m.struct_name = "FailureMarginModel";
    m.model_name = "failure_margin";
    m.description = "The learned failure margin M(y, xd, alpha, dL) of spec §6: a signed weighted distance "
                    "to the failure set, positive where the step is valid.";
    m.output_names = {"margin"};
    m.provenance = provenance(c, ds, res.margin, true);
    m.provenance.push_back({"chosen_epsilon", fmt(res.chosen.epsilon)});
    m.provenance.push_back({"precision_at_epsilon", fmt(res.chosen.precision)});
    m.provenance.push_back({"inclusion_at_epsilon", fmt(res.chosen.inclusion)});
    // The planner's default threshold (PlannerSettings::epsilon), calibrated on planned pairs.
    const bool calibrated = !res.rounds.empty() && !res.rounds.back().sweep.empty();
    m.constants.push_back({"planner_epsilon", calibrated ? res.rounds.back().calibrated_epsilon : c.heldout_epsilon});
    if (calibrated) {
      const RoundQuality& q = res.rounds.back();
      std::string sweep;
      for (const auto& e : q.sweep)
        sweep += (sweep.empty() ? "" : ", ") + short_num(e.epsilon) + ": " + std::to_string(e.invalid) + "/" +
                 std::to_string(e.tasks) + " (worst objective " + short_num(100 * e.worst_invalid_share) + " %)";
      m.provenance.push_back({"planner_epsilon_calibration",
                              "smallest eps with held-out N=" + std::to_string(kAggregationHorizon) +
                                  " plans invalid in <= " + short_num(100 * c.calibration_max_invalid) +
                                  " % of each objective's tasks" +
                                  (q.calibration_met ? "" : " (not met: the largest candidate)") +
                                  "; invalid/tasks per eps: " + sweep});
    }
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
