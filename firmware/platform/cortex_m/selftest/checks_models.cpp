// The generated models (firmware/models) on the target: each model's own self-test vectors,
// computed on the host in double by the exporter, evaluated here in float and double.
#include "checks.hpp"

#ifdef FMP_SELFTEST_HAVE_MODELS
#include <cmath>

#include "fmp/mlp.hpp"
#include "fmp/models/failure_margin.hpp"
#include "fmp/models/return_map.hpp"

namespace fmp::selftest {
namespace {

template <typename T, typename Model>
void check_model(Checker& c) {
  const Mlp<T, Model> net;
  // double: rounding of 64-wide sums and tanh (and host/target FMA differences);
  // float: float evaluation against the double reference.
  const double rel = sizeof(T) == 8 ? 1e-9 : 2e-4;
  for (int k = 0; k < Model::self_test_count; ++k) {
    typename Mlp<T, Model>::Input x;
    for (int j = 0; j < Model::inputs; ++j) x(j) = static_cast<T>(Model::self_test_inputs[k][j]);
    typename Mlp<T, Model>::Output y;
    c.status(net.evaluate(x, y), Status::solved, Model::name);
    for (int i = 0; i < Model::outputs; ++i) {
      const double want = Model::self_test_outputs[k][i];
      c.near(static_cast<double>(y(i)), want, rel * (1.0 + std::fabs(want)), Model::output_names[i]);
    }
  }
}

}  // namespace

void check_return_map_float(Checker& c) { check_model<float, models::ReturnMapModel>(c); }
void check_return_map_double(Checker& c) { check_model<double, models::ReturnMapModel>(c); }
void check_failure_margin_float(Checker& c) { check_model<float, models::FailureMarginModel>(c); }
void check_failure_margin_double(Checker& c) { check_model<double, models::FailureMarginModel>(c); }

}  // namespace fmp::selftest
#endif
