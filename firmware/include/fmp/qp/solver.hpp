// Dense convex QP solver in fixed memory: Goldfarb-Idnani dual active set method with
// proximal-point outer iterations for semidefinite Hessians.
//
// Why Goldfarb-Idnani (GI):
//  - It starts from the unconstrained minimiser (no phase 1) and keeps dual feasibility,
//    adding the most violated constraint each step; the dual objective increases
//    monotonically, so there is no cycling in exact arithmetic and infeasibility is
//    detected naturally (a violated constraint that is a non-negative combination of the
//    active ones gives a dual ray: Status::infeasible).
//  - All work is O(n^2) updates of the factors J = L^{-T} Q and R (Givens rotations), so
//    re-solves from a warm active set cost O(n^2 q) and no O(n^3) refactorisation.
//  - Fixed storage: at most n constraints are active, so J and R are n x n.
//  - Two-sided rows l <= Cx <= u and bounds are handled as rows with two sides; at most one
//    side is ever active. Rows are normalised to unit length, which makes the violation and
//    linear-dependence tests scale invariant. Equalities are added first and never dropped;
//    linearly dependent equalities are skipped (and proven inconsistent if violated).
//
// Semidefinite H: GI needs G positive definite. When the Cholesky factorisation of H shows
// a pivot below pd_tol * max|H_ii|, the solver runs proximal-point iterations
//    x_{k+1} = argmin 1/2 x'Hx + g'x + rho/2 |x - x_k|^2  s.t. constraints,
// each a GI solve with the same G = H + rho I (factored once) warm started from the previous
// active set (only g0 = g - rho x_k changes, so x and the multipliers are recomputed from the
// factors in O(n^2 q)). The stationarity residual of the original QP is rho (x_k - x_{k+1});
// iterations stop when it is below opt_tol * max(1, |g|, |Hx|). For polyhedral problems the
// proximal point method terminates finitely; an iteration cap bounds the work regardless.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "fmp/qp/problem.hpp"
#include "fmp/qp/result.hpp"
#include "fmp/qp/settings.hpp"
#include "fmp/qp/workspace.hpp"
#include "fmp/status.hpp"

namespace fmp {

template <typename Scalar, int NV, int NE, int NI>
class QpSolver {
 public:
  using Problem = QpProblem<Scalar, NV, NE, NI>;
  using Settings = QpSettings<Scalar>;
  using Workspace = QpWorkspace<Scalar, NV, NE, NI>;
  using Result = QpResult<Scalar, NV, NE, NI>;
  using ActiveSet = QpActiveSet<NV, NI>;
  static constexpr int NC = Workspace::NC;

  // ---- object API (settings + workspace held by value) ----
  Status setup(const Problem& p, const Settings& s) {
    settings_ = s;
    return setup(ws_, p, s);
  }
  // New problem data (same capacities), same settings. Refactors H.
  Status update(const Problem& p) { return setup(ws_, p, settings_); }
  Status solve(Result& res) { return solve(ws_, settings_, res, nullptr); }
  // Warm start: the given active set (e.g. a previous Result::active) is tried first.
  Status solve(Result& res, const ActiveSet& warm) { return solve(ws_, settings_, res, &warm); }
  const Workspace& workspace() const { return ws_; }
  const Settings& settings() const { return settings_; }

