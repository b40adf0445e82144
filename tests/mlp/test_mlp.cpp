// Firmware MLP: generated self-test vectors, an independent scalar reference, central finite
// differences for the Jacobian, ReLU at the kink, saturation, status codes. float and double.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "fmp/mlp.hpp"
#include "fmp/models/failure_margin.hpp"
#include "fmp/models/return_map.hpp"
#include "fmp_test_models/tiny_relu.hpp"
#include "fmp_test_models/tiny_tanh.hpp"

namespace {

template <typename S>
constexpr double tol() {
  return std::is_same<S, double>::value ? 1e-9 : 1e-4;
}

// Relative error with a floor of 1 on the reference magnitude.
double rel_err(double a, double ref) { return std::abs(a - ref) / std::max(1.0, std::abs(ref)); }

double ref_act(fmp::Activation act, double z) {
  switch (act) {
    case fmp::Activation::relu: return z > 0 ? z : 0.0;
    case fmp::Activation::tanh: return std::tanh(z);
    case fmp::Activation::softplus: return std::log(1.0 + std::exp(z));
    case fmp::Activation::silu: return z / (1.0 + std::exp(-z));
  }
  return 0;
}

// Independent, naive evaluation straight from the documented layout (long double sums).
template <typename Model>
void reference(fmp::Activation act, const double* x, double* y) {
  double h[64 > Model::width ? 64 : Model::width];
  double t[sizeof(h) / sizeof(double)];
  const double* p = Model::params;
  int n_in = Model::inputs;
  for (int j = 0; j < n_in; ++j) h[j] = (x[j] - Model::in_offset[j]) / Model::in_scale[j];
  for (int l = 0; l <= Model::depth; ++l) {
    const int n_out = l == Model::depth ? Model::outputs : Model::width;
    const double* W = p;
    const double* b = p + n_out * n_in;
    for (int r = 0; r < n_out; ++r) {
      long double s = b[r];
      for (int c = 0; c < n_in; ++c) s += static_cast<long double>(W[r * n_in + c]) * h[c];
      t[r] = l == Model::depth ? static_cast<double>(s) : ref_act(act, static_cast<double>(s));
    }
    p = b + n_out;
    std::copy(t, t + n_out, h);
    n_in = n_out;
  }
  for (int k = 0; k < Model::outputs; ++k) y[k] = h[k] * Model::out_scale[k] + Model::out_offset[k];
}

template <typename S, typename Model>
void check_self_tests() {
  const fmp::Mlp<S, Model> net;
  using Net = fmp::Mlp<S, Model>;
  for (int i = 0; i < Model::self_test_count; ++i) {
    typename Net::Input x;
    for (int j = 0; j < Model::inputs; ++j) x(j) = static_cast<S>(Model::self_test_inputs[i][j]);
    typename Net::Output y, y2;
    typename Net::Jacobian J;
    REQUIRE(net.evaluate(x, y) == fmp::Status::solved);
    REQUIRE(net.evaluate(x, y2, J) == fmp::Status::solved);
    double jmax = 0;
    for (int k = 0; k < Model::outputs * Model::inputs; ++k)
      jmax = std::max(jmax, std::abs(Model::self_test_jacobians[i][k]));
    for (int k = 0; k < Model::outputs; ++k) {
      INFO(Model::name << " vector " << i << " output " << k);
      CHECK(rel_err(static_cast<double>(y(k)), Model::self_test_outputs[i][k]) <= tol<S>());
      CHECK(y2(k) == y(k));  // both overloads do the same forward pass
      for (int j = 0; j < Model::inputs; ++j) {
        const double ref = Model::self_test_jacobians[i][k * Model::inputs + j];
        CHECK(std::abs(static_cast<double>(J(k, j)) - ref) / std::max(1.0, jmax) <= 10 * tol<S>());
      }
    }
  }
}

// Central differences of fd_net against jac_net's evaluate(x, y, J) (usually the same net;
// a float Jacobian can also be checked against differences of the double net, which stay
// accurate for any curvature). For a piecewise linear net (ReLU) a kink may fall inside
// [x-h, x+h]; then one of the one-sided quotients still lies on x's own linear piece and is
// exact, so the best of the three is compared.
template <typename Model, typename JacNet, typename FdNet>
void check_fd(const JacNet& jac_net, const FdNet& fd_net, double rel_step, double tolerance) {
  using S = typename JacNet::Input::Scalar;
  using F = typename FdNet::Input::Scalar;
  constexpr bool piecewise_linear = JacNet::activation == fmp::Activation::relu;
  for (int i = 0; i < Model::self_test_count; ++i) {
    typename JacNet::Input x;
    typename FdNet::Input xf;
    for (int j = 0; j < Model::inputs; ++j) {
      x(j) = static_cast<S>(Model::self_test_inputs[i][j]);
      xf(j) = static_cast<F>(x(j));
    }
    typename JacNet::Output y;
    typename JacNet::Jacobian J;
    REQUIRE(jac_net.evaluate(x, y, J) == fmp::Status::solved);
    typename FdNet::Output yf, yp, ym;
    REQUIRE(fd_net.evaluate(xf, yf) == fmp::Status::solved);
    const double jmax = std::max(1.0, static_cast<double>(J.cwiseAbs().maxCoeff()));
    for (int j = 0; j < Model::inputs; ++j) {
      const F h = static_cast<F>(rel_step * Model::in_scale[j]);
      typename FdNet::Input xp = xf, xm = xf;
      xp(j) += h;
      xm(j) -= h;
      REQUIRE(fd_net.evaluate(xp, yp) == fmp::Status::solved);
      REQUIRE(fd_net.evaluate(xm, ym) == fmp::Status::solved);
      for (int k = 0; k < Model::outputs; ++k) {
        const double fd = static_cast<double>((yp(k) - ym(k)) / (xp(j) - xm(j)));
        const double Jkj = static_cast<double>(J(k, j));
        double err = std::abs(fd - Jkj);
        if (piecewise_linear) {
          const double fwd = static_cast<double>((yp(k) - yf(k)) / (xp(j) - xf(j)));
          const double bwd = static_cast<double>((yf(k) - ym(k)) / (xf(j) - xm(j)));
          err = std::min({err, std::abs(fwd - Jkj), std::abs(bwd - Jkj)});
        }
        INFO(Model::name << " act " << fmp::to_string(JacNet::activation) << " vector " << i
                         << " d y" << k << " / d x" << j);
        CHECK(err / jmax <= tolerance);
      }
    }
  }
}

template <typename S, fmp::Activation Act, typename Model>
using NetAs = fmp::MlpNetwork<S, Model::inputs, Model::outputs, Model::width, Model::depth, Act>;

template <typename S, fmp::Activation Act, typename Model>
NetAs<S, Act, Model> make_net_as() {
  using D = fmp::ModelData<S, Model>;
  return NetAs<S, Act, Model>(D::p(), D::io(), D::is(), D::oo(), D::os());
}

}  // namespace

