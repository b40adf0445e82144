// fmp's dense QP side by side with eiquadprog's fixed-size RtEiquadprog and DAQP, in one
// process, on the recipe of issue 18: random dense QPs of the planner's sizes (n = 14, 20, 26;
// n/2 dense equalities, n dense one-sided inequalities, bounds on every variable), 200 of each,
// cold starts, setup (factorisation) included. Two robustness families of the same sizes go
// beside them: a positive semidefinite H (rank n/2; the bounds keep the problem bounded) and
// problems made infeasible by two contradicting inequality rows.
//
// The peers are not vendored: benchmarks/qp_peers.cmake builds this only when it is given
// their source checkouts (FMP_EIQUADPROG_SOURCE_DIR, FMP_DAQP_SOURCE_DIR).
//
// Output: per size and family, each solver's verdicts (against the construction: convex and
// semidefinite problems are feasible, the infeasible ones are not; an optimum must agree with
// the best objective found by any solver to 1e-6 relative and satisfy the constraints to
// 1e-6), and for the convex family the time per solve: median and 90th percentile over the
// problems of each problem's best of `--rounds` timed batches, and each peer's time relative to
// fmp's on the same problems (median of the per-problem ratios).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <eiquadprog/eiquadprog-rt.hpp>

#include "fmp/qp.hpp"

extern "C" {
#include <api.h>
#include <utils.h>
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Deterministic data on any standard library: splitmix64 and Box-Muller.
struct Rng {
  std::uint64_t state;
  double uniform() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
  }
  double normal() {
    const double u1 = std::max(uniform(), 1e-300), u2 = uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
};

enum class Family { convex, semidefinite, infeasible };
const char* name(Family f) {
  return f == Family::convex ? "convex" : f == Family::semidefinite ? "semidefinite" : "infeasible";
}

// minimize 1/2 x'Hx + g'x  s.t.  A x = b,  C x >= d,  xl <= x <= xu  (dense, row-major).
struct Qp {
  int n = 0, me = 0, mi = 0;
  std::vector<double> H, g, A, b, C, d, xl, xu;
  double objective(const double* x) const {
    double f = 0;
    for (int i = 0; i < n; ++i) {
      double hx = 0;
      for (int j = 0; j < n; ++j) hx += H[i * n + j] * x[j];
      f += x[i] * (0.5 * hx + g[i]);
    }
    return f;
  }
  double violation(const double* x) const {
    double v = 0;
    for (int e = 0; e < me; ++e) {
      double ax = 0;
      for (int j = 0; j < n; ++j) ax += A[e * n + j] * x[j];
      v = std::max(v, std::abs(ax - b[e]));
    }
    for (int c = 0; c < mi; ++c) {
      double cx = 0;
      for (int j = 0; j < n; ++j) cx += C[c * n + j] * x[j];
      v = std::max(v, d[c] - cx);
    }
    for (int i = 0; i < n; ++i) v = std::max({v, xl[i] - x[i], x[i] - xu[i]});
    return v;
  }
};

Qp make_qp(int n, Family family, Rng& rng) {
  Qp q;
  q.n = n;
  q.me = n / 2;
  q.mi = n;
  q.H.assign(n * n, 0);
  const int rank = family == Family::semidefinite ? n / 2 : n;
  std::vector<double> M(n * rank);
  for (double& m : M) m = rng.normal() / std::sqrt(double(rank));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double h = 0;
      for (int k = 0; k < rank; ++k) h += M[i * rank + k] * M[j * rank + k];
      q.H[i * n + j] = h + (family == Family::semidefinite ? 0.0 : (i == j ? 0.1 : 0.0));
    }
  q.g.resize(n);
  for (double& v : q.g) v = 2 * rng.normal();
  std::vector<double> xf(n);  // a feasible point, inside the bounds
  for (double& v : xf) v = rng.uniform() - 0.5;
  q.xl.assign(n, -1);
  q.xu.assign(n, 1);
  q.A.resize(q.me * n);
  q.b.assign(q.me, 0);
  for (int e = 0; e < q.me; ++e)
    for (int j = 0; j < n; ++j) {
      q.A[e * n + j] = rng.normal();
      q.b[e] += q.A[e * n + j] * xf[j];
    }
  q.C.resize(q.mi * n);
  q.d.assign(q.mi, 0);
  for (int c = 0; c < q.mi; ++c) {
    for (int j = 0; j < n; ++j) {
      q.C[c * n + j] = rng.normal();
      q.d[c] += q.C[c * n + j] * xf[j];
    }
    q.d[c] -= 0.5 * rng.uniform();  // slack at xf, so some rows are active at the optimum
  }
  if (family == Family::infeasible) {  // rows 0 and 1: c'x >= d0 and -c'x >= 1 - d0
    for (int j = 0; j < n; ++j) q.C[n + j] = -q.C[j];
    q.d[1] = 1.0 - q.d[0];
  }
  return q;
}

