// Shared helpers of the QP tests: data path, capacities, an independent KKT checker.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

#include "fmp/qp.hpp"

namespace fmp::test {

// The Maros-Meszaros QP files, kept in the repository (tests/data/README.md).
inline std::string qp_dir() { return std::string(FMP_SOURCE_DIR) + "/tests/data/qp"; }

// KKT residuals of a QP result, computed from the problem data only (OSQP sign convention:
// Hx + g + A_eq'y_eq + C'y_in + y_bound = 0, y <= 0 on active lower sides, >= 0 on upper).
struct Kkt {
  double stationarity = 0, primal = 0, dual = 0, complementarity = 0;
};

template <typename Scalar, int NV, int NE, int NI>
Kkt kkt(const QpProblem<Scalar, NV, NE, NI>& p, const QpResult<Scalar, NV, NE, NI>& r) {
  Kkt k;
  const int n = p.n;
  for (int i = 0; i < n; ++i) {
    double s = double(p.g(i)) + double(r.y_bound(i));
    for (int j = 0; j < n; ++j) s += double(p.H(i, j)) * double(r.x(j));
    for (int e = 0; e < p.ne; ++e) s += double(p.A_eq(e, i)) * double(r.y_eq(e));
    for (int c = 0; c < p.ni; ++c) s += double(p.C(c, i)) * double(r.y_in(c));
    k.stationarity = std::max(k.stationarity, std::abs(s));
  }
  auto side = [&](double val, double lo, double hi, double y) {
    k.primal = std::max({k.primal, lo - val, val - hi});
    // y < 0 needs the lower side active; y > 0 the upper side.
    if (y < 0) {
      k.dual = std::max(k.dual, std::isfinite(lo) ? 0.0 : -y);
      if (std::isfinite(lo)) k.complementarity = std::max(k.complementarity, std::abs(y * (val - lo)));
    } else if (y > 0) {
      k.dual = std::max(k.dual, std::isfinite(hi) ? 0.0 : y);
      if (std::isfinite(hi)) k.complementarity = std::max(k.complementarity, std::abs(y * (hi - val)));
    }
  };
  for (int e = 0; e < p.ne; ++e) {
    double ax = 0;
    for (int j = 0; j < n; ++j) ax += double(p.A_eq(e, j)) * double(r.x(j));
    k.primal = std::max(k.primal, std::abs(ax - double(p.b_eq(e))));
  }
  for (int c = 0; c < p.ni; ++c) {
    double ax = 0;
    for (int j = 0; j < n; ++j) ax += double(p.C(c, j)) * double(r.x(j));
    side(ax, double(p.l(c)), double(p.u(c)), double(r.y_in(c)));
  }
  for (int j = 0; j < n; ++j) side(double(r.x(j)), double(p.xl(j)), double(p.xu(j)), double(r.y_bound(j)));
  return k;
}

}  // namespace fmp::test