TEMPLATE_TEST_CASE("Mlp reproduces the exported self-test vectors", "[mlp]", float, double) {
  check_self_tests<TestType, fmp::test_models::TinyTanh>();
  check_self_tests<TestType, fmp::test_models::TinyRelu>();
  check_self_tests<TestType, fmp::models::ReturnMapModel>();
  check_self_tests<TestType, fmp::models::FailureMarginModel>();
}

TEMPLATE_TEST_CASE("Mlp matches a naive reference for every activation", "[mlp]", float,
                   double) {
  using S = TestType;
  using M = fmp::test_models::TinyTanh;
  auto run = [](auto net, fmp::Activation act) {
    using Net = decltype(net);
    for (int i = 0; i < M::self_test_count; ++i) {
      double y_ref[M::outputs];
      reference<M>(act, M::self_test_inputs[i], y_ref);
      typename Net::Input x;
      for (int j = 0; j < M::inputs; ++j) x(j) = static_cast<S>(M::self_test_inputs[i][j]);
      typename Net::Output y;
      REQUIRE(net.evaluate(x, y) == fmp::Status::solved);
      for (int k = 0; k < M::outputs; ++k) {
        INFO("activation " << fmp::to_string(act) << " vector " << i << " output " << k);
        CHECK(rel_err(static_cast<double>(y(k)), y_ref[k]) <= tol<S>());
      }
    }
  };
  run(make_net_as<S, fmp::Activation::relu, M>(), fmp::Activation::relu);
  run(make_net_as<S, fmp::Activation::tanh, M>(), fmp::Activation::tanh);
  run(make_net_as<S, fmp::Activation::softplus, M>(), fmp::Activation::softplus);
  run(make_net_as<S, fmp::Activation::silu, M>(), fmp::Activation::silu);
}