enum class Verdict { optimum, infeasible, other };

struct Outcome {
  Verdict verdict = Verdict::other;
  int iterations = 0;  // the solver's own count: active-set changes
  double f = kInf, viol = kInf;
  std::vector<double> x;
};

// ---- fmp ----
template <int N>
struct FmpRunner {
  static constexpr int NE = N / 2, NI = N;
  using Solver = fmp::QpSolver<double, N, NE, NI>;
  Solver solver;
  typename Solver::Problem p;
  typename Solver::Result r;
  void load(const Qp& q) {
    for (int i = 0; i < N; ++i) {
      p.g(i) = q.g[i];
      p.xl(i) = q.xl[i];
      p.xu(i) = q.xu[i];
      for (int j = 0; j < N; ++j) p.H(i, j) = q.H[i * N + j];
    }
    for (int e = 0; e < NE; ++e) {
      p.b_eq(e) = q.b[e];
      for (int j = 0; j < N; ++j) p.A_eq(e, j) = q.A[e * N + j];
    }
    for (int c = 0; c < NI; ++c) {
      p.l(c) = q.d[c];
      p.u(c) = kInf;
      for (int j = 0; j < N; ++j) p.C(c, j) = q.C[c * N + j];
    }
  }
  fmp::Status run() {
    const fmp::Status s = solver.setup(p, {});
    if (s != fmp::Status::solved) return s;
    return solver.solve(r);
  }
  Outcome outcome(fmp::Status s) const {
    Outcome o;
    o.verdict = s == fmp::Status::solved ? Verdict::optimum : s == fmp::Status::infeasible ? Verdict::infeasible : Verdict::other;
    o.iterations = r.iterations;
    o.x.assign(r.x.data(), r.x.data() + N);
    return o;
  }
};

// ---- eiquadprog (RtEiquadprog: CE x + ce0 = 0, CI x + ci0 >= 0; bounds as 2n rows) ----
template <int N>
struct EiquadprogRunner {
  static constexpr int NE = N / 2, NI = N + 2 * N;
  using Solver = eiquadprog::solvers::RtEiquadprog<N, NE, NI>;
  Solver solver;
  Eigen::Matrix<double, N, N> H;
  Eigen::Matrix<double, N, 1> g, x;
  Eigen::Matrix<double, NE, N> CE;
  Eigen::Matrix<double, NE, 1> ce0;
  Eigen::Matrix<double, NI, N> CI;
  Eigen::Matrix<double, NI, 1> ci0;
  void load(const Qp& q) {
    CI.setZero();
    for (int i = 0; i < N; ++i) {
      g(i) = q.g[i];
      for (int j = 0; j < N; ++j) H(i, j) = q.H[i * N + j];
    }
    for (int e = 0; e < NE; ++e) {
      ce0(e) = -q.b[e];
      for (int j = 0; j < N; ++j) CE(e, j) = q.A[e * N + j];
    }
    for (int c = 0; c < N; ++c) {
      ci0(c) = -q.d[c];
      for (int j = 0; j < N; ++j) CI(c, j) = q.C[c * N + j];
    }
    for (int i = 0; i < N; ++i) {
      CI(N + i, i) = 1;
      ci0(N + i) = -q.xl[i];
      CI(2 * N + i, i) = -1;
      ci0(2 * N + i) = q.xu[i];
    }
  }
  eiquadprog::solvers::RtEiquadprog_status run() { return solver.solve_quadprog(H, g, CE, ce0, CI, ci0, x); }
  Outcome outcome(eiquadprog::solvers::RtEiquadprog_status s) const {
    Outcome o;
    o.verdict = s == eiquadprog::solvers::RT_EIQUADPROG_OPTIMAL      ? Verdict::optimum
                : s == eiquadprog::solvers::RT_EIQUADPROG_INFEASIBLE ? Verdict::infeasible
                                                                     : Verdict::other;
    o.iterations = solver.getIteratios();
    o.x.assign(x.data(), x.data() + N);
    return o;
  }
};

