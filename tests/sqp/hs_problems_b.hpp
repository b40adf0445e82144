// Hock-Schittkowski problems, extension b (see hs_problems.hpp for the format and sources).
#pragma once
#include <tuple>
#include <utility>

#include "hs_problems.hpp"

namespace hs {

struct HS33 : NoEq {
  static constexpr int n = 3, me = 0, mi = 2;
  static constexpr double x0[] = {0, 0, 3}, fstar = -4.585786437627;  // sqrt(2) - 6
  static constexpr const char* name = "HS33";
  template <class S, class V> static void bounds(V& l, V& u) { l.setZero(); u(2) = S(5); }
  template <class S, class T> static T f(const T* x) {
    return (x[0] - S(1)) * (x[0] - S(2)) * (x[0] - S(3)) + x[2];
  }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = x[2] * x[2] - x[0] * x[0] - x[1] * x[1];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] - S(4);
  }
};
struct HS34 : NoEq {
  static constexpr int n = 3, me = 0, mi = 2;
  static constexpr double x0[] = {0, 1.05, 2.9}, fstar = -0.8340324452480;  // -ln(ln 10)
  static constexpr const char* name = "HS34";
  template <class S, class V> static void bounds(V& l, V& u) {
    l.setZero();
    u(0) = S(100);
    u(1) = S(100);
    u(2) = S(10);
  }
  template <class S, class T> static T f(const T* x) { return -x[0]; }
  template <class S, class T> static void in(const T* x, T* g) {
    using std::exp;
    g[0] = x[1] - exp(x[0]);
    g[1] = x[2] - exp(x[1]);
  }
};
struct HS35 : NoEq {
  static constexpr int n = 3, me = 0, mi = 1;
  static constexpr double x0[] = {0.5, 0.5, 0.5}, fstar = 0.1111111111111;  // 1/9
  static constexpr const char* name = "HS35";
  template <class S, class V> static void bounds(V& l, V&) { l.setZero(); }
  template <class S, class T> static T f(const T* x) {
    return S(9) - S(8) * x[0] - S(6) * x[1] - S(4) * x[2] + S(2) * x[0] * x[0] + S(2) * x[1] * x[1] +
           x[2] * x[2] + S(2) * x[0] * x[1] + S(2) * x[0] * x[2];
  }
  template <class S, class T> static void in(const T* x, T* g) { g[0] = S(3) - x[0] - x[1] - S(2) * x[2]; }
};
struct HS36 : NoEq {
  static constexpr int n = 3, me = 0, mi = 1;
  static constexpr double x0[] = {10, 10, 10}, fstar = -3300;
  static constexpr const char* name = "HS36";
  template <class S, class V> static void bounds(V& l, V& u) {
    l.setZero();
    u(0) = S(20);
    u(1) = S(11);
    u(2) = S(42);
  }
  template <class S, class T> static T f(const T* x) { return -x[0] * x[1] * x[2]; }
  template <class S, class T> static void in(const T* x, T* g) { g[0] = S(72) - x[0] - S(2) * x[1] - S(2) * x[2]; }
};
struct HS37 : NoEq {
  static constexpr int n = 3, me = 0, mi = 2;
  static constexpr double x0[] = {10, 10, 10}, fstar = -3456;
  static constexpr const char* name = "HS37";
  template <class S, class V> static void bounds(V& l, V& u) { l.setZero(); u.setConstant(S(42)); }
  template <class S, class T> static T f(const T* x) { return -x[0] * x[1] * x[2]; }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = S(72) - x[0] - S(2) * x[1] - S(2) * x[2];
    g[1] = x[0] + S(2) * x[1] + S(2) * x[2];
  }
};
struct HS38 : NoEq, NoIneq {
  static constexpr int n = 4, me = 0, mi = 0;
  static constexpr double x0[] = {-3, -1, -3, -1}, fstar = 0;
  static constexpr const char* name = "HS38";
  template <class S, class V> static void bounds(V& l, V& u) { l.setConstant(S(-10)); u.setConstant(S(10)); }
  template <class S, class T> static T f(const T* x) {
    return S(100) * sq(x[1] - x[0] * x[0]) + sq(S(1) - x[0]) + S(90) * sq(x[3] - x[2] * x[2]) + sq(S(1) - x[2]) +
           S(10.1) * (sq(x[1] - S(1)) + sq(x[3] - S(1))) + S(19.8) * (x[1] - S(1)) * (x[3] - S(1));
  }
};
struct HS41 : NoIneq {
  static constexpr int n = 4, me = 1, mi = 0;
  static constexpr double x0[] = {2, 2, 2, 2}, fstar = 1.925925925926;  // 52/27
  static constexpr const char* name = "HS41";
  template <class S, class V> static void bounds(V& l, V& u) {
    l.setZero();
    u.setConstant(S(1));
    u(3) = S(2);
  }
  template <class S, class T> static T f(const T* x) { return S(2) - x[0] * x[1] * x[2]; }
  template <class S, class T> static void eq(const T* x, T* h) { h[0] = x[0] + S(2) * x[1] + S(2) * x[2] - x[3]; }
};
struct HS42 : NoBounds, NoIneq {
  static constexpr int n = 4, me = 2, mi = 0;
  static constexpr double x0[] = {1, 1, 1, 1}, fstar = 13.85786437627;  // 28 - 10 sqrt(2)
  static constexpr const char* name = "HS42";
  template <class S, class T> static T f(const T* x) {
    return sq(x[0] - S(1)) + sq(x[1] - S(2)) + sq(x[2] - S(3)) + sq(x[3] - S(4));
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[0] - S(2);
    h[1] = x[2] * x[2] + x[3] * x[3] - S(2);
  }
};
struct HS43 : NoBounds, NoEq {
  static constexpr int n = 4, me = 0, mi = 3;
  static constexpr double x0[] = {0, 0, 0, 0}, fstar = -44;
  static constexpr const char* name = "HS43";
  template <class S, class T> static T f(const T* x) {
    return x[0] * x[0] + x[1] * x[1] + S(2) * x[2] * x[2] + x[3] * x[3] - S(5) * x[0] - S(5) * x[1] -
           S(21) * x[2] + S(7) * x[3];
  }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = S(8) - x[0] * x[0] - x[1] * x[1] - x[2] * x[2] - x[3] * x[3] - x[0] + x[1] - x[2] + x[3];
    g[1] = S(10) - x[0] * x[0] - S(2) * x[1] * x[1] - x[2] * x[2] - S(2) * x[3] * x[3] + x[0] + x[3];
    g[2] = S(5) - S(2) * x[0] * x[0] - x[1] * x[1] - x[2] * x[2] - S(2) * x[0] + x[1] + x[3];
  }
};
struct HS46 : NoBounds, NoIneq {
  static constexpr int n = 5, me = 2, mi = 0;
  static constexpr double x0[] = {0.7071067811865476, 1.75, 0.5, 2, 2}, fstar = 0;  // x1 = sqrt(2)/2
  static constexpr const char* name = "HS46";
  template <class S, class T> static T f(const T* x) {
    return sq(x[0] - x[1]) + sq(x[2] - S(1)) + sq(sq(x[3] - S(1))) +
           sq(x[4] - S(1)) * sq(x[4] - S(1)) * sq(x[4] - S(1));
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    using std::sin;
    h[0] = x[0] * x[0] * x[3] + sin(x[3] - x[4]) - S(1);
    h[1] = x[1] + sq(sq(x[2])) * x[3] * x[3] - S(2);
  }
};
struct HS47 : NoBounds, NoIneq {
  static constexpr int n = 5, me = 3, mi = 0;
  // x0 = (2, sqrt(2), -1, 2 - sqrt(2), 1/2)
  static constexpr double x0[] = {2, 1.4142135623730951, -1, 0.5857864376269049, 0.5}, fstar = 0;
  static constexpr const char* name = "HS47";
  template <class S, class T> static T f(const T* x) {
    const T d = x[1] - x[2];
    return sq(x[0] - x[1]) + d * d * d + sq(sq(x[2] - x[3])) + sq(sq(x[3] - x[4]));
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[0] + x[1] * x[1] + x[2] * x[2] * x[2] - S(3);
    h[1] = x[1] - x[2] * x[2] + x[3] - S(1);
    h[2] = x[0] * x[4] - S(1);
  }
};
struct HS48 : NoBounds, NoIneq {
  static constexpr int n = 5, me = 2, mi = 0;
  static constexpr double x0[] = {3, 5, -3, 2, -2}, fstar = 0;
  static constexpr const char* name = "HS48";
  template <class S, class T> static T f(const T* x) {
    return sq(x[0] - S(1)) + sq(x[1] - x[2]) + sq(x[3] - x[4]);
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[0] + x[1] + x[2] + x[3] + x[4] - S(5);
    h[1] = x[2] - S(2) * (x[3] + x[4]) + S(3);
  }
};
struct HS49 : NoBounds, NoIneq {
  static constexpr int n = 5, me = 2, mi = 0;
  static constexpr double x0[] = {10, 7, 2, -3, 0.8}, fstar = 0;
  static constexpr const char* name = "HS49";
  template <class S, class T> static T f(const T* x) {
    return sq(x[0] - x[1]) + sq(x[2] - S(1)) + sq(sq(x[3] - S(1))) +
           sq(x[4] - S(1)) * sq(x[4] - S(1)) * sq(x[4] - S(1));
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[0] + x[1] + x[2] + S(4) * x[3] - S(7);
    h[1] = x[2] + S(5) * x[4] - S(6);
  }
};
struct HS50 : NoBounds, NoIneq {
  static constexpr int n = 5, me = 3, mi = 0;
  static constexpr double x0[] = {35, -31, 11, 5, -5}, fstar = 0;
  static constexpr const char* name = "HS50";
  template <class S, class T> static T f(const T* x) {
    return sq(x[0] - x[1]) + sq(x[1] - x[2]) + sq(sq(x[2] - x[3])) + sq(x[3] - x[4]);
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[0] + S(2) * x[1] + S(3) * x[2] - S(6);
    h[1] = x[1] + S(2) * x[2] + S(3) * x[3] - S(6);
    h[2] = x[2] + S(2) * x[3] + S(3) * x[4] - S(6);
  }
};
struct HS51 : NoBounds, NoIneq {
  static constexpr int n = 5, me = 3, mi = 0;
  static constexpr double x0[] = {2.5, 0.5, 2, -1, 0.5}, fstar = 0;
  static constexpr const char* name = "HS51";
  template <class S, class T> static T f(const T* x) {
    return sq(x[0] - x[1]) + sq(x[1] + x[2] - S(2)) + sq(x[3] - S(1)) + sq(x[4] - S(1));
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[0] + S(3) * x[1] - S(4);
    h[1] = x[2] + x[3] - S(2) * x[4];
    h[2] = x[1] - x[4];
  }
};
struct HS52 : NoBounds, NoIneq {
  static constexpr int n = 5, me = 3, mi = 0;
  static constexpr double x0[] = {2, 2, 2, 2, 2}, fstar = 5.326647564470;  // 1859/349
  static constexpr const char* name = "HS52";
  template <class S, class T> static T f(const T* x) {
    return sq(S(4) * x[0] - x[1]) + sq(x[1] + x[2] - S(2)) + sq(x[3] - S(1)) + sq(x[4] - S(1));
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[0] + S(3) * x[1];
    h[1] = x[2] + x[3] - S(2) * x[4];
    h[2] = x[1] - x[4];
  }
};
struct HS53 : NoIneq {
  static constexpr int n = 5, me = 3, mi = 0;
  static constexpr double x0[] = {2, 2, 2, 2, 2}, fstar = 4.093023255814;  // 176/43
  static constexpr const char* name = "HS53";
  template <class S, class V> static void bounds(V& l, V& u) { l.setConstant(S(-10)); u.setConstant(S(10)); }
  template <class S, class T> static T f(const T* x) {
    return sq(x[0] - x[1]) + sq(x[1] + x[2] - S(2)) + sq(x[3] - S(1)) + sq(x[4] - S(1));
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[0] + S(3) * x[1];
    h[1] = x[2] + x[3] - S(2) * x[4];
    h[2] = x[1] - x[4];
  }
};
struct HS56 : NoBounds, NoIneq {
  static constexpr int n = 7, me = 4, mi = 0;
  // x0 = (1, 1, 1, a, a, a, b), a = asin(sqrt(1/4.2)), b = asin(sqrt(5/7.2))
  static constexpr double x0[] = {1, 1, 1, 0.509739678831507, 0.509739678831507, 0.509739678831507,
                                  0.9851107833377457};
  static constexpr double fstar = -3.456;
  static constexpr const char* name = "HS56";
  template <class S, class T> static T f(const T* x) { return -x[0] * x[1] * x[2]; }
  template <class S, class T> static void eq(const T* x, T* h) {
    using std::sin;
    h[0] = x[0] - S(4.2) * sq(sin(x[3]));
    h[1] = x[1] - S(4.2) * sq(sin(x[4]));
    h[2] = x[2] - S(4.2) * sq(sin(x[5]));
    h[3] = x[0] + S(2) * x[1] + S(2) * x[2] - S(7.2) * sq(sin(x[6]));
  }
};
struct HS60 : NoIneq {
  static constexpr int n = 3, me = 1, mi = 0;
  static constexpr double x0[] = {2, 2, 2}, fstar = 0.03256820025;
  static constexpr const char* name = "HS60";
  template <class S, class V> static void bounds(V& l, V& u) { l.setConstant(S(-10)); u.setConstant(S(10)); }
  template <class S, class T> static T f(const T* x) {
    return sq(x[0] - S(1)) + sq(x[0] - x[1]) + sq(sq(x[1] - x[2]));
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[0] * (S(1) + x[1] * x[1]) + sq(sq(x[2])) - S(4 + 3 * std::sqrt(2.0));
  }
};
struct HS61 : NoBounds, NoIneq {
  static constexpr int n = 3, me = 2, mi = 0;
  static constexpr double x0[] = {0, 0, 0}, fstar = -143.6461422;
  static constexpr const char* name = "HS61";
  template <class S, class T> static T f(const T* x) {
    return S(4) * x[0] * x[0] + S(2) * x[1] * x[1] + S(2) * x[2] * x[2] - S(33) * x[0] + S(16) * x[1] -
           S(24) * x[2];
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = S(3) * x[0] - S(2) * x[1] * x[1] - S(7);
    h[1] = S(4) * x[0] - x[2] * x[2] - S(11);
  }
};
struct HS63 : NoIneq {
  static constexpr int n = 3, me = 2, mi = 0;
  static constexpr double x0[] = {2, 2, 2}, fstar = 961.7151721;
  static constexpr const char* name = "HS63";
  template <class S, class V> static void bounds(V& l, V&) { l.setZero(); }
  template <class S, class T> static T f(const T* x) {
    return S(1000) - x[0] * x[0] - S(2) * x[1] * x[1] - x[2] * x[2] - x[0] * x[1] - x[0] * x[2];
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = S(8) * x[0] + S(14) * x[1] + S(7) * x[2] - S(56);
    h[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] - S(25);
  }
};
struct HS64 : NoEq {
  static constexpr int n = 3, me = 0, mi = 1;
  static constexpr double x0[] = {1, 1, 1}, fstar = 6299.842428;
  static constexpr const char* name = "HS64";
  template <class S, class V> static void bounds(V& l, V&) { l.setConstant(S(1e-5)); }
  template <class S, class T> static T f(const T* x) {
    return S(5) * x[0] + S(50000) / x[0] + S(20) * x[1] + S(72000) / x[1] + S(10) * x[2] + S(144000) / x[2];
  }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = S(1) - S(4) / x[0] - S(32) / x[1] - S(120) / x[2];
  }
};
struct HS65 : NoEq {
  static constexpr int n = 3, me = 0, mi = 1;
  static constexpr double x0[] = {-5, 5, 0}, fstar = 0.9535288567;
  static constexpr const char* name = "HS65";
  template <class S, class V> static void bounds(V& l, V& u) {
    l(0) = S(-4.5);
    l(1) = S(-4.5);
    l(2) = S(-5);
    u(0) = S(4.5);
    u(1) = S(4.5);
    u(2) = S(5);
  }
  template <class S, class T> static T f(const T* x) {
    return sq(x[0] - x[1]) + sq(x[0] + x[1] - S(10)) / S(9) + sq(x[2] - S(5));
  }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = S(48) - x[0] * x[0] - x[1] * x[1] - x[2] * x[2];
  }
};
struct HS66 : NoEq {
  static constexpr int n = 3, me = 0, mi = 2;
  static constexpr double x0[] = {0, 1.05, 2.9}, fstar = 0.5181632741;
  static constexpr const char* name = "HS66";
  template <class S, class V> static void bounds(V& l, V& u) {
    l.setZero();
    u(0) = S(100);
    u(1) = S(100);
    u(2) = S(10);
  }
  template <class S, class T> static T f(const T* x) { return S(0.2) * x[2] - S(0.8) * x[0]; }
  template <class S, class T> static void in(const T* x, T* g) {
    using std::exp;
    g[0] = x[1] - exp(x[0]);
    g[1] = x[2] - exp(x[1]);
  }
};
struct HS72 : NoEq {
  static constexpr int n = 4, me = 0, mi = 2;
  static constexpr double x0[] = {1, 1, 1, 1}, fstar = 727.67937;
  static constexpr const char* name = "HS72";
  template <class S, class V> static void bounds(V& l, V& u) {
    l.setConstant(S(0.001));
    for (int i = 0; i < 4; ++i) u(i) = S((4 - i) * 1e5);
  }
  template <class S, class T> static T f(const T* x) { return S(1) + x[0] + x[1] + x[2] + x[3]; }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = S(0.0401) - S(4) / x[0] - S(2.25) / x[1] - S(1) / x[2] - S(0.25) / x[3];
    g[1] = S(0.010085) - S(0.16) / x[0] - S(0.36) / x[1] - S(0.64) / x[2] - S(0.64) / x[3];
  }
};
struct HS76 : NoEq {
  static constexpr int n = 4, me = 0, mi = 3;
  static constexpr double x0[] = {0.5, 0.5, 0.5, 0.5}, fstar = -4.681818181818;  // -103/22
  static constexpr const char* name = "HS76";
  template <class S, class V> static void bounds(V& l, V&) { l.setZero(); }
  template <class S, class T> static T f(const T* x) {
    return x[0] * x[0] + S(0.5) * x[1] * x[1] + x[2] * x[2] + S(0.5) * x[3] * x[3] - x[0] * x[2] + x[2] * x[3] -
           x[0] - S(3) * x[1] + x[2] - x[3];
  }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = S(5) - x[0] - S(2) * x[1] - x[2] - x[3];
    g[1] = S(4) - S(3) * x[0] - x[1] - S(2) * x[2] + x[3];
    g[2] = x[1] + S(4) * x[2] - S(1.5);
  }
};
struct HS80 : NoIneq {
  static constexpr int n = 5, me = 3, mi = 0;
  static constexpr double x0[] = {-2, 2, 2, -1, -1}, fstar = 0.0539498478;
  static constexpr const char* name = "HS80";
  template <class S, class V> static void bounds(V& l, V& u) {
    for (int i = 0; i < 5; ++i) {
      l(i) = S(i < 2 ? -2.3 : -3.2);
      u(i) = S(i < 2 ? 2.3 : 3.2);
    }
  }
  template <class S, class T> static T f(const T* x) {
    using std::exp;
    return exp(x[0] * x[1] * x[2] * x[3] * x[4]);
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] + x[4] * x[4] - S(10);
    h[1] = x[1] * x[2] - S(5) * x[3] * x[4];
    h[2] = x[0] * x[0] * x[0] + x[1] * x[1] * x[1] + S(1);
  }
};
struct HS81 : NoIneq {
  static constexpr int n = 5, me = 3, mi = 0;
  static constexpr double x0[] = {-2, 2, 2, -1, -1}, fstar = 0.0539498478;
  static constexpr const char* name = "HS81";
  template <class S, class V> static void bounds(V& l, V& u) {
    for (int i = 0; i < 5; ++i) {
      l(i) = S(i < 2 ? -2.3 : -3.2);
      u(i) = S(i < 2 ? 2.3 : 3.2);
    }
  }
  template <class S, class T> static T f(const T* x) {
    using std::exp;
    return exp(x[0] * x[1] * x[2] * x[3] * x[4]) -
           S(0.5) * sq(x[0] * x[0] * x[0] + x[1] * x[1] * x[1] + S(1));
  }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] + x[4] * x[4] - S(10);
    h[1] = x[1] * x[2] - S(5) * x[3] * x[4];
    h[2] = x[0] * x[0] * x[0] + x[1] * x[1] * x[1] + S(1);
  }
};
struct HS83 : NoEq {
  static constexpr int n = 5, me = 0, mi = 6;
  // f* to more digits than the 1981 book: CEC 2006 G04 (Liang et al. 2006, the same problem).
  static constexpr double x0[] = {78, 33, 27, 27, 27}, fstar = -30665.53867178333;
  static constexpr const char* name = "HS83";
  template <class S, class V> static void bounds(V& l, V& u) {
    l(0) = S(78);
    l(1) = S(33);
    u(0) = S(102);
    for (int i = 2; i < 5; ++i) l(i) = S(27);
    for (int i = 1; i < 5; ++i) u(i) = S(45);
  }
  template <class S, class T> static T f(const T* x) {
    return S(5.3578547) * x[2] * x[2] + S(0.8356891) * x[0] * x[4] + S(37.293239) * x[0] - S(40792.141);
  }
  template <class S, class T> static void in(const T* x, T* g) {
    const T u = S(85.334407) + S(0.0056858) * x[1] * x[4] + S(0.0006262) * x[0] * x[3] - S(0.0022053) * x[2] * x[4];
    const T v = S(80.51249) + S(0.0071317) * x[1] * x[4] + S(0.0029955) * x[0] * x[1] + S(0.0021813) * x[2] * x[2];
    const T w = S(9.300961) + S(0.0047026) * x[2] * x[4] + S(0.0012547) * x[0] * x[2] + S(0.0019085) * x[2] * x[3];
    g[0] = S(92) - u;
    g[1] = u;
    g[2] = S(110) - v;
    g[3] = v - S(90);
    g[4] = S(25) - w;
    g[5] = w - S(20);
  }
};
struct HS106 : NoEq {
  static constexpr int n = 8, me = 0, mi = 6;
  // f* from CEC 2006 G10 (Liang et al. 2006, the same problem); the 1981 book's 7049.330923 is 1.2e-5 high.
  static constexpr double x0[] = {5000, 5000, 5000, 200, 350, 150, 225, 425}, fstar = 7049.24802052867;
  static constexpr const char* name = "HS106";
  template <class S, class V> static void bounds(V& l, V& u) {
    l(0) = S(100);
    l(1) = S(1000);
    l(2) = S(1000);
    for (int i = 0; i < 3; ++i) u(i) = S(10000);
    for (int i = 3; i < 8; ++i) {
      l(i) = S(10);
      u(i) = S(1000);
    }
  }
  template <class S, class T> static T f(const T* x) { return x[0] + x[1] + x[2]; }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = S(1) - S(0.0025) * (x[3] + x[5]);
    g[1] = S(1) - S(0.0025) * (x[4] + x[6] - x[3]);
    g[2] = S(1) - S(0.01) * (x[7] - x[4]);
    g[3] = x[0] * x[5] - S(833.33252) * x[3] - S(100) * x[0] + S(83333.333);
    g[4] = x[1] * x[6] - S(1250) * x[4] - x[1] * x[3] + S(1250) * x[3];
    g[5] = x[2] * x[7] - S(1250000) - x[2] * x[4] + S(2500) * x[4];
  }
};
struct HS113 : NoBounds, NoEq {
  static constexpr int n = 10, me = 0, mi = 8;
  // f* to more digits than the 1981 book: CEC 2006 G07 (Liang et al. 2006, the same problem).
  static constexpr double x0[] = {2, 3, 5, 5, 1, 2, 7, 3, 6, 10}, fstar = 24.30620906818;
  static constexpr const char* name = "HS113";
  template <class S, class T> static T f(const T* x) {
    return x[0] * x[0] + x[1] * x[1] + x[0] * x[1] - S(14) * x[0] - S(16) * x[1] + sq(x[2] - S(10)) +
           S(4) * sq(x[3] - S(5)) + sq(x[4] - S(3)) + S(2) * sq(x[5] - S(1)) + S(5) * x[6] * x[6] +
           S(7) * sq(x[7] - S(11)) + S(2) * sq(x[8] - S(10)) + sq(x[9] - S(7)) + S(45);
  }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = S(105) - S(4) * x[0] - S(5) * x[1] + S(3) * x[6] - S(9) * x[7];
    g[1] = -S(10) * x[0] + S(8) * x[1] + S(17) * x[6] - S(2) * x[7];
    g[2] = S(8) * x[0] - S(2) * x[1] - S(5) * x[8] + S(2) * x[9] + S(12);
    g[3] = -S(3) * sq(x[0] - S(2)) - S(4) * sq(x[1] - S(3)) - S(2) * x[2] * x[2] + S(7) * x[3] + S(120);
    g[4] = -S(5) * x[0] * x[0] - S(8) * x[1] - sq(x[2] - S(6)) + S(2) * x[3] + S(40);
    g[5] = -S(0.5) * sq(x[0] - S(8)) - S(2) * sq(x[1] - S(4)) - S(3) * x[4] * x[4] + x[5] + S(30);
    g[6] = -x[0] * x[0] - S(2) * sq(x[1] - S(2)) + S(2) * x[0] * x[1] - S(14) * x[4] + S(6) * x[5];
    g[7] = S(3) * x[0] - S(6) * x[1] - S(12) * sq(x[8] - S(8)) + S(7) * x[9];
  }
};
struct HS118 : NoEq {
  static constexpr int n = 15, me = 0, mi = 29;
  static constexpr double x0[] = {20, 55, 15, 20, 60, 20, 20, 60, 20, 20, 60, 20, 20, 60, 20};
  static constexpr double fstar = 664.82045;
  static constexpr const char* name = "HS118";
  template <class S, class V> static void bounds(V& l, V& u) {
    l(0) = S(8);
    l(1) = S(43);
    l(2) = S(3);
    u(0) = S(21);
    u(1) = S(57);
    u(2) = S(16);
    for (int k = 1; k < 5; ++k) {
      l(3 * k) = S(0);
      l(3 * k + 1) = S(0);
      l(3 * k + 2) = S(0);
      u(3 * k) = S(90);
      u(3 * k + 1) = S(120);
      u(3 * k + 2) = S(60);
    }
  }
  template <class S, class T> static T f(const T* x) {
    T f = T(S(0));
    for (int k = 0; k < 5; ++k)
      f = f + S(2.3) * x[3 * k] + S(0.0001) * x[3 * k] * x[3 * k] + S(1.7) * x[3 * k + 1] +
          S(0.0001) * x[3 * k + 1] * x[3 * k + 1] + S(2.2) * x[3 * k + 2] +
          S(0.00015) * x[3 * k + 2] * x[3 * k + 2];
    return f;
  }
  template <class S, class T> static void in(const T* x, T* g) {
    // Ramping: -7 <= x(3j+i) - x(3(j-1)+i) <= 6, 7, 6 for i = 1, 2, 3 (j = 1..4), each as two rows.
    const double up[3] = {6, 7, 6};
    int r = 0;
    for (int j = 1; j < 5; ++j)
      for (int i = 0; i < 3; ++i) {
        const T d = x[3 * j + i] - x[3 * (j - 1) + i];
        g[r++] = d + S(7);
        g[r++] = S(up[i]) - d;
      }
    // Demand in each period.
    const double demand[5] = {60, 50, 70, 85, 100};
    for (int k = 0; k < 5; ++k) g[r++] = x[3 * k] + x[3 * k + 1] + x[3 * k + 2] - S(demand[k]);
  }
};

using ListB1 = std::tuple<HS33, HS34, HS35, HS36, HS37, HS38, HS41, HS42, HS43, HS46, HS47, HS48, HS49, HS50,
                          HS51, HS52>;
using ListB2 = std::tuple<HS53, HS56, HS60, HS61, HS63, HS64, HS65, HS66, HS72, HS76, HS80, HS81, HS83, HS106,
                          HS113, HS118>;
using ListB = decltype(std::tuple_cat(std::declval<ListB1>(), std::declval<ListB2>()));

}  // namespace hs
