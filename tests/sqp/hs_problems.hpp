// Hock-Schittkowski problems (W. Hock, K. Schittkowski, Test Examples for Nonlinear Programming
// Codes, 1981; K. Schittkowski, More Test Examples for Nonlinear Programming Codes, 1987): the
// problem data and the published optima f*. Derivatives by second-order forward-mode
// automatic differentiation (hs_dual.hpp), so only f, h, g are written by hand; each
// transcription is checked against Ipopt's solution in tests/eval/test_hs_ipopt.cpp.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>

#include "fmp/linalg/symmetric_eigen.hpp"
#include "fmp/sqp.hpp"
#include "hs_dual.hpp"

namespace hs {

// Def: static constexpr n, me, mi; x0[], fstar, name; f<S>(x), eq<S>(x, h), in<S>(x, g),
// bounds<S>(xl, xu). Inequalities are g(x) >= 0, the Hock-Schittkowski sign.
template <class Def, typename S>
struct Values {
  using D = Dual2<S, Def::n>;
  D f;
  std::array<D, Def::me + 1> h;
  std::array<D, Def::mi + 1> g;
  explicit Values(const Eigen::Matrix<S, Def::n, 1>& x) {
    std::array<D, Def::n> a;
    for (int i = 0; i < Def::n; ++i) a[i] = D::variable(x(i), i);
    f = Def::template f<S>(a.data());
    Def::template eq<S>(a.data(), h.data());
    Def::template in<S>(a.data(), g.data());
  }
};

template <typename S, class Def>
struct Nlp {
  using Scalar = S;
  static constexpr int NX = Def::n, NE = Def::me, NI = Def::mi;
  using Vec = Eigen::Matrix<S, NX, 1>;
  void bounds(Vec& xl, Vec& xu) const {
    xl.setConstant(-std::numeric_limits<S>::infinity());
    xu.setConstant(std::numeric_limits<S>::infinity());
    Def::template bounds<S>(xl, xu);
  }
  bool evaluate(const Vec& x, fmp::NlpEvaluation<S, NX, NE, NI>& e) const {
    const Values<Def, S> v(x);
    e.f = v.f.v;
    e.grad = v.f.g;
    for (int i = 0; i < NE; ++i) {
      e.cE(i) = v.h[i].v;
      for (int j = 0; j < NX; ++j) e.JE(i, j) = v.h[i].g(j);
    }
    for (int i = 0; i < NI; ++i) {
      e.cI(i) = v.g[i].v;
      for (int j = 0; j < NX; ++j) e.JI(i, j) = v.g[i].g(j);
    }
    return true;
  }
  // The Lagrangian's exact Hessian, its eigenvalues raised to a floor (the SQP's model must be
  // positive definite): negative curvature becomes the floor, not its mirror image.
  bool hessian(const Vec& x, const Eigen::Matrix<S, NE, 1>& lE, const Eigen::Matrix<S, NI, 1>& lI,
               Eigen::Matrix<S, NX, NX>& H) const {
    H = lagrangian_hessian(x, lE, lI);
    if (!H.allFinite()) return false;
    Vec d;
    Eigen::Matrix<S, NX, NX> V;
    static_cast<void>(fmp::symmetric_eigen<S, NX>(H, d, V));
    const S floor = std::sqrt(std::numeric_limits<S>::epsilon()) * std::max(S(1), d.cwiseAbs().maxCoeff());
    H = V * d.cwiseMax(floor).asDiagonal() * V.transpose();
    return true;
  }
  static Eigen::Matrix<S, NX, NX> lagrangian_hessian(const Vec& x, const Eigen::Matrix<S, NE, 1>& lE,
                                                     const Eigen::Matrix<S, NI, 1>& lI) {
    const Values<Def, S> v(x);
    Eigen::Matrix<S, NX, NX> H = v.f.h;
    for (int i = 0; i < NE; ++i) H -= lE(i) * v.h[i].h;
    for (int i = 0; i < NI; ++i) H -= lI(i) * v.g[i].h;
    return S(0.5) * (H + H.transpose()).eval();
  }
  static Vec x0() {
    Vec v;
    for (int i = 0; i < NX; ++i) v(i) = S(Def::x0[i]);
    return v;
  }
};

// A problem seen only through its shape (S, n, me, mi): the solver is instantiated once per
// shape rather than once per problem, and those instantiations are most of the set's build time.
template <typename S, int N, int ME, int MI>
struct ShapeNlp {
  using Scalar = S;
  static constexpr int NX = N, NE = ME, NI = MI;
  using Vec = Eigen::Matrix<S, NX, 1>;
  using Eval = fmp::NlpEvaluation<S, NX, NE, NI>;
  using MultE = Eigen::Matrix<S, NE, 1>;
  using MultI = Eigen::Matrix<S, NI, 1>;
  using Hess = Eigen::Matrix<S, NX, NX>;