// ---- DAQP (bounds natively; equalities as rows marked active + immutable) ----
struct DaqpRunner {
  int n = 0, m = 0;
  std::vector<double> H, f, A, bu, bl, x, lam;
  std::vector<int> sense;
  DAQPProblem qp{};
  DAQPWorkspace work{};
  DAQPResult res{};
  bool ready = false;
  void load(const Qp& q) {
    n = q.n;
    const int rows = q.me + q.mi;
    m = n + rows;
    H = q.H;
    f = q.g;
    A.assign(rows * n, 0);
    bu.assign(m, 0);
    bl.assign(m, 0);
    sense.assign(m, 0);
    for (int i = 0; i < n; ++i) {
      bl[i] = q.xl[i];
      bu[i] = q.xu[i];
    }
    for (int e = 0; e < q.me; ++e) {
      std::memcpy(&A[e * n], &q.A[e * n], sizeof(double) * n);
      bl[n + e] = bu[n + e] = q.b[e];
      sense[n + e] = DAQP_ACTIVE + DAQP_IMMUTABLE;
    }
    for (int c = 0; c < q.mi; ++c) {
      std::memcpy(&A[(q.me + c) * n], &q.C[c * n], sizeof(double) * n);
      bl[n + q.me + c] = q.d[c];
      bu[n + q.me + c] = DAQP_INF;
    }
    x.assign(n, 0);
    lam.assign(m, 0);
    qp = DAQPProblem{};
    qp.n = n;
    qp.m = m;
    qp.ms = n;
    qp.H = H.data();
    qp.f = f.data();
    qp.A = A.data();
    qp.bupper = bu.data();
    qp.blower = bl.data();
    qp.sense = sense.data();
    res.x = x.data();
    res.lam = lam.data();
  }
  // Allocation once per size (setup_daqp), then a full update per problem: the factorisation
  // and every data term, as a cold start, with no allocation inside the timed loop.
  int run() {
    if (!ready) {
      work = DAQPWorkspace{};
      const int flag = setup_daqp(&qp, &work, nullptr);
      if (flag < 0) return flag;
      ready = true;
    } else {
      const int flag = daqp_update_ldp(DAQP_UPDATE_Rinv + DAQP_UPDATE_M + DAQP_UPDATE_v + DAQP_UPDATE_d + DAQP_UPDATE_sense,
                                       &work, &qp);
      if (flag < 0) return flag;
    }
    daqp_solve(&res, &work);
    return res.exitflag;
  }
  void release() {
    if (!ready) return;
    free_daqp_workspace(&work);
    free_daqp_ldp(&work);
    ready = false;
  }
  Outcome outcome(int flag) const {
    Outcome o;
    o.verdict = flag == DAQP_EXIT_OPTIMAL ? Verdict::optimum : flag == DAQP_EXIT_INFEASIBLE ? Verdict::infeasible : Verdict::other;
    o.iterations = res.iter;
    o.x = x;
    return o;
  }
};

using Clock = std::chrono::steady_clock;

// Best of `rounds` batches of `batch` solves, per solve, in ns (load excluded).
template <class F>
double time_solve(F&& solve, int rounds, int batch) {
  double best = kInf;
  for (int r = 0; r < rounds; ++r) {
    const auto t0 = Clock::now();
    for (int k = 0; k < batch; ++k) solve();
    const auto t1 = Clock::now();
    best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count() / batch);
  }
  return best;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min<std::size_t>(v.size() - 1, static_cast<std::size_t>(q * double(v.size())))];
}

struct Tally {
  int optimum = 0, infeasible = 0, other = 0, wrong = 0;  // wrong: a wrong optimum or verdict
  std::vector<double> ns, iterations;
};

// fmp's verdicts and solutions, bit for bit (FNV-1a 64): two builds that print the same digest
// computed the same iterates.
std::uint64_t g_fmp_digest = 0xcbf29ce484222325ull;
void digest(const void* data, std::size_t bytes) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) g_fmp_digest = (g_fmp_digest ^ p[i]) * 0x100000001b3ull;
}

constexpr int kSolvers = 3;
const char* kSolverNames[kSolvers] = {"fmp", "eiquadprog", "DAQP"};

