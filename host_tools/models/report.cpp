// The model report: markdown + JSON + PNG figures (gnuplot).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/csv.hpp"
#include "models/pipeline.hpp"

namespace fmp::models {

namespace {
std::string pct(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f %%", 100.0 * v);
  return b;
}
std::string num(double v, int digits = 4) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// Grid of the paper's slices (for its robot y = 1.05, dL = 0.05): alpha across the action
// box, xd up the state box, at the same relative height and extension for any robot.
constexpr int kNa = 121, kNx = 101;
struct Slice {
  double y, dL;
  Range alpha, xd;
  explicit Slice(const robot::Model& m)
      : y(m.y.lo + 0.625 * (m.y.hi - m.y.lo)), dL(m.dL.mid()), alpha(m.alpha), xd(m.xd) {}
  double grid_alpha(int i) const { return alpha.lo + (alpha.hi - alpha.lo) * i / (kNa - 1); }
  double grid_xd(int j) const { return xd.lo + (xd.hi - xd.lo) * j / (kNx - 1); }
};

// Zero crossings of a grid field along grid edges (linear interpolation): the bold contour.
void zero_contour(const Slice& sl, const std::vector<double>& f, std::ostream& out) {
  auto at = [&](int i, int j) { return f[static_cast<std::size_t>(j * kNa + i)]; };
  for (int j = 0; j < kNx; ++j)
    for (int i = 0; i < kNa; ++i) {
      const double a = at(i, j);
      if (i + 1 < kNa) {
        const double b = at(i + 1, j);
        if ((a >= 0) != (b >= 0) && std::isfinite(a) && std::isfinite(b)) {
          const double t = a / (a - b);
          out << sl.grid_alpha(i) + t * (sl.grid_alpha(i + 1) - sl.grid_alpha(i)) << ' ' << sl.grid_xd(j) << '\n';
        }
      }
      if (j + 1 < kNx) {
        const double b = at(i, j + 1);
        if ((a >= 0) != (b >= 0) && std::isfinite(a) && std::isfinite(b)) {
          const double t = a / (a - b);
          out << sl.grid_alpha(i) << ' ' << sl.grid_xd(j) + t * (sl.grid_xd(j + 1) - sl.grid_xd(j)) << '\n';
        }
      }
    }
}

int gnuplot(const std::string& script_path) {
  const std::string cmd = "gnuplot '" + script_path + "' 2>&1";
  return std::system(cmd.c_str());
}
}  // namespace

void write_report(const PipelineConfig& c, const PipelineResult& r) {
  const std::string dir = c.out_dir;
  // ---- slices
  const robot::Model robot = robot::nondimensional(c.robot);
  const sim::Params& params = robot.params;
  const Slice sl(robot);
  std::vector<data::Pair> valid, invalid;
  for (std::size_t i = 0; i < r.training_data.size(); ++i)
    (r.training_data.valid(i) ? valid : invalid).push_back(r.training_data.inputs[i]);
  const data::ClassDistance to_valid(valid, robot.margin_weights), to_invalid(invalid, robot.margin_weights);
  Eigen::MatrixXd G(kNa * kNx, 4);
  for (int j = 0; j < kNx; ++j)
    for (int i = 0; i < kNa; ++i) G.row(j * kNa + i) << sl.y, sl.grid_xd(j), sl.grid_alpha(i), sl.dL;
  const Eigen::MatrixXd Pm = r.return_map.model.predict(G), Mm = r.margin.model.predict(G);
  std::vector<double> truth_margin(G.rows()), learned_margin(G.rows());
  {
    std::ofstream grid(dir + "/slice.dat");
    grid << "# alpha xd true_margin learned_margin true_dx true_y1 true_xd1 learned_dx learned_y1 learned_xd1\n";
    for (int j = 0; j < kNx; ++j) {
      for (int i = 0; i < kNa; ++i) {
        const Eigen::Index k = j * kNa + i;
        const data::Pair x{sl.y, sl.grid_xd(j), sl.grid_alpha(i), sl.dL};
        const auto s = sim::step(params, x[0], x[1], x[2], x[3]);
        const bool ok = s.status == sim::StepStatus::valid;
        const double tm = ok ? to_invalid.distance(x) : -to_valid.distance(x);
        truth_margin[static_cast<std::size_t>(k)] = tm;
        learned_margin[static_cast<std::size_t>(k)] = Mm(k, 0);
        grid << x[2] << ' ' << x[1] << ' ' << tm << ' ' << Mm(k, 0);
        for (double v : {s.dx, s.y1, s.xd1}) grid << ' ' << (ok ? v : NAN);
        for (int o = 0; o < 3; ++o) grid << ' ' << (ok ? Pm(k, o) : NAN);
        grid << '\n';
      }
      grid << '\n';
    }
  }
  {
    std::ofstream zt(dir + "/zero_true.dat"), zl(dir + "/zero_learned.dat");
    zero_contour(sl, truth_margin, zt);
    zero_contour(sl, learned_margin, zl);
  }
  {
    std::ofstream q(dir + "/margin_quality.dat");
    q << "# epsilon precision inclusion precision_uniform_only inclusion_uniform_only\n";
    for (std::size_t i = 0; i < r.quality.size(); ++i) {
      q << r.quality[i].epsilon << ' ' << r.quality[i].precision << ' ' << r.quality[i].inclusion;
      if (r.has_uniform_only)
        q << ' ' << r.quality_uniform_only[i].precision << ' ' << r.quality_uniform_only[i].inclusion;
      q << '\n';
    }
  }
  {
    std::ofstream g(dir + "/figures.gp");
    g << "set terminal pngcairo size 1400,560 font ',10'\n"
      << "cd '" << dir << "'\n"
      << "set output 'slice_margin.png'\n"
      << "set multiplot layout 1,2 title 'Failure margin at y = " << num(sl.y, 3) << ", dL = " << num(sl.dL, 3) << " (bold: zero contour)'\n"
      << "set xlabel 'alpha [rad]'; set ylabel 'xd'; set xrange [-0.6:0.6]; set yrange [-1:1]\n"
      << "set palette defined (-1 '#b2182b', 0 'white', 1 '#2166ac'); set cbrange [-0.3:0.3]\n"
      << "set title 'ground truth (simulator + k-d trees)'\n"
      << "plot 'slice.dat' using 1:2:3 with image notitle, 'zero_true.dat' with points pt 7 ps 0.35 lc rgb 'black' notitle\n"
      << "set title 'learned M'\n"
      << "plot 'slice.dat' using 1:2:4 with image notitle, 'zero_learned.dat' with points pt 7 ps 0.35 lc rgb 'black' notitle, "
         "'zero_true.dat' with points pt 7 ps 0.15 lc rgb '#999999' notitle\n"
      << "unset multiplot\n"
      << "set terminal pngcairo size 1500,900 font ',10'\n"
      << "set output 'slice_return_map.png'\n"
      << "set multiplot layout 2,3 title 'Return map at y = " << num(sl.y, 3) << ", dL = " << num(sl.dL, 3) << ": simulator (top) and learned P (bottom)'\n"
      << "set palette rgb 33,13,10; set autoscale cb\n"
      << "set title 'dx'; plot 'slice.dat' using 1:2:5 with image notitle\n"
      << "set title \"y'\"; plot 'slice.dat' using 1:2:6 with image notitle\n"
      << "set title \"xd'\"; plot 'slice.dat' using 1:2:7 with image notitle\n"
      << "set title 'dx (learned)'; plot 'slice.dat' using 1:2:($5==$5?$8:1/0) with image notitle\n"
      << "set title \"y' (learned)\"; plot 'slice.dat' using 1:2:($6==$6?$9:1/0) with image notitle\n"
      << "set title \"xd' (learned)\"; plot 'slice.dat' using 1:2:($7==$7?$10:1/0) with image notitle\n"
      << "unset multiplot\n"
      << "set terminal pngcairo size 900,600 font ',11'\n"
      << "set output 'margin_quality.png'\n"
      << "unset title; set xrange [*:*]; set yrange [0:1.02]; set grid; set key bottom left\n"
      << "set xlabel 'threshold epsilon'; set ylabel 'share'\n"
      << "set title 'Margin quality on fresh samples (paper: 97 % precision, 59 % inclusion at 0.05)'\n"
      << "plot 'margin_quality.dat' using 1:2 with lines lw 2 lc rgb '#2166ac' title 'precision (with boundary samples)', "
         "'' using 1:3 with lines lw 2 lc rgb '#b2182b' title 'inclusion (with boundary samples)'";
    if (r.has_uniform_only)
      g << ", '' using 1:4 with lines dt 2 lc rgb '#2166ac' title 'precision (uniform only)', "
           "'' using 1:5 with lines dt 2 lc rgb '#b2182b' title 'inclusion (uniform only)'";
    g << ", '-' with points pt 7 ps 1.5 lc rgb 'black' title 'paper at 0.05'\n0.05 0.97\n0.05 0.59\ne\n";
  }
  gnuplot(dir + "/figures.gp");

  // ---- JSON
  nlohmann::ordered_json j;
  j["configuration"] = c.name;
  j["robot"] = {{"name", c.robot.name}, {"hash", "fnv1a64:" + robot::hash_hex(c.robot.hash)}};
  j["seed"] = c.seed;
  j["samples"] = r.training_data.size();
  j["uniform_samples"] = r.training_data.uniform_count;
  j["boundary_samples"] = r.training_data.adaptive_count - r.training_data.planned_count;
  j["planner_driven_samples"] = r.training_data.planned_count;
  j["data_hash"] = r.training_data.hash();
  j["seconds"] = r.seconds;
  auto split = [](const train::SplitMetrics& m) {
    nlohmann::ordered_json s;
    s["samples"] = m.samples;
    s["rms"] = std::vector<double>(m.rms.data(), m.rms.data() + m.rms.size());
    s["weighted_rms_total"] = m.weighted_rms_total;
    return s;
  };
  j["return_map"] = {{"activation", to_string(r.return_map.model.activation)},
                     {"epochs", r.return_map.epochs},
                     {"stop", train::to_string(r.return_map.stop)},
                     {"fresh_test", split(r.return_map_test)},
                     {"weighted_error_p50_p90_p99", r.return_map_abs_error_percentiles}};
  auto curve = [](const std::vector<MarginQuality>& q) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const auto& e : q) a.push_back({{"epsilon", e.epsilon}, {"precision", e.precision}, {"inclusion", e.inclusion}});
    return a;
  };
  j["margin"] = {{"activation", to_string(r.margin.model.activation)},
                 {"epochs", r.margin.epochs},
                 {"stop", train::to_string(r.margin.stop)},
                 {"chosen", {{"epsilon", r.chosen.epsilon}, {"precision", r.chosen.precision}, {"inclusion", r.chosen.inclusion}}},
                 {"curve", curve(r.quality)}};
  if (r.has_uniform_only)
    j["margin_uniform_only"] = {
        {"chosen", {{"epsilon", r.chosen_uniform_only.epsilon}, {"precision", r.chosen_uniform_only.precision},
                    {"inclusion", r.chosen_uniform_only.inclusion}}},
        {"curve", curve(r.quality_uniform_only)}};
  if (!r.rounds.empty()) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const auto& q : r.rounds)
      a.push_back({{"round", q.round},
                   {"samples", q.samples},
                   {"planner_driven_samples", q.planned_samples},
                   {"precision_at_plan_epsilon", q.at_plan_epsilon.precision},
                   {"inclusion_at_plan_epsilon", q.at_plan_epsilon.inclusion},
                   {"chosen_epsilon", q.chosen.epsilon},
                   {"heldout_tasks", q.heldout_tasks},
                   {"heldout_solved", q.heldout_solved},
                   {"heldout_invalid", q.heldout_invalid},
                   {"aggregation_tasks", q.aggregation_tasks},
                   {"aggregation_solved", q.aggregation_solved},
                   {"aggregation_invalid", q.aggregation_invalid},
                   {"anchors", q.anchors},
                   {"anchors_failed", q.anchors_failed}});
    j["aggregation"] = {{"rounds", c.aggregation_rounds},
                        {"fraction", c.aggregation_fraction},
                        {"epsilon", c.aggregation_epsilon},
                        {"per_round", a}};
  }
  if (!r.rounds.empty() && !r.rounds.back().sweep.empty()) {
    const RoundQuality& q = r.rounds.back();
    nlohmann::ordered_json sweep = nlohmann::ordered_json::array();
    for (const auto& e : q.sweep)
      sweep.push_back({{"epsilon", e.epsilon},
                       {"tasks", e.tasks},
                       {"solved", e.solved},
                       {"invalid", e.invalid},
                       {"worst_invalid_share", e.worst_invalid_share}});
    j["calibration"] = {{"planner_epsilon", q.calibrated_epsilon},
                        {"met", q.calibration_met},
                        {"max_invalid", c.calibration_max_invalid},
                        {"sweep", sweep}};
  }
  std::ofstream(dir + "/report.json") << j.dump(2) << '\n';

  // ---- markdown
  auto at = [](const std::vector<MarginQuality>& q, double eps) {
    for (const auto& e : q)
      if (std::fabs(e.epsilon - eps) < 1e-9) return e;
    return q.front();
  };
  std::ostringstream md;
  const auto counts = r.training_data.counts();
  md << "# Learned models report (configuration `" << c.name << "`)\n\n"
     << "Robot: " << robot::identify(c.robot) << ", from " << c.robot.source << ".\n\n"
     << "Data: " << r.training_data.size() << " simulated samples (" << r.training_data.uniform_count
     << " uniform, " << r.training_data.adaptive_count - r.training_data.planned_count
     << " placed on the boundary by bisection"
     << (r.training_data.planned_count > 0
             ? ", " + std::to_string(r.training_data.planned_count) + " placed by planner-driven aggregation"
             : std::string())
     << "), seed " << c.seed
     << ", data hash `" << r.training_data.hash() << "`. Valid: " << counts[0] << ". Pipeline time "
     << num(r.seconds, 3) << " s.\n\n"
     << "## Return map P (" << to_string(r.return_map.model.activation) << ", " << r.return_map.model.width << "x"
     << r.return_map.model.depth << ")\n\n"
     << "On " << r.return_map_test.samples << " fresh valid samples:\n\n"
     << "| output | RMS error |\n|---|---|\n"
     << "| dx | " << num(r.return_map_test.rms(0)) << " |\n| y' | " << num(r.return_map_test.rms(1)) << " |\n| xd' | "
     << num(r.return_map_test.rms(2)) << " |\n\n"
     << "Weighted RMS (diag(0.25, 6.25, 0.25)): " << num(r.return_map_test.weighted_rms_total)
     << "; weighted error per sample, median " << num(r.return_map_abs_error_percentiles[0]) << ", 90th percentile "
     << num(r.return_map_abs_error_percentiles[1]) << ", 99th " << num(r.return_map_abs_error_percentiles[2])
     << ". Training stopped after " << r.return_map.epochs << " epochs (" << train::to_string(r.return_map.stop)
     << ").\n\n![return map slice](slice_return_map.png)\n\n"
     << "## Failure margin M (" << to_string(r.margin.model.activation) << ")\n\n"
     << "Precision = share of pairs with M >= eps that are truly valid; inclusion = share of truly valid pairs "
        "with M >= eps; measured on "
     << c.test_samples << " fresh uniform samples.\n\n"
     << "| eps | precision | inclusion |" << (r.has_uniform_only ? " precision (uniform only) | inclusion (uniform only) |" : "")
     << "\n|---|---|---|" << (r.has_uniform_only ? "---|---|" : "") << "\n";
  for (double e : {0.0, 0.025, 0.05, 0.075, 0.1, 0.15}) {
    const auto q = at(r.quality, e);
    md << "| " << num(e) << " | " << pct(q.precision) << " | " << pct(q.inclusion) << " |";
    if (r.has_uniform_only) {
      const auto u = at(r.quality_uniform_only, e);
      md << " " << pct(u.precision) << " | " << pct(u.inclusion) << " |";
    }
    md << "\n";
  }
  md << "\nChosen threshold (smallest eps with precision >= 99 %): **eps = " << num(r.chosen.epsilon) << "**, precision "
     << pct(r.chosen.precision) << ", inclusion " << pct(r.chosen.inclusion) << " (paper: 97 % / 59 % at 0.05; target "
     << ">= 99 % / >= 75 %).";
  if (r.has_uniform_only)
    md << " Uniform-only data of the same size: eps = " << num(r.chosen_uniform_only.epsilon) << ", precision "
       << pct(r.chosen_uniform_only.precision) << ", inclusion " << pct(r.chosen_uniform_only.inclusion) << ".";
  md << "\n\n![margin quality](margin_quality.png)\n\n![margin slice](slice_margin.png)\n\n";
  if (!r.rounds.empty()) {
    md << "## Planner-driven aggregation\n\n"
       << c.aggregation_rounds << " rounds at eps " << num(c.aggregation_epsilon)
       << ": each plans seeded tasks (N = 4) with the models of the round before and adds every planned pair "
          "and its bisection towards the other class. Each round's models are judged on the fresh uniform "
          "samples (at the planner's default eps) and on "
       << r.rounds.front().heldout_tasks
       << " held-out tasks planned with the planner's defaults (invalid: a planned pair fails in the "
          "simulator).\n\n"
       << "| round | samples | planner-driven | precision | inclusion | held-out solved | held-out invalid | "
          "aggregation plans invalid |\n|---|---|---|---|---|---|---|---|\n";
    for (const auto& q : r.rounds) {
      md << "| " << q.round << " | " << q.samples << " | " << q.planned_samples << " | "
         << pct(q.at_plan_epsilon.precision) << " | " << pct(q.at_plan_epsilon.inclusion) << " | " << q.heldout_solved
         << " | " << q.heldout_invalid << " | ";
      if (q.aggregation_solved > 0) md << q.aggregation_invalid << " of " << q.aggregation_solved;
      else md << "-";
      md << " |\n";
    }
    md << "\n";
  }
  if (!r.rounds.empty() && !r.rounds.back().sweep.empty()) {
    const RoundQuality& q = r.rounds.back();
    md << "## The planner's margin threshold, calibrated on held-out plans\n\n"
       << "The final models plan the " << q.heldout_tasks
       << " held-out tasks at each candidate eps; the smallest eps whose invalid plans stay within "
       << pct(c.calibration_max_invalid) << " of each objective's tasks becomes `planner_epsilon`: **"
       << num(q.calibrated_epsilon) << "**" << (q.calibration_met ? "" : " (no candidate met the target)")
       << ".\n\n| eps | solved | invalid | worst objective's invalid share |\n|---|---|---|---|\n";
    for (const auto& e : q.sweep)
      md << "| " << num(e.epsilon) << " | " << e.solved << " | " << e.invalid << " | " << pct(e.worst_invalid_share)
         << " |\n";
    md << "\n";
  }
  md << "Headers: `" << r.return_map_header << "`, `" << r.margin_header << "`.\n";
  std::ofstream(dir + "/report.md") << md.str();
}

}  // namespace fmp::models