  // ---- free API on an external workspace ----
  static Status setup(Workspace& w, const Problem& p, const Settings& s) {
    return setup_from(w, QpProblemView<Scalar, NV, NE, NI>{p}, s);
  }
  // The same from any problem source with QpProblemView's accessors (fmp/qp/problem.hpp).
  template <class Source>
  static Status setup_from(Workspace& w, const Source& p, const Settings& s) {
    w.ready = false;
    if (validate(s) != Status::solved) return Status::bad_settings;
    const int n = p.n(), ne = p.ne(), ni = p.ni();
    if (n < 1 || ne < 0 || ni < 0) return Status::bad_input;
    if (n > NV || ne > NE || ni > NI) return Status::capacity_exceeded;
    const Scalar inf = std::numeric_limits<Scalar>::infinity();
    // Lower triangle (with the diagonal) of H into HLt; the upper triangle is only compared.
    Scalar hmax = Scalar(0);
    for (int i = 0; i < n; ++i) {
      const Scalar gi = p.g(i);
      if (!std::isfinite(gi)) return Status::bad_input;
      w.g(i) = gi;
      for (int j = 0; j <= i; ++j) {
        const Scalar hij = p.H(i, j);
        if (!std::isfinite(hij)) return Status::bad_input;
        w.HLt(i, j) = hij;
        hmax = std::max(hmax, std::abs(hij));
      }
    }
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const Scalar hji = p.H(i, j);  // upper triangle
        if (!std::isfinite(hji)) return Status::bad_input;
        if (std::abs(hji - w.HLt(j, i)) > Scalar(1000) * eps() * std::max(Scalar(1), std::max(hmax, std::abs(hji))))
          return Status::bad_input;  // not symmetric
        w.HLt(j, i) = Scalar(0.5) * (w.HLt(j, i) + hji);
      }
    w.n = n;
    w.ne = ne;
    w.ni = ni;
    w.nc = ne + ni + n;
    w.trivially_infeasible = false;
    for (int i = 0; i < ne; ++i) {
      const Scalar b = p.b_eq(i);
      if (!std::isfinite(b)) return Status::bad_input;
      for (int j = 0; j < n; ++j) {
        const Scalar a = p.A_eq(i, j);
        if (!std::isfinite(a)) return Status::bad_input;
        w.A(i, j) = a;
      }
      w.lo(i) = b;
      w.hi(i) = b;
    }
    for (int i = 0; i < ni; ++i) {
      const int r = ne + i;
      const Scalar lo = p.l(i), hi = p.u(i);
      if (!bound_ok(lo, hi)) return Status::bad_input;
      for (int j = 0; j < n; ++j) {
        const Scalar a = p.C(i, j);
        if (!std::isfinite(a)) return Status::bad_input;
        w.A(r, j) = a;
      }
      w.lo(r) = lo;
      w.hi(r) = hi;
    }
    for (int j = 0; j < n; ++j) {  // bounds: unit rows, already normalised
      const int r = ne + ni + j;
      const Scalar lo = p.xl(j), hi = p.xu(j);
      if (!bound_ok(lo, hi)) return Status::bad_input;
      w.lo(r) = lo;
      w.hi(r) = hi;
      if (lo > hi) w.trivially_infeasible = true;
    }
    for (int r = 0; r < ne + ni; ++r) {
      if (w.lo(r) > w.hi(r)) w.trivially_infeasible = true;
      Scalar nrm = Scalar(0);
      for (int j = 0; j < n; ++j) nrm += w.A(r, j) * w.A(r, j);
      nrm = std::sqrt(nrm);
      if (nrm == Scalar(0)) {  // 0 row: l <= 0 <= u or infeasible; never a candidate
        if (w.lo(r) > Scalar(0) || w.hi(r) < Scalar(0)) w.trivially_infeasible = true;
        w.lo(r) = -inf;
        w.hi(r) = inf;
        w.scale(r) = Scalar(1);
        continue;
      }
      w.scale(r) = nrm;
      for (int j = 0; j < n; ++j) w.A(r, j) /= nrm;
      w.lo(r) /= nrm;
      w.hi(r) /= nrm;
    }
    // Positive definite? Otherwise proximal iterations with G = H + rho I.
    const Scalar dmax = std::max(max_diag(w), std::numeric_limits<Scalar>::min());
    const int kd = trailing_diagonal_start(w);
    if (s.prox_rho > Scalar(0)) {
      w.rho = s.prox_rho;
    } else {
      w.rho = Scalar(0);
      if (!cholesky(w, Scalar(0), s.pd_tol * dmax, kd)) w.rho = std::sqrt(eps()) * std::max(Scalar(1), dmax);
    }
    if (w.rho > Scalar(0) && !cholesky(w, w.rho, Scalar(0), kd)) return Status::bad_input;  // not convex
    // L^{-T}, the starting J, into the strict upper triangle of HLt and Linv_diag (L is in
    // J, scratch). Rows kd.. of L are diagonal, and so are those of L^{-1}.
    const Mat& L = w.J;
    for (int c = 0; c < n; ++c) {
      w.Linv_diag(c) = Scalar(1) / L(c, c);
      for (int i = c + 1; i < n; ++i) {
        if (i >= kd) {
          w.HLt(c, i) = Scalar(0);
          continue;
        }
        Scalar sum = Scalar(0) - L(i, c) * w.Linv_diag(c);
        for (int k = c + 1; k < i; ++k) sum -= L(i, k) * w.HLt(c, k);
        w.HLt(c, i) = sum / L(i, i);  // (L^{-1})(i, c) stored transposed
      }
    }
    w.ready = true;
    return Status::solved;
  }

