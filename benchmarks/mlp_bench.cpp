// bench_mlp: 4->64->64->3 (return map) and 4->64->64->1 (margin), forward only and
// forward + Jacobian, float and double, relu / tanh / softplus / silu; and for tanh the
// forward + Jacobian + Hessian of a weighted output sum (what the exact-Hessian SQP uses).
#include <benchmark/benchmark.h>

#include "fmp/mlp.hpp"
#include "fmp/models/failure_margin.hpp"
#include "fmp/models/return_map.hpp"

namespace {

template <typename S, fmp::Activation Act, typename Model>
auto make_net() {
  using D = fmp::ModelData<S, Model>;
  return fmp::MlpNetwork<S, Model::inputs, Model::outputs, Model::width, Model::depth, Act>(
      D::p(), D::io(), D::is(), D::oo(), D::os());
}

template <typename S, typename Model>
void BM_mlp_hessian(benchmark::State& state) {
  const fmp::Mlp<S, Model> net;
  using Net = fmp::Mlp<S, Model>;
  typename Net::Input x[Model::self_test_count];
  for (int i = 0; i < Model::self_test_count; ++i)
    for (int j = 0; j < Model::inputs; ++j) x[i](j) = static_cast<S>(Model::self_test_inputs[i][j]);
  typename Net::Output y, w = Net::Output::Constant(S(0.5));
  typename Net::Jacobian J;
  Eigen::Matrix<S, Model::inputs, Model::inputs> H;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(net.evaluate(x[i], y, J, w, H));
    benchmark::DoNotOptimize(H.data());
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
    i = (i + 1) % Model::self_test_count;
  }
}

template <typename S, fmp::Activation Act, typename Model, bool WithJacobian>
void BM_mlp(benchmark::State& state) {
  const auto net = make_net<S, Act, Model>();
  using Net = decltype(net);
  typename Net::Input x[Model::self_test_count];
  for (int i = 0; i < Model::self_test_count; ++i)
    for (int j = 0; j < Model::inputs; ++j) x[i](j) = static_cast<S>(Model::self_test_inputs[i][j]);
  typename Net::Output y;
  typename Net::Jacobian J;
  int i = 0;
  for (auto _ : state) {
    if constexpr (WithJacobian) {
      benchmark::DoNotOptimize(net.evaluate(x[i], y, J));
      benchmark::DoNotOptimize(J.data());
    } else {
      benchmark::DoNotOptimize(net.evaluate(x[i], y));
    }
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
    i = (i + 1) % Model::self_test_count;
  }
}

using R = fmp::models::ReturnMapModel;
using M = fmp::models::FailureMarginModel;
using fmp::Activation;

#define FMP_BENCH_ACT(S, ACT)                                                     \
  BENCHMARK_TEMPLATE(BM_mlp, S, Activation::ACT, R, false)->Name("return_map/" #S "/" #ACT "/forward");  \
  BENCHMARK_TEMPLATE(BM_mlp, S, Activation::ACT, R, true)->Name("return_map/" #S "/" #ACT "/jacobian");  \
  BENCHMARK_TEMPLATE(BM_mlp, S, Activation::ACT, M, false)->Name("margin/" #S "/" #ACT "/forward");      \
  BENCHMARK_TEMPLATE(BM_mlp, S, Activation::ACT, M, true)->Name("margin/" #S "/" #ACT "/jacobian");

BENCHMARK_TEMPLATE(BM_mlp_hessian, double, R)->Name("return_map/double/tanh/hessian");
BENCHMARK_TEMPLATE(BM_mlp_hessian, double, M)->Name("margin/double/tanh/hessian");
BENCHMARK_TEMPLATE(BM_mlp_hessian, float, R)->Name("return_map/float/tanh/hessian");
BENCHMARK_TEMPLATE(BM_mlp_hessian, float, M)->Name("margin/float/tanh/hessian");
FMP_BENCH_ACT(double, relu)
FMP_BENCH_ACT(double, tanh)
FMP_BENCH_ACT(double, softplus)
FMP_BENCH_ACT(double, silu)
FMP_BENCH_ACT(float, relu)
FMP_BENCH_ACT(float, tanh)
FMP_BENCH_ACT(float, softplus)
FMP_BENCH_ACT(float, silu)

}  // namespace

BENCHMARK_MAIN();
