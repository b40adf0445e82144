// build_models: the learned-models pipeline of issue 3 on the command line.
//   build_models [--config tiny|default|full] [--out DIR] [--export-to DIR] [--seed S]
//                [--samples N] [--activation relu|tanh|softplus|silu] [--threads N]
//                [--no-compare] [--quiet]
#include <iostream>

#include "cli/args.hpp"
#include "models/pipeline.hpp"

int main(int argc, char** argv) {
  try {
    fmp::host::Args args(argc, argv, 1,
                         {"config", "out", "export-to", "seed", "samples", "activation", "threads", "time-limit"},
                         {"no-compare", "quiet", "help"});
    if (args.has("help")) {
      std::cout << "usage: build_models [--config tiny|default|full] [--out DIR] [--export-to DIR]\n"
                   "       [--seed S] [--samples N] [--activation A] [--threads N] [--time-limit S]\n"
                   "       [--no-compare] [--quiet]\n";
      return 0;
    }
    auto c = fmp::models::preset(args.str("config", "default"));
    c.out_dir = args.str("out", "out/models");
    c.export_dir = args.str("export-to");
    c.seed = static_cast<std::uint64_t>(args.integer("seed", static_cast<long>(c.seed), 0, 1L << 40));
    c.return_map.seed = c.seed;
    c.margin.seed = c.seed + 1;
    c.samples = static_cast<std::size_t>(args.integer("samples", static_cast<long>(c.samples), 1000, 100000000));
    c.threads = static_cast<unsigned>(args.integer("threads", 0, 0, 256));
    if (args.has("time-limit")) c.return_map.time_limit_s = c.margin.time_limit_s = args.number("time-limit", 0);
    if (args.has("activation"))
      c.return_map.activation = c.margin.activation = fmp::train::parse_activation(args.str("activation"));
    if (args.has("no-compare")) c.compare_uniform_only = false;
    if (args.has("quiet")) c.return_map.progress = c.margin.progress = false;
    c.regenerate_command = "build/host/bin/build_models --config " + c.name + " --seed " + std::to_string(c.seed) +
                           (args.has("activation") ? " --activation " + args.str("activation") : "") +
                           " --export-to firmware/models";
    const auto r = fmp::models::run_pipeline(c);
    fmp::models::write_report(c, r);
    std::cerr << "build_models: report in " << c.out_dir << "/report.md (" << r.seconds << " s)\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "build_models: " << e.what() << '\n';
    return 1;
  }
}