  // deadline: optional; once it has passed the solve stops with Status::time_limit (checked on
  // entry and every kDeadlineCheckInterval active-set changes).
  static Status solve(Workspace& w, const Settings& s, Result& res, const ActiveSet* warm,
                      const Deadline* deadline = nullptr) {
    res = Result{};
    if (validate(s) != Status::solved) return res.status = Status::bad_settings;
    if (!w.ready) return res.status = Status::bad_input;
    w.iterations = 0;
    res.outer_iterations = 0;
    w.x.setZero();
    w.q = 0;
    w.state.fill(0);
    w.deadline = deadline != nullptr && deadline->armed() ? deadline : nullptr;
    if (w.deadline != nullptr && w.deadline->passed()) return finish(w, res, Status::time_limit);
    if (w.trivially_infeasible) return finish(w, res, Status::infeasible);
    w.xprox.setZero();
    set_g0(w);
    Status st = init_working_set(w, warm, s);
    if (st == Status::solved) st = dual_cleanup(w, s);
    int outer = 0;
    while (st == Status::solved) {
      st = gi_loop(w, s);
      // Refinement: recompute x and u exactly from the factors of the final active set
      // (the x += t z updates drift), and continue if that reveals a violation.
      for (int k = 0; k < 3 && st == Status::solved; ++k) {
        const int before = w.iterations;
        st = dual_cleanup(w, s);
        if (st == Status::solved) st = gi_loop(w, s);
        if (w.iterations == before) break;
      }
      ++outer;
      if (st != Status::solved || w.rho == Scalar(0)) break;
      Scalar dx = Scalar(0);
      for (int i = 0; i < w.n; ++i) dx = std::max(dx, std::abs(w.x(i) - w.xprox(i)));
      Scalar sc = Scalar(1);
      for (int i = 0; i < w.n; ++i) sc = std::max(sc, std::max(std::abs(h_row_x(w, i)), std::abs(w.g(i))));
      if (w.rho * dx <= s.opt_tol * sc) break;
      if (recession_certificate(w)) {
        st = Status::unbounded;
        break;
      }
      if (outer >= s.max_outer) {
        st = Status::iteration_limit;
        break;
      }
      w.xprox = w.x;
      set_g0(w);
      st = dual_cleanup(w, s);
    }
    res.outer_iterations = outer;
    return finish(w, res, st);
  }

