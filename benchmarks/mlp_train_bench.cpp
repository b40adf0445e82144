// bench_mlp_train: trainer throughput (training samples per second, forward + backward +
// Adam) for 4->64->64->1 and 4->64->64->3 tanh nets, batch 512, 1 and 2 threads.
#include <benchmark/benchmark.h>

#include "export/presets.hpp"
#include "train/train.hpp"

namespace {

void BM_train_epoch(benchmark::State& state) {
  const bool margin = state.range(0) == 1;
  Eigen::MatrixXd X, Y;
  fmp::codegen::synthetic_data(200000, 1, margin, X, Y);
  fmp::train::TrainConfig cfg;
  cfg.max_epochs = 1;
  cfg.batch = static_cast<int>(state.range(2));
  cfg.threads = static_cast<int>(state.range(1));
  cfg.progress = false;
  cfg.val_fraction = 0.01;
  cfg.test_fraction = 0.0;
  double sps = 0;
  for (auto _ : state) {
    const auto r = fmp::train::train(X, Y, cfg);
    sps = r.samples_per_second;
    benchmark::DoNotOptimize(r.model.weights[0].data());
  }
  state.counters["train_samples_per_s"] = sps;
}
BENCHMARK(BM_train_epoch)
    ->ArgNames({"margin", "threads", "batch"})
    ->Args({1, 1, 512})
    ->Args({1, 2, 512})
    ->Args({1, 2, 1024})
    ->Args({0, 2, 512})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