  void (*bounds_fn)(Vec&, Vec&) = nullptr;
  bool (*evaluate_fn)(const Vec&, Eval&) = nullptr;
  bool (*hessian_fn)(const Vec&, const MultE&, const MultI&, Hess&) = nullptr;

  void bounds(Vec& xl, Vec& xu) const { bounds_fn(xl, xu); }
  bool evaluate(const Vec& x, Eval& e) const { return evaluate_fn(x, e); }
  bool hessian(const Vec& x, const MultE& lE, const MultI& lI, Hess& H) const { return hessian_fn(x, lE, lI, H); }

  template <class Def>
  static ShapeNlp of() {
    static_assert(Def::n == N && Def::me == ME && Def::mi == MI, "the problem has another shape");
    ShapeNlp p;
    p.bounds_fn = [](Vec& xl, Vec& xu) { Nlp<S, Def>{}.bounds(xl, xu); };
    p.evaluate_fn = [](const Vec& x, Eval& e) { return Nlp<S, Def>{}.evaluate(x, e); };
    p.hessian_fn = [](const Vec& x, const MultE& lE, const MultI& lI, Hess& H) {
      return Nlp<S, Def>{}.hessian(x, lE, lI, H);
    };
    return p;
  }
};
template <typename S, class Def>
using ShapeOf = ShapeNlp<S, Def::n, Def::me, Def::mi>;

// SQP with BFGS only: the same problem without hessian().
template <typename S, class Def>
struct NlpBfgs {
  using Scalar = S;
  static constexpr int NX = Def::n, NE = Def::me, NI = Def::mi;
  Nlp<S, Def> base;
  void bounds(Eigen::Matrix<S, NX, 1>& xl, Eigen::Matrix<S, NX, 1>& xu) const { base.bounds(xl, xu); }
  bool evaluate(const Eigen::Matrix<S, NX, 1>& x, fmp::NlpEvaluation<S, NX, NE, NI>& e) const {
    return base.evaluate(x, e);
  }
};

struct NoBounds {
  template <class S, class V> static void bounds(V&, V&) {}
};
struct NoIneq {
  template <class S, class T> static void in(const T*, T*) {}
};
struct NoEq {
  template <class S, class T> static void eq(const T*, T*) {}
};

struct HS6 : NoBounds, NoIneq {
  static constexpr int n = 2, me = 1, mi = 0;
  static constexpr double x0[] = {-1.2, 1}, fstar = 0;
  static constexpr const char* name = "HS6";
  template <class S, class T> static T f(const T* x) { return sq(S(1) - x[0]); }
  template <class S, class T> static void eq(const T* x, T* h) { h[0] = S(10) * (x[1] - x[0] * x[0]); }
};
struct HS7 : NoBounds, NoIneq {
  static constexpr int n = 2, me = 1, mi = 0;
  static constexpr double x0[] = {2, 2}, fstar = -1.732050807569;
  static constexpr const char* name = "HS7";
  template <class S, class T> static T f(const T* x) { using std::log; return log(S(1) + x[0] * x[0]) - x[1]; }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = sq(S(1) + x[0] * x[0]) + x[1] * x[1] - S(4);
  }
};
struct HS14 : NoBounds {
  static constexpr int n = 2, me = 1, mi = 1;
  static constexpr double x0[] = {2, 2}, fstar = 1.393464980689;
  static constexpr const char* name = "HS14";
  template <class S, class T> static T f(const T* x) { return sq(x[0] - S(2)) + sq(x[1] - S(1)); }
  template <class S, class T> static void eq(const T* x, T* h) { h[0] = x[0] - S(2) * x[1] + S(1); }
  template <class S, class T> static void in(const T* x, T* g) { g[0] = S(1) - x[0] * x[0] / S(4) - x[1] * x[1]; }
};
struct HS32 {
  static constexpr int n = 3, me = 1, mi = 1;
  static constexpr double x0[] = {0.1, 0.7, 0.2}, fstar = 1;
  static constexpr const char* name = "HS32";
  template <class S, class V> static void bounds(V& l, V&) { l.setZero(); }
  template <class S, class T> static T f(const T* x) {
    return sq(x[0] + S(3) * x[1] + x[2]) + S(4) * sq(x[0] - x[1]);
  }
  template <class S, class T> static void eq(const T* x, T* h) { h[0] = S(1) - x[0] - x[1] - x[2]; }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = S(6) * x[1] + S(4) * x[2] - x[0] * x[0] * x[0] - S(3);
  }
};
struct HS39 : NoBounds, NoIneq {
  static constexpr int n = 4, me = 2, mi = 0;
  static constexpr double x0[] = {2, 2, 2, 2}, fstar = -1;
  static constexpr const char* name = "HS39";
  template <class S, class T> static T f(const T* x) { return -x[0]; }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[1] - x[0] * x[0] * x[0] - x[2] * x[2];
    h[1] = x[0] * x[0] - x[1] - x[3] * x[3];
  }
};
struct HS40 : NoBounds, NoIneq {
  static constexpr int n = 4, me = 3, mi = 0;
  static constexpr double x0[] = {0.8, 0.8, 0.8, 0.8}, fstar = -0.25;
  static constexpr const char* name = "HS40";
  template <class S, class T> static T f(const T* x) { return -x[0] * x[1] * x[2] * x[3]; }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[0] * x[0] * x[0] + x[1] * x[1] - S(1);
    h[1] = x[0] * x[0] * x[3] - x[2];
    h[2] = x[3] * x[3] - x[1];
  }
};
struct HS71 {
  static constexpr int n = 4, me = 1, mi = 1;
  static constexpr double x0[] = {1, 5, 5, 1}, fstar = 17.01401728916;
  static constexpr const char* name = "HS71";
  template <class S, class V> static void bounds(V& l, V& u) { l.setConstant(S(1)); u.setConstant(S(5)); }
  template <class S, class T> static T f(const T* x) { return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]; }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - S(40);
  }
  template <class S, class T> static void in(const T* x, T* g) { g[0] = x[0] * x[1] * x[2] * x[3] - S(25); }
};
struct HS77 : NoBounds, NoIneq {
  static constexpr int n = 5, me = 2, mi = 0;
  static constexpr double x0[] = {2, 2, 2, 2, 2}, fstar = 0.2415051287902;
  static constexpr const char* name = "HS77";
  template <class S, class T> static T f(const T* x) {
    return sq(x[0] - S(1)) + sq(x[0] - x[1]) + sq(x[2] - S(1)) + sq(sq(x[3] - S(1))) +
           sq(x[4] - S(1)) * sq(x[4] - S(1)) * sq(x[4] - S(1));
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    using std::sin;
    h[0] = x[0] * x[0] * x[3] + sin(x[3] - x[4]) - S(2 * std::sqrt(2.0));
    h[1] = x[1] + sq(sq(x[2])) * x[3] * x[3] - S(8 + std::sqrt(2.0));
  }
};
struct HS78 : NoBounds, NoIneq {
  static constexpr int n = 5, me = 3, mi = 0;
  static constexpr double x0[] = {-2, 1.5, 2, -1, -1}, fstar = -2.919700408964;
  static constexpr const char* name = "HS78";
  template <class S, class T> static T f(const T* x) { return x[0] * x[1] * x[2] * x[3] * x[4]; }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] + x[4] * x[4] - S(10);
    h[1] = x[1] * x[2] - S(5) * x[3] * x[4];
    h[2] = x[0] * x[0] * x[0] + x[1] * x[1] * x[1] + S(1);
  }
};
struct HS79 : NoBounds, NoIneq {
  static constexpr int n = 5, me = 3, mi = 0;
  static constexpr double x0[] = {2, 2, 2, 2, 2}, fstar = 0.07877682087106;
  static constexpr const char* name = "HS79";
  template <class S, class T> static T f(const T* x) {
    return sq(x[0] - S(1)) + sq(x[0] - x[1]) + sq(x[1] - x[2]) + sq(sq(x[2] - x[3])) + sq(sq(x[3] - x[4]));
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[0] + x[1] * x[1] + x[2] * x[2] * x[2] - S(2 + 3 * std::sqrt(2.0));
    h[1] = x[1] - x[2] * x[2] + x[3] + S(2 - 2 * std::sqrt(2.0));
    h[2] = x[0] * x[4] - S(2);
  }
};
struct HS100 : NoBounds, NoEq {
  static constexpr int n = 7, me = 0, mi = 4;
  static constexpr double x0[] = {1, 2, 0, 4, 0, 1, 1}, fstar = 680.6300573744;
  static constexpr const char* name = "HS100";
  template <class S, class T> static T f(const T* x) {
    return sq(x[0] - S(10)) + S(5) * sq(x[1] - S(12)) + sq(sq(x[2])) + S(3) * sq(x[3] - S(11)) +
           S(10) * sq(x[4]) * sq(x[4]) * sq(x[4]) + S(7) * sq(x[5]) + sq(sq(x[6])) -
           S(4) * x[5] * x[6] - S(10) * x[5] - S(8) * x[6];
  }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = S(127) - S(2) * sq(x[0]) - S(3) * sq(sq(x[1])) - x[2] - S(4) * sq(x[3]) - S(5) * x[4];
    g[1] = S(282) - S(7) * x[0] - S(3) * x[1] - S(10) * sq(x[2]) - x[3] + x[4];
    g[2] = S(196) - S(23) * x[0] - sq(x[1]) - S(6) * sq(x[5]) + S(8) * x[6];
    g[3] = -S(4) * sq(x[0]) - sq(x[1]) + S(3) * x[0] * x[1] - S(2) * sq(x[2]) - S(5) * x[5] + S(11) * x[6];
  }
};
struct HS111 : NoIneq {
  static constexpr int n = 10, me = 3, mi = 0;
  static constexpr double x0[] = {-2.3, -2.3, -2.3, -2.3, -2.3, -2.3, -2.3, -2.3, -2.3, -2.3};
  static constexpr double fstar = -47.76109085937;
  static constexpr const char* name = "HS111";
  template <class S, class V> static void bounds(V& l, V& u) { l.setConstant(S(-100)); u.setConstant(S(100)); }
  template <class S, class T> static T f(const T* x) {
    using std::exp;
    using std::log;
    const double c[10] = {-6.089, -17.164, -34.054, -5.914, -24.721, -14.986, -24.100, -10.708, -26.662, -22.179};
    T sum = exp(x[0]);
    for (int i = 1; i < 10; ++i) sum = sum + exp(x[i]);
    const T ls = log(sum);
    T f = exp(x[0]) * (S(c[0]) + x[0] - ls);
    for (int i = 1; i < 10; ++i) f = f + exp(x[i]) * (S(c[i]) + x[i] - ls);
    return f;
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    using std::exp;
    h[0] = exp(x[0]) + S(2) * exp(x[1]) + S(2) * exp(x[2]) + exp(x[5]) + exp(x[9]) - S(2);
    h[1] = exp(x[3]) + S(2) * exp(x[4]) + exp(x[5]) + exp(x[6]) - S(1);
    h[2] = exp(x[2]) + exp(x[6]) + exp(x[7]) + S(2) * exp(x[8]) + exp(x[9]) - S(1);
  }
};


}  // namespace hs