 private:
  using Mat = typename Workspace::Mat;
  static Scalar eps() { return std::numeric_limits<Scalar>::epsilon(); }
  // |(a, b)|: std::hypot only when the squares would over- or underflow (it is several times
  // slower, and Givens rotations are the QP's inner loop).
  static Scalar norm2(Scalar a, Scalar b) {
    const Scalar s = a * a + b * b;
    if (s > std::numeric_limits<Scalar>::min() && s <= std::numeric_limits<Scalar>::max()) return std::sqrt(s);
    return std::hypot(a, b);
  }
  static bool deadline_passed(const Workspace& w) {
    return w.deadline != nullptr && w.iterations % kDeadlineCheckInterval == 0 && w.iterations > 0 &&
           w.deadline->passed();
  }
  static bool bound_ok(Scalar lo, Scalar hi) {
    const Scalar inf = std::numeric_limits<Scalar>::infinity();
    return !std::isnan(lo) && !std::isnan(hi) && lo != inf && hi != -inf;
  }
  static Scalar max_diag(const Workspace& w) {
    Scalar m = Scalar(0);
    for (int i = 0; i < w.n; ++i) m = std::max(m, std::abs(w.HLt(i, i)));
    return m;
  }
  // The first row of H's trailing diagonal block: rows kd..n-1 have no off-diagonal entry
  // (e.g. the slacks of an elastic QP). n if there is none.
  static int trailing_diagonal_start(const Workspace& w) {
    int kd = w.n;
    while (kd > 0) {
      bool diagonal = true;
      for (int j = 0; j < kd - 1 && diagonal; ++j) diagonal = w.HLt(kd - 1, j) == Scalar(0);
      if (!diagonal) break;
      --kd;
    }
    return kd;
  }
  // L L' = H + shift I, L lower triangular, computed into J (scratch until a solve starts
  // from J = L^{-T}); false when a pivot is <= thr (or not finite). Rows kd.. of H (and so
  // of L) are diagonal: their columns need no elimination.
  static bool cholesky(Workspace& w, Scalar shift, Scalar thr, int kd) {
    const int n = w.n;
    Mat& L = w.J;
    L.setZero();
    for (int j = 0; j < n; ++j) {
      Scalar d = w.HLt(j, j) + shift;
      for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
      if (!(d > thr) || !std::isfinite(d)) return false;
      const Scalar ljj = std::sqrt(d);
      L(j, j) = ljj;
      for (int i = j + 1; i < kd; ++i) {
        Scalar v = w.HLt(i, j);
        for (int k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
        L(i, j) = v / ljj;
      }
    }
    return true;
  }
  // (H x)_i, summed over j = 0..n-1; H(i, j) is HLt(i, j) on and below the diagonal,
  // HLt(j, i) above.
  static Scalar h_row_x(const Workspace& w, int i) {
    Scalar hx = Scalar(0);
    for (int j = 0; j <= i; ++j) hx += w.HLt(i, j) * w.x(j);
    for (int j = i + 1; j < w.n; ++j) hx += w.HLt(j, i) * w.x(j);
    return hx;
  }
  // Proof that the QP is unbounded below (semidefinite H only): x is feasible and the last
  // proximal step d = x - xprox has H d = 0, g'd < 0, and a'd on the open side of every finite
  // row and bound limit. Then x + t d stays feasible and q(x + t d) = q(x) + t g'd for all
  // t >= 0. Tolerances are relative to |d|, |g| and the largest diagonal of H.
  static bool recession_certificate(const Workspace& w) {
    const Scalar inf = std::numeric_limits<Scalar>::infinity();
    Scalar dn = Scalar(0), gn = Scalar(0), gd = Scalar(0);
    for (int i = 0; i < w.n; ++i) {
      const Scalar di = w.x(i) - w.xprox(i);
      dn = std::max(dn, std::abs(di));
      gn = std::max(gn, std::abs(w.g(i)));
      gd += w.g(i) * di;
    }
    const Scalar tol = Scalar(1000) * eps() * dn;
    if (!(dn > Scalar(0)) || !(gd < -tol * gn)) return false;
    const Scalar hmax = max_diag(w);  // |H_ij| <= max_k H_kk for a semidefinite H
    for (int i = 0; i < w.n; ++i) {
      Scalar hd = Scalar(0);
      for (int j = 0; j <= i; ++j) hd += w.HLt(i, j) * (w.x(j) - w.xprox(j));
      for (int j = i + 1; j < w.n; ++j) hd += w.HLt(j, i) * (w.x(j) - w.xprox(j));
      if (std::abs(hd) > tol * hmax * Scalar(w.n)) return false;
    }
    for (int r = 0; r < w.ne + w.ni + w.n; ++r) {
      const int b = bound_index(w, r);
      Scalar ad = Scalar(0);
      if (b >= 0) {
        ad = w.x(b) - w.xprox(b);
      } else {
        for (int j = 0; j < w.n; ++j) ad += w.A(r, j) * (w.x(j) - w.xprox(j));
      }
      if ((ad > tol && w.hi(r) != inf) || (ad < -tol && w.lo(r) != -inf)) return false;
    }
    return true;
  }
  static void set_g0(Workspace& w) {
    for (int i = 0; i < w.n; ++i) w.g0(i) = w.g(i) - w.rho * w.xprox(i);
  }
  static bool finite(Scalar v) { return std::isfinite(v); }
  // Rows r < ne + ni are stored (rows of A); row ne + ni + j is the bound on x_j, whose
  // unit normal e_j is implicit: a'x is x_j and J'a is row j of J, both O(1) per entry.
  static int bound_index(const Workspace& w, int r) { return r - w.ne - w.ni; }  // < 0: general
  static Scalar row_scale(const Workspace& w, int r) { return bound_index(w, r) < 0 ? w.scale(r) : Scalar(1); }
  // a_r'x, and max_j |a_rj x_j| (the scale of the relative feasibility tests).
  static Scalar row_value(const Workspace& w, int r) {
    const int b = bound_index(w, r);
    if (b >= 0) return w.x(b);
    Scalar ax = Scalar(0);
    for (int j = 0; j < w.n; ++j) ax += w.A(r, j) * w.x(j);
    return ax;
  }
  static Scalar row_magnitude(const Workspace& w, int r) {
    const int b = bound_index(w, r);
    if (b >= 0) return std::abs(w.x(b));
    Scalar mag = Scalar(0);
    for (int j = 0; j < w.n; ++j) mag = std::max(mag, std::abs(w.A(r, j) * w.x(j)));
    return mag;
  }
  // np = side * row (general rows; a bound's is side * e_j), and its right-hand side b (np'x >= b).
  static Scalar load_normal(Workspace& w, int row, int sd) {
    if (bound_index(w, row) < 0)
      for (int j = 0; j < w.n; ++j) w.np(j) = Scalar(sd) * w.A(row, j);
    return sd > 0 ? w.lo(row) : -w.hi(row);
  }
  // np'x for the normal of load_normal(row, sd), added to acc.
  static Scalar add_np_x(const Workspace& w, int row, int sd, Scalar acc) {
    const int b = bound_index(w, row);
    if (b >= 0) return acc + Scalar(sd) * w.x(b);
    for (int i = 0; i < w.n; ++i) acc += w.np(i) * w.x(i);
    return acc;
  }
  // d = J' np (after load_normal(row, sd)); returns |d2| / |d| where d2 = d(q:n).
  static Scalar compute_d(Workspace& w, int row, int sd) {
    const int n = w.n, b = bound_index(w, row);
    // Rows are often sparse (an elastic QP's rows have one slack entry): skip np's zeros.
    int nz[NV] = {};
    int nnz = 0;
    if (b < 0)
      for (int i = 0; i < n; ++i)
        if (w.np(i) != Scalar(0)) nz[nnz++] = i;
    if (b >= 0) {
      for (int k = 0; k < n; ++k) w.d(k) = Scalar(sd) * w.J(b, k);
    } else {
      // Four columns at a time: four independent sums, each in the order of a single one (the
      // same d), so that the additions do not wait on each other.
      int k = 0;
      for (; k + 4 <= n; k += 4) {
        Scalar v0 = Scalar(0), v1 = Scalar(0), v2 = Scalar(0), v3 = Scalar(0);
        for (int m = 0; m < nnz; ++m) {
          const int i = nz[m];
          const Scalar p = w.np(i);
          v0 += w.J(i, k) * p;
          v1 += w.J(i, k + 1) * p;
          v2 += w.J(i, k + 2) * p;
          v3 += w.J(i, k + 3) * p;
        }
        store4(w.d, k, v0, v1, v2, v3);
      }
      for (; k < n; ++k) {
        Scalar v = Scalar(0);
        for (int m = 0; m < nnz; ++m) v += w.J(nz[m], k) * w.np(nz[m]);
        w.d(k) = v;
      }
    }
    Scalar all = Scalar(0), tail = Scalar(0);
    for (int k = 0; k < n; ++k) {
      const Scalar v = w.d(k);
      all += v * v;
      if (k >= w.q) tail += v * v;
    }
    if (all == Scalar(0)) return Scalar(0);
    return std::sqrt(tail / all);
  }
  // Adds np (with d = J' np already computed) to the active set.
  static void add_active(Workspace& w, int row, int sd, bool lock, Scalar mult) {
    const int n = w.n, q = w.q;
    for (int j = n - 1; j >= q + 1; --j) {
      Scalar cc = w.d(j - 1), ss = w.d(j);
      const Scalar h = norm2(cc, ss);
      if (h == Scalar(0)) continue;
      w.d(j) = Scalar(0);
      ss /= h;
      cc /= h;
      if (cc < Scalar(0)) {
        cc = -cc;
        ss = -ss;
        w.d(j - 1) = -h;
      } else {
        w.d(j - 1) = h;
      }
      const Scalar xny = ss / (Scalar(1) + cc);
      const int lo = std::min(w.jlo[j - 1], w.jlo[j]), hi = std::max(w.jhi[j - 1], w.jhi[j]);
      w.jlo[j - 1] = w.jlo[j] = static_cast<std::int16_t>(lo);
      w.jhi[j - 1] = w.jhi[j] = static_cast<std::int16_t>(hi);
      for (int k = lo; k <= hi; ++k) {
        const Scalar t1 = w.J(k, j - 1), t2 = w.J(k, j);
        w.J(k, j - 1) = t1 * cc + t2 * ss;
        w.J(k, j) = xny * (t1 + w.J(k, j - 1)) - t2;
      }
    }
    for (int i = 0; i <= q; ++i) w.R(i, q) = w.d(i);
    w.act[q] = row;
    w.side[q] = static_cast<std::int8_t>(sd);
    w.locked[q] = lock;
    w.u(q) = mult;
    w.state[row] = lock ? std::int8_t(2) : static_cast<std::int8_t>(sd);
    w.q = q + 1;
  }
  // Removes active constraint at position l: the columns after it move one to the left,
  // which leaves a subdiagonal (the old diagonal) that Givens rotations remove again.
  static void drop_active(Workspace& w, int l) {
    w.state[w.act[l]] = (w.lo(w.act[l]) == w.hi(w.act[l])) ? std::int8_t(3) : std::int8_t(0);
    Scalar sub[NV];  // sub[j]: entry (j + 1, j) of R after the shift (not stored in the packing)
    for (int j = l; j < w.q - 1; ++j) {
      w.act[j] = w.act[j + 1];
      w.side[j] = w.side[j + 1];
      w.locked[j] = w.locked[j + 1];
      w.u(j) = w.u(j + 1);
      // In place: column j + 1 is read before column j + 1's storage is written (next step).
      for (int i = 0; i <= j; ++i) w.R(i, j) = w.R(i, j + 1);
      sub[j] = w.R(j + 1, j + 1);
    }
    w.q -= 1;
    const int q = w.q;
    for (int j = l; j < q; ++j) {
      Scalar cc = w.R(j, j), ss = sub[j];
      const Scalar h = norm2(cc, ss);
      if (h == Scalar(0)) continue;
      cc /= h;
      ss /= h;
      if (cc < Scalar(0)) {
        w.R(j, j) = -h;
        cc = -cc;
        ss = -ss;
      } else {
        w.R(j, j) = h;
      }
      const Scalar xny = ss / (Scalar(1) + cc);
      for (int k = j + 1; k < q; ++k) {
        const Scalar t1 = w.R(j, k), t2 = w.R(j + 1, k);
        w.R(j, k) = t1 * cc + t2 * ss;
        w.R(j + 1, k) = xny * (t1 + w.R(j, k)) - t2;
      }
      const int lo = std::min(w.jlo[j], w.jlo[j + 1]), hi = std::max(w.jhi[j], w.jhi[j + 1]);
      w.jlo[j] = w.jlo[j + 1] = static_cast<std::int16_t>(lo);
      w.jhi[j] = w.jhi[j + 1] = static_cast<std::int16_t>(hi);
      for (int k = lo; k <= hi; ++k) {
        const Scalar t1 = w.J(k, j), t2 = w.J(k, j + 1);
        w.J(k, j) = t1 * cc + t2 * ss;
        w.J(k, j + 1) = xny * (w.J(k, j) + t1) - t2;
      }
    }
  }
  static bool try_add(Workspace& w, const Settings& s, int row, int sd, bool lock) {
    load_normal(w, row, sd);
    if (w.q >= w.n || compute_d(w, row, sd) <= s.dep_tol) return false;
    add_active(w, row, sd, lock, Scalar(0));
    return true;
  }
  static Status init_working_set(Workspace& w, const ActiveSet* warm, const Settings& s) {
    for (int c = 0; c < w.n; ++c)  // J = L^{-T}: strict upper triangle of HLt, Linv_diag
      for (int i = 0; i < w.n; ++i) w.J(i, c) = i < c ? w.HLt(i, c) : i == c ? w.Linv_diag(c) : Scalar(0);
    for (int c = 0; c < w.n; ++c) {  // the rows each column of J can be nonzero in
      int lo = c, hi = c;
      for (int i = 0; i < c; ++i)
        if (w.J(i, c) != Scalar(0)) {
          lo = i;
          break;
        }
      w.jlo[c] = static_cast<std::int16_t>(lo);
      w.jhi[c] = static_cast<std::int16_t>(hi);
    }
    w.R_packed.setZero();
    w.q = 0;
    w.state.fill(0);
    for (int r = 0; r < w.nc; ++r) {
      if (w.lo(r) == w.hi(r)) {
        if (!try_add(w, s, r, +1, true)) w.state[r] = 3;
      }
    }
    // Dependent equalities: consistent ones are redundant (state 4, never looked at again);
    // inconsistent ones make the problem infeasible. Checked at the minimiser of x'Gx on the
    // equalities (g0 = 0), so that a huge unconstrained step cannot mask the residual.
    w.z = w.g0;
    w.g0.setZero();
    primal_dual_from_factors(w);
    w.g0 = w.z;
    for (int r = 0; r < w.nc; ++r) {
      if (w.state[r] != 3) continue;
      const Scalar ax = row_value(w, r), mag = row_magnitude(w, r);
      if (std::abs(ax - w.lo(r)) > Scalar(100) * s.feas_tol * (Scalar(1) + std::max(std::abs(w.lo(r)), mag)))
        return Status::infeasible;
      w.state[r] = 4;
    }
    if (warm == nullptr) return Status::solved;
    for (int i = 0; i < w.ni + w.n; ++i) {
      const int a = i < w.ni ? warm->ineq[i] : warm->bound[i - w.ni];
      const int r = w.ne + i;
      if (a == 0 || w.state[r] != 0) continue;
      const int sd = a < 0 ? +1 : -1;
      if (sd > 0 && !finite(w.lo(r))) continue;
      if (sd < 0 && !finite(w.hi(r))) continue;
      try_add(w, s, r, sd, false);
    }
    return Status::solved;
  }
  // x and u from the factors for the current active set (equality-constrained minimiser).
  static void primal_dual_from_factors(Workspace& w) {
    const int n = w.n, q = w.q;
    for (int i = 0; i < q; ++i) {  // y1 = R^{-T} b
      const int row = w.act[i];
      Scalar v = w.side[i] > 0 ? w.lo(row) : -w.hi(row);
      for (int k = 0; k < i; ++k) v -= w.R(k, i) * w.y(k);
      w.y(i) = v / w.R(i, i);
    }
    for (int k = 0; k < n; ++k) {
      Scalar jg = Scalar(0);
      for (int i = w.jlo[k]; i <= w.jhi[k]; ++i) jg += w.J(i, k) * w.g0(i);
      w.r(k) = jg;  // J' g0
    }
    // x = J1 y1 - J2 J2' g0, by columns of J (contiguous; same summation order per x_i).
    for (int i = 0; i < n; ++i) {
      Scalar v = Scalar(0);
      for (int k = 0; k < q; ++k) v += w.J(i, k) * w.y(k);
      for (int k = q; k < n; ++k) v -= w.J(i, k) * w.r(k);
      w.x(i) = v;
    }
    for (int i = q - 1; i >= 0; --i) {  // R u = y1 + J1' g0
      Scalar v = w.y(i) + w.r(i);
      for (int k = i + 1; k < q; ++k) v -= w.R(i, k) * w.u(k);
      w.u(i) = v / w.R(i, i);
    }
  }
  // Recompute x, u; drop active inequalities with negative multipliers until dual feasible.
  static Status dual_cleanup(Workspace& w, const Settings& s) {
    while (true) {
      primal_dual_from_factors(w);
      int worst = -1;
      Scalar umax = Scalar(0);
      for (int j = 0; j < w.q; ++j) umax = std::max(umax, std::abs(w.u(j)));
      Scalar wv = -Scalar(100) * eps() * (Scalar(1) + umax);
      for (int j = 0; j < w.q; ++j)
        if (!w.locked[j] && w.u(j) < wv) {
          wv = w.u(j);
          worst = j;
        }
      for (int i = 0; i < w.n; ++i)
        if (!finite(w.x(i))) return Status::numerical_failure;
      if (worst < 0) return Status::solved;
      if (w.iterations >= s.max_iter) return Status::iteration_limit;
      if (deadline_passed(w)) return Status::time_limit;
      drop_active(w, worst);
      ++w.iterations;
    }
  }
  // The four sums of a blocked loop (compute_d, step_direction) into out(k..k+3).
  template <class V>
  static void store4(V& out, int k, Scalar v0, Scalar v1, Scalar v2, Scalar v3) {
    out(k) = v0;
    out(k + 1) = v1;
    out(k + 2) = v2;
    out(k + 3) = v3;
  }
  // z = J2 d2 (the primal step direction), four rows at a time: four independent sums, each in
  // the order of k of a single one (the same z), so that the additions do not wait on each other.
  static void step_direction(Workspace& w) {
    const int n = w.n, q = w.q;
    int i = 0;
    for (; i + 4 <= n; i += 4) {
      Scalar v0 = Scalar(0), v1 = Scalar(0), v2 = Scalar(0), v3 = Scalar(0);
      for (int k = q; k < n; ++k) {
        const Scalar dk = w.d(k);
        v0 += w.J(i, k) * dk;
        v1 += w.J(i + 1, k) * dk;
        v2 += w.J(i + 2, k) * dk;
        v3 += w.J(i + 3, k) * dk;
      }
      store4(w.z, i, v0, v1, v2, v3);
    }
    for (; i < n; ++i) {
      Scalar v = Scalar(0);
      for (int k = q; k < n; ++k) v += w.J(i, k) * w.d(k);
      w.z(i) = v;
    }
  }
  static Status gi_loop(Workspace& w, const Settings& s) {
    const int n = w.n;
    const Scalar inf = std::numeric_limits<Scalar>::infinity();
    while (true) {
      int p = -1, ps = 0;
      Scalar best = Scalar(0);
      for (int r = 0; r < w.nc; ++r) {
        const std::int8_t st = w.state[r];
        if (st == 1 || st == -1 || st == 2 || st == 4) continue;
        const Scalar lo = w.lo(r), hi = w.hi(r);
        if (!finite(lo) && !finite(hi)) continue;
        // The row's scale (row_magnitude) only matters for a row violated beyond the tolerance
        // without it, since it can only raise the threshold: most rows never need it.
        const Scalar ax = row_value(w, r);
        Scalar mag = Scalar(-1);
        auto scale_of = [&](Scalar bound) {
          if (mag < Scalar(0)) mag = row_magnitude(w, r);
          return std::max(std::abs(bound), mag);
        };
        if (finite(lo)) {
          const Scalar v = lo - ax;
          if (v > best && v > s.feas_tol * (Scalar(1) + std::abs(lo)) && v > s.feas_tol * (Scalar(1) + scale_of(lo))) {
            best = v;
            p = r;
            ps = +1;
          }
        }
        if (finite(hi)) {
          const Scalar v = ax - hi;
          if (v > best && v > s.feas_tol * (Scalar(1) + std::abs(hi)) && v > s.feas_tol * (Scalar(1) + scale_of(hi))) {
            best = v;
            p = r;
            ps = -1;
          }
        }
      }
      if (p < 0) return Status::solved;
      Scalar uplus = Scalar(0);
      while (true) {
        if (w.iterations >= s.max_iter) return Status::iteration_limit;
        if (deadline_passed(w)) return Status::time_limit;
        const Scalar bp = load_normal(w, p, ps);
        const Scalar dep = compute_d(w, p, ps);
        const int q = w.q;
        Scalar zn = Scalar(0);  // z'np = |d2|^2
        step_direction(w);  // z = J2 d2
        for (int k = q; k < n; ++k) zn += w.d(k) * w.d(k);
        for (int i = q - 1; i >= 0; --i) {  // r = R^{-1} d1
          Scalar v = w.d(i);
          for (int k = i + 1; k < q; ++k) v -= w.R(i, k) * w.r(k);
          w.r(i) = v / w.R(i, i);
        }
        Scalar t1 = inf;
        int l = -1;
        for (int j = 0; j < q; ++j) {
          if (w.locked[j] || !(w.r(j) > Scalar(0))) continue;
          const Scalar t = w.u(j) / w.r(j);
          if (t < t1) {
            t1 = t;
            l = j;
          }
        }
        ++w.iterations;
        if (dep <= s.dep_tol || q >= n) {
          if (l < 0) return Status::infeasible;
          for (int j = 0; j < q; ++j) w.u(j) -= t1 * w.r(j);
          uplus += t1;
          drop_active(w, l);
          continue;
        }
        const Scalar sp = add_np_x(w, p, ps, -bp);
        Scalar t2 = -sp / zn;
        if (!(t2 > Scalar(0))) t2 = Scalar(0);
        if (!finite(t2)) return Status::numerical_failure;
        const Scalar t = std::min(t1, t2);
        for (int i = 0; i < n; ++i) w.x(i) += t * w.z(i);
        for (int j = 0; j < q; ++j) w.u(j) -= t * w.r(j);
        uplus += t;
        if (t2 <= t1) {
          add_active(w, p, ps, false, uplus);
          break;
        }
        drop_active(w, l);
      }
    }
  }
  static Status finish(Workspace& w, Result& res, Status st) {
    const int n = w.n;
    w.deadline = nullptr;  // it pointed into the caller's frame
    res.status = st;
    res.iterations = w.iterations;
    res.x.setZero();
    for (int i = 0; i < n; ++i) res.x(i) = w.x(i);
    res.y_eq.setZero();
    res.y_in.setZero();
    res.y_bound.setZero();
    res.active.clear();
    for (int j = 0; j < w.q; ++j) {
      const int row = w.act[j];
      const Scalar val = -w.u(j) * Scalar(w.side[j]) / row_scale(w, row);
      const bool eq_row = w.lo(row) == w.hi(row);
      if (row < w.ne) {
        res.y_eq(row) += val;
      } else if (row < w.ne + w.ni) {
        res.y_in(row - w.ne) += val;
        if (!eq_row) res.active.ineq[row - w.ne] = w.side[j] > 0 ? std::int8_t(-1) : std::int8_t(1);
      } else {
        res.y_bound(row - w.ne - w.ni) += val;
        if (!eq_row)
          res.active.bound[row - w.ne - w.ni] = w.side[j] > 0 ? std::int8_t(-1) : std::int8_t(1);
      }
    }
    Scalar obj = Scalar(0);
    for (int i = 0; i < n; ++i) obj += w.x(i) * (Scalar(0.5) * h_row_x(w, i) + w.g(i));
    res.objective = obj;
    Scalar viol = Scalar(0);
    for (int r = 0; r < w.nc; ++r) {
      const int b = bound_index(w, r);
      Scalar ax = Scalar(0);
      if (b >= 0) {
        ax = w.x(b);
      } else {
        for (int j = 0; j < n; ++j) ax += w.A(r, j) * w.x(j);
      }
      Scalar v = Scalar(0);
      if (finite(w.lo(r))) v = std::max(v, w.lo(r) - ax);
      if (finite(w.hi(r))) v = std::max(v, ax - w.hi(r));
      viol = std::max(viol, v * row_scale(w, r));
    }
    res.max_violation = viol;
    return st;
  }

  Settings settings_{};
  Workspace ws_{};
};

}  // namespace fmp
