// Hock-Schittkowski problems, extension a (see hs_problems.hpp for the format and sources).
#pragma once
#include <tuple>

#include "hs_problems.hpp"

namespace hs {

struct HS1 : NoEq, NoIneq {
  static constexpr int n = 2, me = 0, mi = 0;
  static constexpr double x0[] = {-2, 1}, fstar = 0;
  static constexpr const char* name = "HS1";
  template <class S, class V> static void bounds(V& l, V&) { l(1) = S(-1.5); }
  template <class S, class T> static T f(const T* x) { return S(100) * sq(x[1] - x[0] * x[0]) + sq(S(1) - x[0]); }
};
struct HS3 : NoEq, NoIneq {
  static constexpr int n = 2, me = 0, mi = 0;
  static constexpr double x0[] = {10, 1}, fstar = 0;
  static constexpr const char* name = "HS3";
  template <class S, class V> static void bounds(V& l, V&) { l(1) = S(0); }
  template <class S, class T> static T f(const T* x) { return x[1] + S(1e-5) * sq(x[1] - x[0]); }
};
struct HS4 : NoEq, NoIneq {
  static constexpr int n = 2, me = 0, mi = 0;
  static constexpr double x0[] = {1.125, 0.125}, fstar = 8.0 / 3.0;
  static constexpr const char* name = "HS4";
  template <class S, class V> static void bounds(V& l, V&) { l(0) = S(1); l(1) = S(0); }
  template <class S, class T> static T f(const T* x) { return (x[0] + S(1)) * sq(x[0] + S(1)) / S(3) + x[1]; }
};
struct HS5 : NoEq, NoIneq {
  static constexpr int n = 2, me = 0, mi = 0;
  // f* = -sqrt(3)/2 - pi/3 (the book's closed form)
  static constexpr double x0[] = {0, 0}, fstar = -1.913222954981;
  static constexpr const char* name = "HS5";
  template <class S, class V> static void bounds(V& l, V& u) {
    l(0) = S(-1.5); u(0) = S(4);
    l(1) = S(-3); u(1) = S(3);
  }
  template <class S, class T> static T f(const T* x) {
    using std::sin;
    return sin(x[0] + x[1]) + sq(x[0] - x[1]) - S(1.5) * x[0] + S(2.5) * x[1] + S(1);
  }
};
struct HS10 : NoBounds, NoEq {
  static constexpr int n = 2, me = 0, mi = 1;
  static constexpr double x0[] = {-10, 10}, fstar = -1;
  static constexpr const char* name = "HS10";
  template <class S, class T> static T f(const T* x) { return x[0] - x[1]; }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = S(-3) * x[0] * x[0] + S(2) * x[0] * x[1] - x[1] * x[1] + S(1);
  }
};
struct HS11 : NoBounds, NoEq {
  static constexpr int n = 2, me = 0, mi = 1;
  // the book's -8.498464223 to more digits: min (x1-5)^2 + x1^4 - 25 solved in x1 (x2 = x1^2)
  static constexpr double x0[] = {4.9, 0.1}, fstar = -8.498464223155;
  static constexpr const char* name = "HS11";
  template <class S, class T> static T f(const T* x) { return sq(x[0] - S(5)) + x[1] * x[1] - S(25); }
  template <class S, class T> static void in(const T* x, T* g) { g[0] = x[1] - x[0] * x[0]; }
};
struct HS12 : NoBounds, NoEq {
  static constexpr int n = 2, me = 0, mi = 1;
  static constexpr double x0[] = {0, 0}, fstar = -30;
  static constexpr const char* name = "HS12";
  template <class S, class T> static T f(const T* x) {
    return S(0.5) * x[0] * x[0] + x[1] * x[1] - x[0] * x[1] - S(7) * x[0] - S(7) * x[1];
  }
  template <class S, class T> static void in(const T* x, T* g) { g[0] = S(25) - S(4) * x[0] * x[0] - x[1] * x[1]; }
};
struct HS15 : NoEq {
  static constexpr int n = 2, me = 0, mi = 2;
  static constexpr double x0[] = {-2, 1}, fstar = 306.5;
  static constexpr const char* name = "HS15";
  template <class S, class V> static void bounds(V&, V& u) { u(0) = S(0.5); }
  template <class S, class T> static T f(const T* x) { return S(100) * sq(x[1] - x[0] * x[0]) + sq(S(1) - x[0]); }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = x[0] * x[1] - S(1);
    g[1] = x[0] + x[1] * x[1];
  }
};
struct HS16 : NoEq {
  static constexpr int n = 2, me = 0, mi = 2;
  static constexpr double x0[] = {-2, 1}, fstar = 0.25;
  static constexpr const char* name = "HS16";
  template <class S, class V> static void bounds(V& l, V& u) {
    l(0) = S(-0.5); u(0) = S(0.5);
    u(1) = S(1);
  }
  template <class S, class T> static T f(const T* x) { return S(100) * sq(x[1] - x[0] * x[0]) + sq(S(1) - x[0]); }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = x[0] + x[1] * x[1];
    g[1] = x[0] * x[0] + x[1];
  }
};
struct HS17 : NoEq {
  static constexpr int n = 2, me = 0, mi = 2;
  static constexpr double x0[] = {-2, 1}, fstar = 1;
  static constexpr const char* name = "HS17";
  template <class S, class V> static void bounds(V& l, V& u) {
    l(0) = S(-0.5); u(0) = S(0.5);
    u(1) = S(1);
  }
  template <class S, class T> static T f(const T* x) { return S(100) * sq(x[1] - x[0] * x[0]) + sq(S(1) - x[0]); }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = x[1] * x[1] - x[0];
    g[1] = x[0] * x[0] - x[1];
  }
};
struct HS18 : NoEq {
  static constexpr int n = 2, me = 0, mi = 2;
  static constexpr double x0[] = {2, 2}, fstar = 5;
  static constexpr const char* name = "HS18";
  template <class S, class V> static void bounds(V& l, V& u) {
    l(0) = S(2); u(0) = S(50);
    l(1) = S(0); u(1) = S(50);
  }
  template <class S, class T> static T f(const T* x) { return S(0.01) * x[0] * x[0] + x[1] * x[1]; }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = x[0] * x[1] - S(25);
    g[1] = x[0] * x[0] + x[1] * x[1] - S(25);
  }
};
struct HS19 : NoEq {
  static constexpr int n = 2, me = 0, mi = 2;
  // f* evaluated at the book's x* = (14.095, 5 - sqrt(17.280975)) (the book rounds it)
  static constexpr double x0[] = {20.1, 5.84}, fstar = -6961.81387558;
  static constexpr const char* name = "HS19";
  template <class S, class V> static void bounds(V& l, V& u) {
    l(0) = S(13); u(0) = S(100);
    l(1) = S(0); u(1) = S(100);
  }
  template <class S, class T> static T f(const T* x) {
    return (x[0] - S(10)) * sq(x[0] - S(10)) + (x[1] - S(20)) * sq(x[1] - S(20));
  }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = sq(x[0] - S(5)) + sq(x[1] - S(5)) - S(100);
    g[1] = S(82.81) - sq(x[1] - S(5)) - sq(x[0] - S(6));
  }
};
struct HS21 : NoEq {
  static constexpr int n = 2, me = 0, mi = 1;
  static constexpr double x0[] = {-1, -1}, fstar = -99.96;
  static constexpr const char* name = "HS21";
  template <class S, class V> static void bounds(V& l, V& u) {
    l(0) = S(2); u(0) = S(50);
    l(1) = S(-50); u(1) = S(50);
  }
  template <class S, class T> static T f(const T* x) { return S(0.01) * x[0] * x[0] + x[1] * x[1] - S(100); }
  template <class S, class T> static void in(const T* x, T* g) { g[0] = S(10) * x[0] - x[1] - S(10); }
};
struct HS22 : NoBounds, NoEq {
  static constexpr int n = 2, me = 0, mi = 2;
  static constexpr double x0[] = {2, 2}, fstar = 1;
  static constexpr const char* name = "HS22";
  template <class S, class T> static T f(const T* x) { return sq(x[0] - S(2)) + sq(x[1] - S(1)); }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = S(2) - x[0] - x[1];
    g[1] = x[1] - x[0] * x[0];
  }
};
struct HS23 : NoEq {
  static constexpr int n = 2, me = 0, mi = 5;
  static constexpr double x0[] = {3, 1}, fstar = 2;
  static constexpr const char* name = "HS23";
  template <class S, class V> static void bounds(V& l, V& u) { l.setConstant(S(-50)); u.setConstant(S(50)); }
  template <class S, class T> static T f(const T* x) { return x[0] * x[0] + x[1] * x[1]; }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = x[0] + x[1] - S(1);
    g[1] = x[0] * x[0] + x[1] * x[1] - S(1);
    g[2] = S(9) * x[0] * x[0] + x[1] * x[1] - S(9);
    g[3] = x[0] * x[0] - x[1];
    g[4] = x[1] * x[1] - x[0];
  }
};
struct HS24 : NoEq {
  static constexpr int n = 2, me = 0, mi = 3;
  static constexpr double x0[] = {1, 0.5}, fstar = -1;
  static constexpr const char* name = "HS24";
  template <class S, class V> static void bounds(V& l, V&) { l.setZero(); }
  template <class S, class T> static T f(const T* x) {
    return (sq(x[0] - S(3)) - S(9)) * x[1] * x[1] * x[1] / S(27 * std::sqrt(3.0));
  }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = x[0] / S(std::sqrt(3.0)) - x[1];
    g[1] = x[0] + S(std::sqrt(3.0)) * x[1];
    g[2] = S(6) - x[0] - S(std::sqrt(3.0)) * x[1];
  }
};
struct HS26 : NoBounds, NoIneq {
  static constexpr int n = 3, me = 1, mi = 0;
  static constexpr double x0[] = {-2.6, 2, 2}, fstar = 0;
  static constexpr const char* name = "HS26";
  template <class S, class T> static T f(const T* x) { return sq(x[0] - x[1]) + sq(sq(x[1] - x[2])); }
  template <class S, class T> static void eq(const T* x, T* h) {
    h[0] = (S(1) + x[1] * x[1]) * x[0] + sq(sq(x[2])) - S(3);
  }
};
struct HS27 : NoBounds, NoIneq {
  static constexpr int n = 3, me = 1, mi = 0;
  static constexpr double x0[] = {2, 2, 2}, fstar = 0.04;
  static constexpr const char* name = "HS27";
  template <class S, class T> static T f(const T* x) { return S(0.01) * sq(x[0] - S(1)) + sq(x[1] - x[0] * x[0]); }
  template <class S, class T> static void eq(const T* x, T* h) { h[0] = x[0] + x[2] * x[2] + S(1); }
};
struct HS28 : NoBounds, NoIneq {
  static constexpr int n = 3, me = 1, mi = 0;
  static constexpr double x0[] = {-4, 1, 1}, fstar = 0;
  static constexpr const char* name = "HS28";
  template <class S, class T> static T f(const T* x) { return sq(x[0] + x[1]) + sq(x[1] + x[2]); }
  template <class S, class T> static void eq(const T* x, T* h) { h[0] = x[0] + S(2) * x[1] + S(3) * x[2] - S(1); }
};
struct HS29 : NoBounds, NoEq {
  static constexpr int n = 3, me = 0, mi = 1;
  // f* = -16 sqrt(2) (the book's closed form)
  static constexpr double x0[] = {1, 1, 1}, fstar = -22.62741699797;
  static constexpr const char* name = "HS29";
  template <class S, class T> static T f(const T* x) { return -x[0] * x[1] * x[2]; }
  template <class S, class T> static void in(const T* x, T* g) {
    g[0] = S(48) - x[0] * x[0] - S(2) * x[1] * x[1] - S(4) * x[2] * x[2];
  }
};
struct HS30 : NoEq {
  static constexpr int n = 3, me = 0, mi = 1;
  static constexpr double x0[] = {1, 1, 1}, fstar = 1;
  static constexpr const char* name = "HS30";
  template <class S, class V> static void bounds(V& l, V& u) {
    l(0) = S(1); u(0) = S(10);
    l(1) = S(-10); u(1) = S(10);
    l(2) = S(-10); u(2) = S(10);
  }
  template <class S, class T> static T f(const T* x) { return x[0] * x[0] + x[1] * x[1] + x[2] * x[2]; }
  template <class S, class T> static void in(const T* x, T* g) { g[0] = x[0] * x[0] + x[1] * x[1] - S(1); }
};
struct HS31 : NoEq {
  static constexpr int n = 3, me = 0, mi = 1;
  static constexpr double x0[] = {1, 1, 1}, fstar = 6;
  static constexpr const char* name = "HS31";
  template <class S, class V> static void bounds(V& l, V& u) {
    l(0) = S(-10); u(0) = S(10);
    l(1) = S(1); u(1) = S(10);
    l(2) = S(-10); u(2) = S(1);
  }
  template <class S, class T> static T f(const T* x) { return S(9) * x[0] * x[0] + x[1] * x[1] + S(9) * x[2] * x[2]; }
  template <class S, class T> static void in(const T* x, T* g) { g[0] = x[0] * x[1] - S(1); }
};
struct HS116 : NoEq {
  static constexpr int n = 13, me = 0, mi = 15;
  static constexpr double x0[] = {0.5, 0.8, 0.9, 0.1, 0.14, 0.5, 489, 80, 650, 450, 150, 150, 150};
  // f*: the KKT value from x0 by Ipopt (no bound relaxation, tol 1e-13), also listed elsewhere as
  // 97.5875096; the book's 97.5884089805 is 9.2e-6 (relative) above it, at a non-stationary x*
  static constexpr double fstar = 97.58750955807;
  static constexpr const char* name = "HS116";
  template <class S, class V> static void bounds(V& l, V& u) {
    const double lo[13] = {0.1, 0.1, 0.1, 0.0001, 0.1, 0.1, 0.1, 0.1, 500, 0.1, 1, 0.0001, 0.0001};
    const double hi[13] = {1, 1, 1, 0.1, 0.9, 0.9, 1000, 1000, 1000, 500, 150, 150, 150};
    for (int i = 0; i < 13; ++i) {
      l(i) = S(lo[i]);
      u(i) = S(hi[i]);
    }
  }
  template <class S, class T> static T f(const T* x) { return x[10] + x[11] + x[12]; }
  template <class S, class T> static void in(const T* x, T* g) {
    const S a = S(0.002), b = S(1.262626), c = S(1.231059), d = S(0.03475), e = S(0.975), k = S(0.00975);
    g[0] = x[2] - x[1];
    g[1] = x[1] - x[0];
    g[2] = S(1) - a * x[6] + a * x[7];
    g[3] = x[10] + x[11] + x[12] - S(50);
    g[4] = S(250) - x[10] - x[11] - x[12];
    g[5] = x[12] - b * x[9] + c * x[2] * x[9];
    g[6] = x[4] - d * x[1] - e * x[1] * x[4] + k * x[1] * x[1];
    g[7] = x[5] - d * x[2] - e * x[2] * x[5] + k * x[2] * x[2];
    g[8] = x[3] - d * x[0] - e * x[0] * x[3] + k * x[0] * x[0];
    g[9] = x[11] - b * x[8] + c * x[1] * x[8];
    g[10] = x[10] - b * x[7] + c * x[0] * x[7];
    g[11] = x[4] * x[6] - x[0] * x[7] - x[3] * x[6] + x[3] * x[7];
    g[12] = S(1) - a * (x[1] * x[8] + x[4] * x[7] - x[0] * x[7] - x[5] * x[8]) - x[4] - x[5];
    g[13] = x[1] * x[8] - x[2] * x[9] - x[5] * x[8] - S(500) * x[1] + S(500) * x[5] + x[1] * x[9];
    g[14] = x[1] - S(0.9) - a * (x[1] * x[9] - x[2] * x[9]);
  }
};

using ListA = std::tuple<HS1, HS3, HS4, HS5, HS10, HS11, HS12, HS15, HS16, HS17, HS18, HS19, HS21,
                         HS22, HS23, HS24, HS26, HS27, HS28, HS29, HS30, HS31, HS116>;

}  // namespace hs
