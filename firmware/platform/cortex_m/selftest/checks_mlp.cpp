// The fixed-size MLP (fmp/mlp.hpp) on the target: a 4-64-64-3 tanh network with fixed
// pseudo-random weights (constexpr, in flash; the size report counts them as weights).
// Checks: finite outputs, the analytic Jacobian against central differences (double), and
// float against double. Generated models (firmware/models, with host-computed
// self_test_inputs/outputs) get their own check in the same way once they exist.
#include <array>
#include <cstdint>
#include <limits>

#include "checks.hpp"
#include "fmp/mlp.hpp"

namespace fmp::selftest {
namespace {

using Shape = MlpShape<4, 3, 64, 2>;

struct SelftestWeights {
  // Uniform in [-1, 1) / sqrt(fan_in) from a 64-bit LCG: deterministic, no data file.
  static constexpr std::array<double, Shape::param_count> make() {
    std::array<double, Shape::param_count> p{};
    std::uint64_t s = 0x9E3779B97F4A7C15ull;
    for (int l = 0; l < Shape::layers; ++l) {
      const int fan_in = Shape::fan_in(l);
      double inv_sqrt = 1.0 / fan_in;  // 1/sqrt(fan_in) by Newton (constexpr; converges from 1/n)
      for (int k = 0; k < 40; ++k) inv_sqrt = inv_sqrt * (1.5 - 0.5 * fan_in * inv_sqrt * inv_sqrt);
      const int begin = Shape::weight_offset(l);
      const int end = Shape::weight_offset(l + 1);
      for (int i = begin; i < end; ++i) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        const double u = static_cast<double>(s >> 11) * (1.0 / 9007199254740992.0);  // [0,1)
        p[static_cast<std::size_t>(i)] = (2.0 * u - 1.0) * inv_sqrt;
      }
    }
    return p;
  }
  template <typename T>
  static constexpr std::array<T, Shape::param_count> as() {
    std::array<T, Shape::param_count> out{};
    const auto p = make();
    for (std::size_t i = 0; i < p.size(); ++i) out[i] = static_cast<T>(p[i]);
    return out;
  }
};

template <typename T>
struct SelftestNet {
  static constexpr std::array<T, Shape::param_count> selftest_weights = SelftestWeights::as<T>();
  static constexpr T in_offset[4] = {T(0.1), T(-0.2), T(0.0), T(0.5)};
  static constexpr T in_scale[4] = {T(1.0), T(2.0), T(0.5), T(1.5)};
  static constexpr T out_offset[3] = {T(0.0), T(1.0), T(-1.0)};
  static constexpr T out_scale[3] = {T(1.0), T(0.5), T(2.0)};
  using Network = MlpNetwork<T, 4, 3, 64, 2, Activation::tanh>;
  static Network network() noexcept {
    return Network(selftest_weights.data(), in_offset, in_scale, out_offset, out_scale);
  }
};

template <typename T>
typename SelftestNet<T>::Network::Input test_input(int k) {
  typename SelftestNet<T>::Network::Input x;
  x << T(0.3 - 0.2 * k), T(-0.7 + 0.1 * k), T(0.25 * k), T(1.1 - 0.3 * k);
  return x;
}

void check_jacobian_double(Checker& c) {
  const auto net = SelftestNet<double>::network();
  using Net = SelftestNet<double>::Network;
  for (int k = 0; k < 4; ++k) {
    const Net::Input x = test_input<double>(k);
    Net::Output y;
    Net::Jacobian J;
    c.status(net.evaluate(x, y, J), Status::solved, "evaluate with Jacobian");
    Net::Output y0;
    c.status(net.evaluate(x, y0), Status::solved, "evaluate");
    c.near((y - y0).lpNorm<Eigen::Infinity>(), 0.0, 1e-14, "forward == forward of Jacobian pass");
    const double h = 1e-6;
    for (int j = 0; j < 4; ++j) {
      Net::Input xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      Net::Output yp, ym;
      c.status(net.evaluate(xp, yp), Status::solved, "evaluate at x + h");
      c.status(net.evaluate(xm, ym), Status::solved, "evaluate at x - h");
      const Net::Output fd = (yp - ym) / (2 * h);
      c.near((fd - J.col(j)).lpNorm<Eigen::Infinity>(), 0.0, 1e-7, "J vs central differences");
    }
  }
}

void check_float_vs_double(Checker& c) {
  const auto netf = SelftestNet<float>::network();
  const auto netd = SelftestNet<double>::network();
  for (int k = 0; k < 4; ++k) {
    SelftestNet<float>::Network::Output yf;
    SelftestNet<float>::Network::Jacobian Jf;
    SelftestNet<double>::Network::Output yd;
    SelftestNet<double>::Network::Jacobian Jd;
    c.status(netf.evaluate(test_input<float>(k), yf, Jf), Status::solved, "float evaluate");
    c.status(netd.evaluate(test_input<double>(k), yd, Jd), Status::solved, "double evaluate");
    c.near((yf.cast<double>() - yd).lpNorm<Eigen::Infinity>(), 0.0, 1e-4, "float y vs double");
    c.near((Jf.cast<double>() - Jd).lpNorm<Eigen::Infinity>(), 0.0, 1e-4, "float J vs double");
    // The Hessian pass, all four directions and the last two only: in float these run the
    // vldmia/vfma kernels (fmp/mlp/arm_kernels.hpp), in double the C++ loops.
    SelftestNet<float>::Network::Output wf;
    wf << 0.7f, -1.3f, 0.4f;
    const SelftestNet<double>::Network::Output wd = wf.cast<double>();
    Eigen::Matrix<float, 4, 4> Hf, Hf2;
    Eigen::Matrix<double, 4, 4> Hd;
    SelftestNet<float>::Network::Output yf2;
    SelftestNet<float>::Network::Jacobian Jf2;
    c.status(netf.evaluate(test_input<float>(k), yf, Jf, wf, Hf), Status::solved, "float Hessian pass");
    c.status(netd.evaluate(test_input<double>(k), yd, Jd, wd, Hd), Status::solved, "double Hessian pass");
    c.status(netf.evaluate_trailing<2>(test_input<float>(k), yf2, Jf2, wf, Hf2), Status::solved,
             "float Hessian pass, last two inputs");
    const double hs = 1.0 + Hd.lpNorm<Eigen::Infinity>();
    c.near((yf.cast<double>() - yd).lpNorm<Eigen::Infinity>(), 0.0, 1e-4, "Hessian pass: float y vs double");
    c.near((Jf.cast<double>() - Jd).lpNorm<Eigen::Infinity>(), 0.0, 1e-4, "Hessian pass: float J vs double");
    c.near((Hf.cast<double>() - Hd).lpNorm<Eigen::Infinity>() / hs, 0.0, 1e-4, "float H vs double");
    c.near((Jf2.rightCols<2>().cast<double>() - Jd.rightCols<2>()).lpNorm<Eigen::Infinity>(), 0.0, 1e-4,
           "last two inputs: float J vs double");
    c.near((Hf2.bottomRightCorner<2, 2>().cast<double>() - Hd.bottomRightCorner<2, 2>()).lpNorm<Eigen::Infinity>() / hs,
           0.0, 1e-4, "last two inputs: float H vs double");
    c.near(static_cast<double>(Jf2.leftCols<2>().lpNorm<Eigen::Infinity>() + Hf2.topRows<2>().lpNorm<Eigen::Infinity>() +
                               Hf2.leftCols<2>().lpNorm<Eigen::Infinity>()),
           0.0, 0.0, "last two inputs: the other derivatives are zero");
  }
}

template <typename T>
void measure_mlp(Meter& m) {
  const auto net = SelftestNet<T>::network();
  using Net = typename SelftestNet<T>::Network;
  const typename Net::Input x = test_input<T>(1);
  typename Net::Output y;
  typename Net::Jacobian J;
  Status st = Status::numerical_failure;
  m.measure("forward", [&] { st = net.evaluate(x, y); });
  keep(y);
  m.measure("forward+jacobian", [&] { st = net.evaluate(x, y, J); });
  keep(st);
  keep(J);
  // The planner's Lagrangian overload: forward + J + Hessian of w'y (forward-mode tangents).
  typename Net::Output w;
  w << T(0.5), T(-1.0), T(2.0);
  Eigen::Matrix<T, 4, 4> H;
  m.measure("forward+jacobian+hessian", [&] { st = net.evaluate(x, y, J, w, H); });
  keep(st);
  keep(J);
  keep(H);
}

}  // namespace

void check_mlp_double(Checker& c) { check_jacobian_double(c); }
void check_mlp_float(Checker& c) { check_float_vs_double(c); }
void measure_mlp_float(Meter& m) { measure_mlp<float>(m); }
void measure_mlp_double(Meter& m) { measure_mlp<double>(m); }

}  // namespace fmp::selftest