TEMPLATE_TEST_CASE("Mlp Jacobian matches central finite differences", "[mlp]", float, double) {
  using S = TestType;
  const bool dbl = std::is_same<S, double>::value;
  // Differences in S itself: double step 1e-6 (error ~1e-10), float step 1e-2 (truncation +
  // rounding ~1e-4) on the tiny nets, every activation.
  const double step = dbl ? 1e-6 : 1e-2;
  const double tolerance = dbl ? 1e-6 : 3e-3;
  using T = fmp::test_models::TinyTanh;
  using U = fmp::test_models::TinyRelu;
  check_fd<T>(fmp::Mlp<S, T>(), fmp::Mlp<S, T>(), step, tolerance);
  check_fd<T>(make_net_as<S, fmp::Activation::softplus, T>(),
              make_net_as<S, fmp::Activation::softplus, T>(), step, tolerance);
  check_fd<T>(make_net_as<S, fmp::Activation::silu, T>(),
              make_net_as<S, fmp::Activation::silu, T>(), step, tolerance);
  // ReLU is piecewise linear: the difference quotient is exact up to rounding.
  check_fd<U>(fmp::Mlp<S, U>(), fmp::Mlp<S, U>(), dbl ? 1e-7 : 1e-3, tolerance);
  // The committed models (placeholders or the pipeline's real ones, whatever their
  // curvature): the S Jacobian against differences of the double network.
  using R = fmp::models::ReturnMapModel;
  using F = fmp::models::FailureMarginModel;
  const double model_tol = dbl ? 1e-6 : 1e-3;
  check_fd<R>(fmp::Mlp<S, R>(), fmp::Mlp<double, R>(), 1e-6, model_tol);
  check_fd<F>(fmp::Mlp<S, F>(), fmp::Mlp<double, F>(), 1e-6, model_tol);
}

namespace {
// 1 -> 1 (width 1, depth 1): y = f(x), identity scaling.
constexpr double kUnitParams[4] = {1.0, 0.0, 1.0, 0.0};  // W0, b0, W1, b1
constexpr double kZero[1] = {0.0};
constexpr double kOne[1] = {1.0};
constexpr float kUnitParamsF[4] = {1.0f, 0.0f, 1.0f, 0.0f};
constexpr float kZeroF[1] = {0.0f};
constexpr float kOneF[1] = {1.0f};

template <typename S, fmp::Activation Act>
fmp::MlpNetwork<S, 1, 1, 1, 1, Act> unit_net() {
  if constexpr (std::is_same<S, double>::value)
    return {kUnitParams, kZero, kOne, kZero, kOne};
  else
    return {kUnitParamsF, kZeroF, kOneF, kZeroF, kOneF};
}
}  // namespace

