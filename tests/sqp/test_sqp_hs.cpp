// The SQP on the Hock-Schittkowski set (hs_problems*.hpp) from the standard starts, default
// settings, in both Hessian modes:
//   double: |f - f*| <= 1e-6 max(1, |f*|) and violation <= 1e-6 on every problem but the listed
//           misses below;
//   float:  the same at 1e-3 on at least 90 % of them;
//   any precision: a `solved` point is a second-order point, checked here independently of the
//   solver (first-order KKT with the returned multipliers, and no negative curvature of the
//   exact Lagrangian Hessian on the null space of the active constraints).
#include <catch2/catch.hpp>

#include <Eigen/SVD>
#include <cstdio>
#include <string>
#include <tuple>

#include "hs_list.hpp"

namespace {

template <class V>
double inf_norm(const V& v) {
  double m = 0;
  for (int i = 0; i < v.size(); ++i) m = std::max(m, std::abs(double(v(i))));
  return m;
}

struct Outcome {
  bool solved = false;        // the solver says solved
  bool at_optimum = false;    // solved, f and violation within tolerance of f*
  bool second_order = true;   // solved implies a KKT point without negative curvature
  fmp::Status status = fmp::Status::numerical_failure;
  double f = 0, viol = 0;
  int iterations = 0;
};

template <typename S, class Def, class P>
Outcome run_one(const P& prob, fmp::SqpHessian mode, double tol) {
  using Solver = fmp::SqpSolver<P>;
  static typename Solver::Workspace ws;
  typename Solver::Result r;
  fmp::SqpSettings<S> set;
  set.hessian = mode;
  Outcome o;
  o.status = Solver::solve(prob, set, hs::Nlp<S, Def>::x0(), ws, r);
  o.f = double(r.f);
  o.viol = double(r.max_violation);
  o.iterations = r.iterations;
  o.solved = o.status == fmp::Status::solved;
  if (!o.solved) return o;
  o.at_optimum = std::abs(o.f - Def::fstar) <= tol * std::max(1.0, std::abs(Def::fstar)) && o.viol <= tol;

  // Independent optimality check, in double at the returned point and multipliers.
  using N = hs::Nlp<double, Def>;
  constexpr int n = Def::n;
  const Eigen::Matrix<double, n, 1> x = r.x.template cast<double>();
  fmp::NlpEvaluation<double, n, Def::me, Def::mi> e;
  N{}.evaluate(x, e);
  const Eigen::Matrix<double, Def::me, 1> lE = r.lambda_E.template cast<double>();
  const Eigen::Matrix<double, Def::mi, 1> lI = r.lambda_I.template cast<double>();
  const Eigen::Matrix<double, n, 1> z = r.z.template cast<double>();
  const Eigen::Matrix<double, n, 1> gl = e.grad - e.JE.transpose() * lE - e.JI.transpose() * lI - z;
  const double mult = std::max({1.0, inf_norm(lE), inf_norm(lI), inf_norm(z)});
  const double kkt_tol = std::is_same<S, float>::value ? 1e-2 : 1e-5;
  const double gscale = std::max(1.0, inf_norm(e.grad));
  bool ok = gl.cwiseAbs().maxCoeff() <= kkt_tol * std::max(mult, gscale);
  // Active set: equalities, inequalities and bounds at zero (within tol) with any multiplier.
  Eigen::Matrix<double, n, n> A = Eigen::Matrix<double, n, n>::Zero();  // rows: active gradients
  Eigen::Matrix<double, n, 1> xl, xu;
  N{}.bounds(xl, xu);
  int rows = 0;
  auto add = [&](auto&& row_of, int i) {  // more active rows than variables: the null space is {0}
    const int row = rows < n ? rows++ : n - 1;
    for (int j = 0; j < n; ++j) A(row, j) += row_of(i, j);
  };
  const double act = std::is_same<S, float>::value ? 1e-3 : 1e-6;
  for (int i = 0; i < Def::me; ++i) add(e.JE, i);
  for (int i = 0; i < Def::mi; ++i)
    if (e.cI(i) <= act) add(e.JI, i);
  for (int i = 0; i < n; ++i) {
    if (std::abs(x(i) - xl(i)) <= act * std::max(1.0, std::abs(xl(i))) ||
        std::abs(x(i) - xu(i)) <= act * std::max(1.0, std::abs(xu(i))))
      add(Eigen::Matrix<double, n, n>::Identity(), i);
  }
  Eigen::JacobiSVD<Eigen::Matrix<double, n, n>> svd(A, Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  const double smax = std::max(sv(0), 1e-300);
  Eigen::Matrix<double, n, n> Pn = Eigen::Matrix<double, n, n>::Identity();  // null-space projector
  for (int k = 0; k < n; ++k)
    if (sv(k) > 1e-8 * smax) Pn -= svd.matrixV().col(k) * svd.matrixV().col(k).transpose();
  const Eigen::Matrix<double, n, n> H = N::lagrangian_hessian(x, lE, lI);
  const Eigen::Matrix<double, n, n> PHP = Pn * H * Pn;
  Eigen::Matrix<double, n, 1> d;
  Eigen::Matrix<double, n, n> V;
  static_cast<void>(fmp::symmetric_eigen<double, n>(PHP, d, V, 64));
  const double curv_tol = (std::is_same<S, float>::value ? 1e-2 : 1e-5) * std::max(1.0, H.cwiseAbs().maxCoeff());
  ok = ok && d.minCoeff() >= -curv_tol;
  o.second_order = ok;
  return o;
}

struct Tally {
  int problems = 0, at_optimum = 0, wrong_solved = 0;
  std::string misses;  // names of the problems not at their optimum, space-separated
};

template <typename S, class Def>
void run_def(fmp::SqpHessian mode, double tol, Tally& t) {
  // One problem type for both modes (BFGS never calls hessian()): half the solver
  // instantiations, which dominate this file's build time.
  const Outcome o = run_one<S, Def>(hs::Nlp<S, Def>{}, mode, tol);
  ++t.problems;
  t.at_optimum += o.at_optimum;
  t.wrong_solved += o.solved && !o.second_order;
  if (!o.at_optimum) t.misses += std::string(t.misses.empty() ? "" : " ") + Def::name;
  const bool fail = !o.at_optimum || !o.second_order;
  if (fail || std::getenv("FMP_HS_VERBOSE"))
    std::printf("%-6s %-5s %-5s %-18s f %.10g (f* %.10g) viol %.2g its %d%s%s\n", Def::name,
                std::is_same<S, float>::value ? "float" : "double", mode == fmp::SqpHessian::exact ? "exact" : "bfgs",
                fmp::to_string(o.status), o.f, Def::fstar, o.viol, o.iterations, o.at_optimum ? "" : "  MISS",
                o.solved && !o.second_order ? "  NOT-SECOND-ORDER" : "");
}

template <typename S, class... Defs>
Tally run_all(std::tuple<Defs...>*, fmp::SqpHessian mode, double tol) {
  Tally t;
  (run_def<S, Defs>(mode, tol, t), ...);
  std::printf("HS %s %s: %d / %d at the optimum, %d solved points that are not second-order points\n",
              std::is_same<S, float>::value ? "float" : "double", mode == fmp::SqpHessian::exact ? "exact" : "bfgs",
              t.at_optimum, t.problems, t.wrong_solved);
  return t;
}

}  // namespace

TEST_CASE("SQP Hock-Schittkowski: the set is the extended one", "[sqp][hs]") {
  CHECK(std::tuple_size<hs::AllProblems>::value >= 52);
}

// Double misses the 1e-6 target on these, and only these (docs/design-notes.md, "SQP on the
// Hock-Schittkowski set", gives each cause). The lists are exact: a new miss fails the test,
// and so does a fixed one until it is taken off the list.
//   HS16, HS33  another local minimum from the standard start (a verified second-order point;
//               Ipopt's interior path reaches the global one)
//   HS46        BFGS only: singular Hessian at the solution, sublinear convergence, iteration cap
//   HS56        exact only: the floored Hessian gives long steps along negative curvature; the
//               SQP runs away and declares the problem infeasible
//   HS106       badly scaled (constraints of order 1e6 against an absolute feasibility
//               tolerance): iteration cap
//   HS116       BFGS only: iteration cap
TEST_CASE("SQP Hock-Schittkowski, double, BFGS: at the optimum except the listed misses", "[sqp][hs]") {
  const Tally t = run_all<double>(static_cast<hs::AllProblems*>(nullptr), fmp::SqpHessian::bfgs, 1e-6);
  CHECK(t.wrong_solved == 0);
  CHECK(t.misses == "HS16 HS116 HS33 HS46 HS106");
  CHECK(t.at_optimum == t.problems - 5);
}

TEST_CASE("SQP Hock-Schittkowski, double, exact Hessian: at the optimum except the listed misses", "[sqp][hs]") {
  const Tally t = run_all<double>(static_cast<hs::AllProblems*>(nullptr), fmp::SqpHessian::exact, 1e-6);
  CHECK(t.wrong_solved == 0);
  CHECK(t.misses == "HS16 HS33 HS56 HS106");
  CHECK(t.at_optimum == t.problems - 4);
}

TEST_CASE("SQP Hock-Schittkowski, float, both modes: >= 90 % at the optimum (1e-3)", "[sqp][hs][float]") {
  for (const auto mode : {fmp::SqpHessian::bfgs, fmp::SqpHessian::exact}) {
    const Tally t = run_all<float>(static_cast<hs::AllProblems*>(nullptr), mode, 1e-3);
    CHECK(t.wrong_solved == 0);
    CHECK(t.at_optimum >= (9 * t.problems + 9) / 10);
  }
}

TEST_CASE("SQP Hock-Schittkowski: a warm start from the solution takes <= 2 iterations", "[sqp][hs]") {
  using Def = hs::HS71;
  using P = hs::NlpBfgs<double, Def>;
  using Solver = fmp::SqpSolver<P>;
  static Solver::Workspace ws;
  Solver::Result r, w;
  const P prob;
  REQUIRE(Solver::solve(prob, fmp::SqpSettings<double>{}, hs::Nlp<double, Def>::x0(), ws, r) == fmp::Status::solved);
  REQUIRE(Solver::solve(prob, fmp::SqpSettings<double>{}, Solver::Start::from(r), ws, w) == fmp::Status::solved);
  CHECK(w.iterations <= 2);
  CHECK(w.f == Approx(r.f).epsilon(1e-9));
}
