// Second-order forward-mode automatic differentiation for the Hock-Schittkowski tests: a value
// with its gradient and Hessian in fixed-size Eigen storage (no allocation), so one hand-written
// f, c_E, c_I per problem gives the SQP its gradients and Jacobians, its exact-Hessian mode the
// Lagrangian's second derivatives, and Ipopt the same problem with exact derivatives.
// The operations that touch the Hessian are kept out of line, so their N x N arithmetic is
// compiled once per size instead of inlined into every expression of every problem (build cost:
// docs/design-notes.md; most of it is the solver's instantiations, not these).
#pragma once
#include <Eigen/Core>
#include <cmath>

namespace hs {

template <typename S, int N>
struct Dual2 {
  using Grad = Eigen::Matrix<S, N, 1>;
  using Hess = Eigen::Matrix<S, N, N>;
  S v = S(0);
  Grad g = Grad::Zero();
  Hess h = Hess::Zero();

  Dual2() = default;
  Dual2(S value) : v(value) {}  // NOLINT(google-explicit-constructor): constants mix freely
  static Dual2 variable(S value, int i) {
    Dual2 d(value);
    d.g(i) = S(1);
    return d;
  }
  // phi(a) from phi(a.v), phi'(a.v), phi''(a.v): the chain rule to second order.
  EIGEN_DONT_INLINE static Dual2 chain(const Dual2& a, S f0, S f1, S f2) {
    Dual2 r(f0);
    r.g = f1 * a.g;
    r.h = f1 * a.h + f2 * (a.g * a.g.transpose());
    return r;
  }
  EIGEN_DONT_INLINE Dual2& operator+=(const Dual2& b) { v += b.v; g += b.g; h += b.h; return *this; }
  EIGEN_DONT_INLINE Dual2& operator-=(const Dual2& b) { v -= b.v; g -= b.g; h -= b.h; return *this; }
  Dual2& operator*=(const Dual2& b) { return *this = *this * b; }
  Dual2& operator/=(const Dual2& b) { return *this = *this / b; }

  friend Dual2 operator+(Dual2 a, const Dual2& b) { return a += b; }
  friend Dual2 operator-(Dual2 a, const Dual2& b) { return a -= b; }
  EIGEN_DONT_INLINE friend Dual2 operator-(const Dual2& a) {
    Dual2 r;
    r.v = -a.v; r.g = -a.g; r.h = -a.h;
    return r;
  }
  EIGEN_DONT_INLINE friend Dual2 operator*(const Dual2& a, const Dual2& b) {
    Dual2 r(a.v * b.v);
    r.g = a.v * b.g + b.v * a.g;
    r.h = a.v * b.h + b.v * a.h + a.g * b.g.transpose() + b.g * a.g.transpose();
    return r;
  }
  friend Dual2 operator/(const Dual2& a, const Dual2& b) {
    const S t = b.v;
    return a * chain(b, S(1) / t, S(-1) / (t * t), S(2) / (t * t * t));
  }
  friend bool operator<(const Dual2& a, const Dual2& b) { return a.v < b.v; }
  friend bool operator>(const Dual2& a, const Dual2& b) { return a.v > b.v; }

  friend Dual2 exp(const Dual2& a) { const S e = std::exp(a.v); return chain(a, e, e, e); }
  friend Dual2 log(const Dual2& a) { return chain(a, std::log(a.v), S(1) / a.v, S(-1) / (a.v * a.v)); }
  friend Dual2 sin(const Dual2& a) { const S s = std::sin(a.v), c = std::cos(a.v); return chain(a, s, c, -s); }
  friend Dual2 cos(const Dual2& a) { const S s = std::sin(a.v), c = std::cos(a.v); return chain(a, c, -s, -c); }
  friend Dual2 tan(const Dual2& a) {
    const S t = std::tan(a.v), d = S(1) + t * t;
    return chain(a, t, d, S(2) * t * d);
  }
  friend Dual2 atan(const Dual2& a) {
    const S d = S(1) / (S(1) + a.v * a.v);
    return chain(a, std::atan(a.v), d, S(-2) * a.v * d * d);
  }
  friend Dual2 sqrt(const Dual2& a) {
    const S r = std::sqrt(a.v);
    return chain(a, r, S(0.5) / r, S(-0.25) / (r * a.v));
  }
  // a^p for a constant exponent p (a > 0 unless p is a whole number).
  friend Dual2 pow(const Dual2& a, S p) {
    return chain(a, std::pow(a.v, p), p * std::pow(a.v, p - S(1)), p * (p - S(1)) * std::pow(a.v, p - S(2)));
  }
  friend Dual2 abs(const Dual2& a) { return a.v < S(0) ? -a : a; }
};

template <class T>
T sq(const T& a) {
  return a * a;
}

}  // namespace hs
