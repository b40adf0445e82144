// Activation functions of the fixed-size networks (fmp/mlp.hpp), shared with the host
// trainer (host_tools/train) so that host and firmware evaluate the same formulas.
//
// All four are written with Eigen array expressions (exp/log1p are vectorised by Eigen for
// float and double), work on fixed-size and dynamic arrays alike and never allocate for
// fixed-size arguments. Each `apply_activation` writes the activation a = f(z) and, when
// asked, its derivative d = f'(z) elementwise.
//
//   relu     f = max(z, 0)                      f' = 1 if z > 0, else 0 (f'(0) := 0)
//   tanh     f = 1 - 2 / (exp(2z) + 1)          f' = 1 - f^2
//   softplus f = max(z, 0) + log1p(exp(-|z|))   f' = sigmoid(z)
//   silu     f = z * sigmoid(z)                 f' = s + z s (1 - s),  s = sigmoid(z)
//
// with sigmoid(z) = 1 / (1 + exp(-z)). The forms are overflow-safe: exp() may return +inf,
// which the formulas turn into the correct limits (no NaN for finite z).
#pragma once
#include <Eigen/Core>
#include <cstdint>

namespace fmp {

enum class Activation : std::uint8_t { relu = 0, tanh = 1, softplus = 2, silu = 3 };

constexpr const char* to_string(Activation a) noexcept {
  switch (a) {
    case Activation::relu: return "relu";
    case Activation::tanh: return "tanh";
    case Activation::softplus: return "softplus";
    case Activation::silu: return "silu";
  }
  return "unknown";
}

namespace mlp_detail {

// z: array expression; a, d: writable arrays (or array views such as m.array()) of z's
// shape, distinct from z; d is not touched when WithDerivative is false. (The const_casts
// are Eigen's documented idiom for writing through temporary expression views.)
template <Activation Act, bool WithDerivative, typename Z, typename A, typename D>
inline void apply_activation(const Eigen::ArrayBase<Z>& z, const Eigen::ArrayBase<A>& a_out,
                             const Eigen::ArrayBase<D>& d_out) {
  using S = typename Z::Scalar;
  auto& a = const_cast<Eigen::ArrayBase<A>&>(a_out);
  auto& d = const_cast<Eigen::ArrayBase<D>&>(d_out);
  static_cast<void>(d);
  const S one(1);
  const S two(2);
  if constexpr (Act == Activation::relu) {
    a.derived() = z.max(S(0));
    if constexpr (WithDerivative) d.derived() = (z > S(0)).template cast<S>();
  } else if constexpr (Act == Activation::tanh) {
    a.derived() = one - two / ((two * z).exp() + one);
    if constexpr (WithDerivative) d.derived() = one - a.derived().square();
  } else if constexpr (Act == Activation::softplus) {
    a.derived() = z.max(S(0)) + (-z.abs()).exp().log1p();
    if constexpr (WithDerivative) d.derived() = one / (one + (-z).exp());
  } else {  // silu
    if constexpr (WithDerivative) {
      d.derived() = one / (one + (-z).exp());  // sigmoid, temporarily
      a.derived() = z * d.derived();
      d.derived() = d.derived() * (one + z * (one - d.derived()));
    } else {
      a.derived() = z / (one + (-z).exp());
    }
  }
}

// f''(z) from z, a = f(z) and d = f'(z) (as written by apply_activation<Act, true>).
//   relu 0, tanh -2 a d, softplus d (1 - d), silu s (1 - s) (2 + z (1 - 2 s)).
template <Activation Act, typename Z, typename A, typename D, typename DD>
inline void second_derivative(const Eigen::ArrayBase<Z>& z, const Eigen::ArrayBase<A>& a,
                              const Eigen::ArrayBase<D>& d, const Eigen::ArrayBase<DD>& dd_out) {
  using S = typename Z::Scalar;
  auto& dd = const_cast<Eigen::ArrayBase<DD>&>(dd_out);
  const S one(1);
  const S two(2);
  if constexpr (Act == Activation::relu) {
    static_cast<void>(z);
    static_cast<void>(a);
    static_cast<void>(d);
    dd.derived().setZero();
  } else if constexpr (Act == Activation::tanh) {
    static_cast<void>(z);
    dd.derived() = -two * a * d;
  } else if constexpr (Act == Activation::softplus) {
    static_cast<void>(z);
    static_cast<void>(a);
    dd.derived() = d * (one - d);
  } else {  // silu: recover the sigmoid s from a = z s (s = 1/(1+exp(-z)) directly)
    static_cast<void>(a);
    static_cast<void>(d);
    const auto s = (one / (one + (-z).exp())).eval();
    dd.derived() = s * (one - s) * (two + z * (one - two * s));
  }
}

}  // namespace mlp_detail
}  // namespace fmp