TEMPLATE_TEST_CASE("Activations: closed forms, ReLU kink, saturation", "[mlp]", float, double) {
  using S = TestType;
  const double t = tol<S>();
  using V = Eigen::Matrix<S, 1, 1>;
  V y, x;
  Eigen::Matrix<S, 1, 1> J;
  const auto relu = unit_net<S, fmp::Activation::relu>();
  x(0) = S(0);
  REQUIRE(relu.evaluate(x, y, J) == fmp::Status::solved);
  CHECK(y(0) == S(0));
  CHECK(J(0, 0) == S(0));  // documented: f'(0) = 0
  x(0) = S(2);
  REQUIRE(relu.evaluate(x, y, J) == fmp::Status::solved);
  CHECK(y(0) == S(2));
  CHECK(J(0, 0) == S(1));
  x(0) = S(-2);
  REQUIRE(relu.evaluate(x, y, J) == fmp::Status::solved);
  CHECK(y(0) == S(0));
  CHECK(J(0, 0) == S(0));

  const auto tanh_net = unit_net<S, fmp::Activation::tanh>();
  const auto softplus = unit_net<S, fmp::Activation::softplus>();
  const auto silu = unit_net<S, fmp::Activation::silu>();
  for (double z : {-3.0, -0.7, -1e-3, 0.0, 1e-3, 0.4, 2.5}) {
    INFO("z = " << z);
    x(0) = static_cast<S>(z);
    const double zs = static_cast<double>(x(0));
    REQUIRE(tanh_net.evaluate(x, y, J) == fmp::Status::solved);
    CHECK(std::abs(static_cast<double>(y(0)) - std::tanh(zs)) <= t);
    CHECK(std::abs(static_cast<double>(J(0, 0)) - (1 - std::tanh(zs) * std::tanh(zs))) <= t);
    const double sig = 1 / (1 + std::exp(-zs));
    REQUIRE(softplus.evaluate(x, y, J) == fmp::Status::solved);
    CHECK(std::abs(static_cast<double>(y(0)) - std::log1p(std::exp(zs))) <= t);
    CHECK(std::abs(static_cast<double>(J(0, 0)) - sig) <= t);
    REQUIRE(silu.evaluate(x, y, J) == fmp::Status::solved);
    CHECK(std::abs(static_cast<double>(y(0)) - zs * sig) <= t);
    CHECK(std::abs(static_cast<double>(J(0, 0)) - (sig + zs * sig * (1 - sig))) <= t);
  }
  // Far in the tails nothing overflows into NaN.
  for (double z : {-1e4, -800.0, 800.0, 1e4}) {
    INFO("z = " << z);
    x(0) = static_cast<S>(z);
    CHECK(tanh_net.evaluate(x, y, J) == fmp::Status::solved);
    CHECK(y(0) == S(z > 0 ? 1 : -1));
    CHECK(J(0, 0) == S(0));
    CHECK(softplus.evaluate(x, y, J) == fmp::Status::solved);
    CHECK(y(0) == S(z > 0 ? z : 0));
    CHECK(J(0, 0) == S(z > 0 ? 1 : 0));
    CHECK(silu.evaluate(x, y, J) == fmp::Status::solved);
    CHECK(y(0) == S(z > 0 ? z : 0));
  }
}

TEMPLATE_TEST_CASE("Mlp reports non-finite input", "[mlp]", float, double) {
  using S = TestType;
  const fmp::Mlp<S, fmp::models::ReturnMapModel> net;
  typename decltype(net)::Input x;
  x << S(1), S(0), std::numeric_limits<S>::quiet_NaN(), S(0);
  typename decltype(net)::Output y;
  typename decltype(net)::Jacobian J;
  CHECK(net.evaluate(x, y) == fmp::Status::bad_input);
  CHECK(net.evaluate(x, y, J) == fmp::Status::bad_input);
}

