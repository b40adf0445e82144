// build_models: the learned-models pipeline of issue 3 on the command line.
//   build_models [--robot FILE] [--config tiny|default|full] [--out DIR] [--export-to DIR] [--seed S]
//                [--samples N] [--activation relu|tanh|softplus|silu] [--threads N]
//                [--boundary-fraction F] [--aggregation-rounds R] [--aggregation-fraction F]
//                [--aggregation-epsilon E]
//                [--no-compare] [--quiet]
#include <filesystem>
#include <iostream>
#include <system_error>

#include "cli/args.hpp"
#include "cli/tool.hpp"
#include "cli/robot_option.hpp"
#include "models/pipeline.hpp"

namespace {

const char* kUsage =
    "usage: build_models [--robot FILE] [--config tiny|default|full] [--out DIR] [--export-to DIR]\n"
    "       [--seed S] [--samples N] [--activation relu|tanh|softplus|silu] [--threads N]\n"
    "       [--time-limit S (0: none)] [--boundary-fraction F] [--aggregation-rounds R]\n"
    "       [--aggregation-fraction F] [--aggregation-epsilon E] [--no-compare] [--quiet]\n"
    "Samples, labels and trains the return map P and the failure margin M of the robot described\n"
    "by FILE (default: the paper's, robots/aslip-paper.json), writes DIR/report.md and, with\n"
    "--export-to, the generated model headers.\n";

// What the user names (a preset, an activation) is a usage error when unknown.
template <class F>
auto as_usage(F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw fmp::host::UsageError(e.what());
  }
}

// Output directories are checked before hours of work, not after.
void require_writable_dir(const std::string& dir, const char* option) {
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw fmp::host::JobError(std::string(option) + " " + dir + ": " + ec.message());
}

}  // namespace

int main(int argc, char** argv) {
  return fmp::host::run_tool("build_models", kUsage, argc, argv, [&] {
    fmp::host::Args args(argc, argv, 1,
                         {"robot", "config", "out", "export-to", "seed", "samples", "activation", "threads", "time-limit",
                          "boundary-fraction", "aggregation-rounds", "aggregation-fraction", "aggregation-epsilon"},
                         {"no-compare", "quiet"});
    auto c = as_usage([&] { return fmp::models::preset(args.str("config", "default")); });
    if (args.has("robot")) c.robot = fmp::host::load_robot(args.str("robot"));
    c.out_dir = args.str("out", "out/models");
    c.export_dir = args.str("export-to");
    c.seed = static_cast<std::uint64_t>(args.integer("seed", static_cast<long>(c.seed), 0, 1L << 40));
    c.return_map.seed = c.seed;
    c.margin.seed = c.seed + 1;
    c.samples = static_cast<std::size_t>(args.integer("samples", static_cast<long>(c.samples), 1000, 100000000));
    c.threads = static_cast<unsigned>(args.integer("threads", 0, 0, 256));
    if (args.has("time-limit")) {
      const double t = args.number("time-limit", 0);
      if (!(t >= 0)) throw fmp::host::UsageError("--time-limit must be >= 0 (0: no limit)");
      c.return_map.time_limit_s = c.margin.time_limit_s = t;
    }
    if (args.has("boundary-fraction")) {
      c.boundary_fraction = args.number("boundary-fraction", 0);
      if (!(c.boundary_fraction >= 0 && c.boundary_fraction < 1))
        throw fmp::host::UsageError("--boundary-fraction must be in [0, 1)");
    }
    c.aggregation_rounds = static_cast<int>(args.integer("aggregation-rounds", c.aggregation_rounds, 0, 20));
    if (args.has("aggregation-fraction")) {
      c.aggregation_fraction = args.number("aggregation-fraction", 0);
      if (!(c.aggregation_fraction >= 0 && c.aggregation_fraction < 1))
        throw fmp::host::UsageError("--aggregation-fraction must be in [0, 1)");
    }
    if (!(c.boundary_fraction + c.aggregation_fraction < 1))
      throw fmp::host::UsageError("--boundary-fraction plus --aggregation-fraction must be below 1 (the rest is uniform data)");
    if (args.has("aggregation-epsilon")) {
      c.aggregation_epsilon = args.number("aggregation-epsilon", 0);
      if (!(c.aggregation_epsilon >= -1 && c.aggregation_epsilon <= 1))
        throw fmp::host::UsageError("--aggregation-epsilon must be in [-1, 1]");
    }
    if (c.aggregation_rounds > 0 && c.aggregation_fraction <= 0)
      throw fmp::host::UsageError("--aggregation-rounds needs --aggregation-fraction > 0 (the configuration has none)");
    if (args.has("activation"))
      c.return_map.activation = c.margin.activation =
          as_usage([&] { return fmp::train::parse_activation(args.str("activation")); });
    if (args.has("no-compare")) c.compare_uniform_only = false;
    if (args.has("quiet")) c.return_map.progress = c.margin.progress = false;
    require_writable_dir(c.out_dir, "--out");
    require_writable_dir(c.export_dir, "--export-to");
    c.regenerate_command = "build/host/bin/build_models" +
                           (args.has("robot") ? " --robot " + args.str("robot") : std::string()) + " --config " + c.name + " --seed " + std::to_string(c.seed) +
                           (args.has("activation") ? " --activation " + args.str("activation") : "") +
                           (args.has("boundary-fraction") ? " --boundary-fraction " + args.str("boundary-fraction") : "") +
                           (args.has("aggregation-rounds") ? " --aggregation-rounds " + args.str("aggregation-rounds") : "") +
                           (args.has("aggregation-fraction") ? " --aggregation-fraction " + args.str("aggregation-fraction") : "") +
                           (args.has("aggregation-epsilon") ? " --aggregation-epsilon " + args.str("aggregation-epsilon") : "") +
                           " --export-to firmware/models";
    const auto r = fmp::models::run_pipeline(c);
    fmp::models::write_report(c, r);
    std::cerr << "build_models: report in " << c.out_dir << "/report.md (" << r.seconds << " s)\n";
    return fmp::host::kExitOk;
  });
}