template <int N>
void run_size(Family family, int problems, int rounds, int batch, std::uint64_t seed) {
  static FmpRunner<N> fmp_run;
  static EiquadprogRunner<N> eiq_run;
  static DaqpRunner daqp_run;
  Rng rng{seed + 1000003ull * N + 17ull * static_cast<int>(family)};
  Tally t[kSolvers];
  for (int k = 0; k < problems; ++k) {
    const Qp q = make_qp(N, family, rng);
    fmp_run.load(q);
    eiq_run.load(q);
    daqp_run.load(q);
    Outcome o[kSolvers] = {fmp_run.outcome(fmp_run.run()), eiq_run.outcome(eiq_run.run()), daqp_run.outcome(daqp_run.run())};
    digest(&o[0].verdict, sizeof(o[0].verdict));
    digest(o[0].x.data(), sizeof(double) * o[0].x.size());
    double best = kInf;  // the reference optimum: the best feasible objective any solver found
    for (Outcome& out : o) {
      bool finite = out.x.size() == std::size_t(N);
      for (double v : out.x) finite = finite && std::isfinite(v);
      out.f = finite ? q.objective(out.x.data()) : kInf;
      out.viol = finite ? q.violation(out.x.data()) : kInf;
      if (out.verdict == Verdict::optimum && out.viol <= 1e-6) best = std::min(best, out.f);
    }
    for (int s = 0; s < kSolvers; ++s) {
      const Outcome& out = o[s];
      const bool feasible_problem = family != Family::infeasible;
      bool wrong = false;
      if (out.verdict == Verdict::optimum)
        wrong = !feasible_problem || out.viol > 1e-6 || !(std::abs(out.f - best) <= 1e-6 * std::max(1.0, std::abs(best)));
      else if (out.verdict == Verdict::infeasible)
        wrong = feasible_problem;
      t[s].optimum += out.verdict == Verdict::optimum;
      t[s].infeasible += out.verdict == Verdict::infeasible;
      t[s].other += out.verdict == Verdict::other;
      t[s].wrong += wrong;
      t[s].iterations.push_back(out.iterations);
    }
    if (family == Family::convex) {
      t[0].ns.push_back(time_solve([&] { (void)fmp_run.run(); }, rounds, batch));
      t[1].ns.push_back(time_solve([&] { (void)eiq_run.run(); }, rounds, batch));
      t[2].ns.push_back(time_solve([&] { (void)daqp_run.run(); }, rounds, batch));
    }
  }
  daqp_run.release();
  for (int s = 0; s < kSolvers; ++s) {
    std::printf("| %d | %s | %s | %d | %d | %d | %d | %.0f |", N, name(family), kSolverNames[s], t[s].optimum,
                t[s].infeasible, t[s].other, t[s].wrong, quantile(t[s].iterations, 0.5));
    if (family == Family::convex) {
      std::vector<double> ratio(t[s].ns.size());
      for (std::size_t k = 0; k < ratio.size(); ++k) ratio[k] = t[s].ns[k] / t[0].ns[k];
      std::printf(" %.2f | %.2f | %.2f |", quantile(t[s].ns, 0.5) / 1e3, quantile(t[s].ns, 0.9) / 1e3, quantile(ratio, 0.5));
    } else {
      std::printf(" | | |");
    }
    std::printf("\n");
  }
}

int usage() {
  std::fprintf(stderr, "usage: bench_qp_peers [--problems K (200)] [--rounds R (5)] [--batch B (20)] [--seed S (1)]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  int problems = 200, rounds = 5, batch = 20;
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage();
    char* end = nullptr;
    const long v = std::strtol(argv[++i], &end, 10);
    if (*end != '\0' || v < 1 || v > 1000000) {
      std::fprintf(stderr, "bench_qp_peers: %s: expected a positive integer, got '%s'\n", a.c_str(), argv[i]);
      return 2;
    }
    if (a == "--problems") problems = int(v);
    else if (a == "--rounds") rounds = int(v);
    else if (a == "--batch") batch = int(v);
    else if (a == "--seed") seed = std::uint64_t(v);
    else return usage();
  }
  std::printf("bench_qp_peers: %d problems per size and family, best of %d batches of %d solves, seed %llu\n\n",
              problems, rounds, batch, static_cast<unsigned long long>(seed));
  std::printf("| n | family | solver | optimum | infeasible | other | wrong | median iterations | median µs | p90 µs | "
              "time / fmp's |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Family f : {Family::convex, Family::semidefinite, Family::infeasible}) {
    run_size<14>(f, problems, rounds, batch, seed);
    run_size<20>(f, problems, rounds, batch, seed);
    run_size<26>(f, problems, rounds, batch, seed);
  }
  std::printf("\nfmp's verdicts and solutions: digest %016llx\n", static_cast<unsigned long long>(g_fmp_digest));
  return 0;
}