TEST_CASE("Mlp objects are small and read weights in place", "[mlp]") {
  using R = fmp::models::ReturnMapModel;
  STATIC_REQUIRE(sizeof(fmp::Mlp<double, R>) == 5 * sizeof(void*));
  STATIC_REQUIRE(sizeof(fmp::Mlp<float, R>) == 5 * sizeof(void*));
  STATIC_REQUIRE(R::param_count == 4 * 64 + 64 + 64 * 64 + 64 + 3 * 64 + 3);
  STATIC_REQUIRE(fmp::models::FailureMarginModel::outputs == 1);
  const fmp::Mlp<double, R> net;
  CHECK(net.params() == R::params);  // no copy of the double weights
  // The float weights are the double ones rounded to nearest.
  const fmp::Mlp<float, R> netf;
  for (int i = 0; i < R::param_count; i += 97)
    CHECK(netf.params()[i] == static_cast<float>(R::params[i]));
}

namespace {
// The Hessian overload against central differences of w'J (J from the reverse-mode overload,
// an independent code path), and its J against that overload.
template <typename Model, typename Net>
void check_hessian(const Net& net, double rel_step, double tolerance) {
  using S = typename Net::Input::Scalar;
  for (int i = 0; i < Model::self_test_count; ++i) {
    typename Net::Input x;
    for (int j = 0; j < Model::inputs; ++j) x(j) = static_cast<S>(Model::self_test_inputs[i][j]);
    typename Net::Output w;
    for (int k = 0; k < Model::outputs; ++k) w(k) = static_cast<S>(0.5 + 0.7 * k - 0.3 * i);
    typename Net::Output y, y_ref;
    typename Net::Jacobian J, J_ref;
    Eigen::Matrix<S, Model::inputs, Model::inputs> H;
    REQUIRE(net.evaluate(x, y, J, w, H) == fmp::Status::solved);
    REQUIRE(net.evaluate(x, y_ref, J_ref) == fmp::Status::solved);
    const double jmax = std::max(1.0, static_cast<double>(J_ref.cwiseAbs().maxCoeff()));
    CHECK(static_cast<double>((y - y_ref).cwiseAbs().maxCoeff()) <= 10 * tol<S>());
    CHECK(static_cast<double>((J - J_ref).cwiseAbs().maxCoeff()) / jmax <= 10 * tol<S>());
    CHECK(static_cast<double>((H - H.transpose()).cwiseAbs().maxCoeff()) <=
          10 * tol<S>() * std::max(1.0, static_cast<double>(H.cwiseAbs().maxCoeff())));
    const double hmax = std::max(1.0, static_cast<double>(H.cwiseAbs().maxCoeff()));
    for (int j = 0; j < Model::inputs; ++j) {
      const S h = static_cast<S>(rel_step * Model::in_scale[j]);
      typename Net::Input xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      typename Net::Jacobian Jp, Jm;
      REQUIRE(net.evaluate(xp, y_ref, Jp) == fmp::Status::solved);
      REQUIRE(net.evaluate(xm, y_ref, Jm) == fmp::Status::solved);
      const auto gp = (w.transpose() * Jp).eval(), gm = (w.transpose() * Jm).eval();
      for (int c = 0; c < Model::inputs; ++c) {
        const double fd = static_cast<double>((gp(c) - gm(c)) / (xp(j) - xm(j)));
        INFO(Model::name << " act " << fmp::to_string(Net::activation) << " vector " << i << " H(" << c
                         << "," << j << ")");
        CHECK(std::abs(fd - static_cast<double>(H(c, j))) / hmax <= tolerance);
      }
    }
  }
}
}  // namespace

TEMPLATE_TEST_CASE("Mlp Hessian of a weighted output sum matches finite differences of J", "[mlp]", float,
                   double) {
  using S = TestType;
  const bool dbl = std::is_same<S, double>::value;
  const double step = dbl ? 1e-6 : 1e-2;
  const double tolerance = dbl ? 1e-6 : 5e-3;
  using T = fmp::test_models::TinyTanh;
  check_hessian<T>(fmp::Mlp<S, T>(), step, tolerance);
  check_hessian<T>(make_net_as<S, fmp::Activation::softplus, T>(), step, tolerance);
  check_hessian<T>(make_net_as<S, fmp::Activation::silu, T>(), step, tolerance);
  using R = fmp::models::ReturnMapModel;
  using F = fmp::models::FailureMarginModel;
  check_hessian<R>(fmp::Mlp<S, R>(), dbl ? 1e-6 : 1e-2, dbl ? 1e-5 : 2e-2);
  check_hessian<F>(fmp::Mlp<S, F>(), dbl ? 1e-6 : 1e-2, dbl ? 1e-5 : 2e-2);
}

TEST_CASE("Mlp Hessian of a ReLU network is zero", "[mlp]") {
  using U = fmp::test_models::TinyRelu;
  const fmp::Mlp<double, U> net;
  fmp::Mlp<double, U>::Input x;
  for (int j = 0; j < U::inputs; ++j) x(j) = U::self_test_inputs[0][j];
  fmp::Mlp<double, U>::Output y, w = fmp::Mlp<double, U>::Output::Ones();
  fmp::Mlp<double, U>::Jacobian J;
  Eigen::Matrix<double, U::inputs, U::inputs> H;
  REQUIRE(net.evaluate(x, y, J, w, H) == fmp::Status::solved);
  CHECK(H.cwiseAbs().maxCoeff() == 0.0);
}

namespace {
// evaluate_trailing<D> against the full Hessian overload: the same y, the last D columns of J
// and the trailing D x D block of H, zeros elsewhere.
template <int D, typename Model, typename Net>
void check_trailing(const Net& net) {
  using S = typename Net::Input::Scalar;
  constexpr int In = Model::inputs;
  for (int i = 0; i < Model::self_test_count; ++i) {
    typename Net::Input x;
    for (int j = 0; j < In; ++j) x(j) = static_cast<S>(Model::self_test_inputs[i][j]);
    typename Net::Output w;
    for (int k = 0; k < Model::outputs; ++k) w(k) = static_cast<S>(0.5 + 0.7 * k - 0.3 * i);
    typename Net::Output y, y_full;
    typename Net::Jacobian J, J_full;
    Eigen::Matrix<S, In, In> H, H_full;
    J.setConstant(S(7));
    H.setConstant(S(7));  // every entry must be written
    REQUIRE(net.template evaluate_trailing<D>(x, y, J, w, H) == fmp::Status::solved);
    REQUIRE(net.evaluate(x, y_full, J_full, w, H_full) == fmp::Status::solved);
    const double scale = std::max(1.0, static_cast<double>(H_full.cwiseAbs().maxCoeff()) +
                                           static_cast<double>(J_full.cwiseAbs().maxCoeff()));
    INFO(Model::name << " D " << D << " vector " << i);
    CHECK(static_cast<double>((y - y_full).cwiseAbs().maxCoeff()) <= 10 * tol<S>());
    for (int c = 0; c < In; ++c) {
      for (int k = 0; k < Model::outputs; ++k) {
        if (c < In - D) CHECK(J(k, c) == S(0));
        else CHECK(std::abs(static_cast<double>(J(k, c) - J_full(k, c))) / scale <= 10 * tol<S>());
      }
      for (int r = 0; r < In; ++r) {
        if (c < In - D || r < In - D) CHECK(H(r, c) == S(0));
        else CHECK(std::abs(static_cast<double>(H(r, c) - H_full(r, c))) / scale <= 10 * tol<S>());
      }
    }
  }
}
}  // namespace

TEMPLATE_TEST_CASE("Mlp derivatives restricted to the trailing inputs match the full ones", "[mlp]", float, double) {
  using S = TestType;
  using R = fmp::models::ReturnMapModel;
  using F = fmp::models::FailureMarginModel;
  check_trailing<2, R>(fmp::Mlp<S, R>());
  check_trailing<2, F>(fmp::Mlp<S, F>());
  check_trailing<1, R>(fmp::Mlp<S, R>());
  check_trailing<4, F>(fmp::Mlp<S, F>());
  using T = fmp::test_models::TinyTanh;
  check_trailing<1, T>(fmp::Mlp<S, T>());
}
