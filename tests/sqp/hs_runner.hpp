// The Hock-Schittkowski runner: solves each problem of a list from its standard start with
// default settings and checks a `solved` point independently of the solver. Each problem is
// solved through its shape (hs::ShapeNlp), and the set is split by shape into parts
// (hs_part*.cpp, one translation unit each), so every solver instantiation is compiled once
// and the parts compile in parallel; test_sqp_hs.cpp adds the parts up.
#pragma once
#include <Eigen/SVD>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <tuple>

#include "hs_list.hpp"

namespace hs {


template <class V>
inline double inf_norm(const V& v) {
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

// From the standard start with `base` settings (the defaults when null) in `mode`.
template <typename S, class Def, class P>
Outcome run_one(const P& prob, fmp::SqpHessian mode, double tol, const fmp::SqpSettings<S>* base = nullptr) {
  using Solver = fmp::SqpSolver<P>;
  static typename Solver::Workspace ws;
  typename Solver::Result r;
  fmp::SqpSettings<S> set = base ? *base : fmp::SqpSettings<S>{};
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
  // The null space of the strongly active rows: equalities, and inequalities and bounds at
  // zero (within tol) with a multiplier above tol. A weakly active one (zero multiplier) is
  // left out: with one of them, a direction of negative curvature or its opposite keeps it
  // satisfied, so such a point is a saddle (HS33 from its standard start stops at one).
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
    if (e.cI(i) <= act && lI(i) > act * mult) add(e.JI, i);
  for (int i = 0; i < n; ++i) {
    const bool at_bound = std::abs(x(i) - xl(i)) <= act * std::max(1.0, std::abs(xl(i))) ||
                          std::abs(x(i) - xu(i)) <= act * std::max(1.0, std::abs(xu(i)));
    if (at_bound && std::abs(z(i)) > act * mult) add(Eigen::Matrix<double, n, n>::Identity(), i);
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

using Names = std::set<std::string>;

// "HS1 HS16 HS3": the names in lexicographic order, space-separated.
inline std::string joined(const Names& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : " ") + n;
  return out;
}

struct Tally {
  int problems = 0, at_optimum = 0, wrong_solved = 0;
  Names misses;            // the problems not at their optimum
  Names not_second_order;  // the solved points that fail the second-order check
  Tally& operator+=(const Tally& o) {
    problems += o.problems;
    at_optimum += o.at_optimum;
    wrong_solved += o.wrong_solved;
    misses.insert(o.misses.begin(), o.misses.end());
    not_second_order.insert(o.not_second_order.begin(), o.not_second_order.end());
    return *this;
  }
};

template <typename S, class Def>
void run_def(fmp::SqpHessian mode, double tol, Tally& t) {
  // One problem type per shape for both modes (BFGS never calls hessian()).
  const Outcome o = run_one<S, Def>(ShapeOf<S, Def>::template of<Def>(), mode, tol);
  ++t.problems;
  t.at_optimum += o.at_optimum;
  t.wrong_solved += o.solved && !o.second_order;
  if (!o.at_optimum) t.misses.insert(Def::name);
  if (o.solved && !o.second_order) t.not_second_order.insert(Def::name);
  const bool fail = !o.at_optimum || !o.second_order;
  if (fail || std::getenv("FMP_HS_VERBOSE"))
    std::printf("%-6s %-5s %-5s %-18s f %.10g (f* %.10g) viol %.2g its %d%s%s\n", Def::name,
                std::is_same<S, float>::value ? "float" : "double", mode == fmp::SqpHessian::exact ? "exact" : "bfgs",
                fmp::to_string(o.status), o.f, Def::fstar, o.viol, o.iterations, o.at_optimum ? "" : "  MISS",
                o.solved && !o.second_order ? "  NOT-SECOND-ORDER" : "");
}

template <typename S, class... Defs>
Tally run_list(std::tuple<Defs...>*, fmp::SqpHessian mode, double tol) {
  Tally t;
  (run_def<S, Defs>(mode, tol, t), ...);
  return t;
}

// The part of the set a shape's problems are compiled in: the largest shapes are spread by
// hand (their solver instantiations take the longest), the rest by a hash of the shape.
constexpr int kParts = 4;
constexpr int part_of(int n, int me, int mi) {
  struct Placed { int n, me, mi, part; };
  constexpr Placed placed[] = {{15, 0, 29, 0}, {13, 0, 15, 1}, {10, 0, 8, 2}, {8, 0, 6, 3}, {10, 3, 0, 3},
                               {7, 0, 4, 2},   {7, 4, 0, 3},   {5, 0, 6, 2},  {5, 3, 0, 1}, {5, 2, 0, 3}};
  for (const Placed& p : placed)
    if (p.n == n && p.me == me && p.mi == mi) return p.part;
  return (3 * n + 5 * me + 7 * mi) % kParts;
}

template <typename S, int Part, class Def>
void run_if_in_part(fmp::SqpHessian mode, double tol, Tally& t) {
  if constexpr (part_of(Def::n, Def::me, Def::mi) == Part) run_def<S, Def>(mode, tol, t);
}

template <typename S, int Part, class... Defs>
Tally run_part_of(std::tuple<Defs...>*, fmp::SqpHessian mode, double tol) {
  Tally t;
  (run_if_in_part<S, Part, Defs>(mode, tol, t), ...);
  return t;
}

// The problems of hs::AllProblems in part K (part_of); `single` selects float, else double.
template <int K>
Tally run_part(bool single, fmp::SqpHessian mode, double tol) {
  return single ? run_part_of<float, K>(static_cast<AllProblems*>(nullptr), mode, tol)
                : run_part_of<double, K>(static_cast<AllProblems*>(nullptr), mode, tol);
}
Tally run_part0(bool single, fmp::SqpHessian mode, double tol);
Tally run_part1(bool single, fmp::SqpHessian mode, double tol);
Tally run_part2(bool single, fmp::SqpHessian mode, double tol);
Tally run_part3(bool single, fmp::SqpHessian mode, double tol);
// One problem in double from its standard start with `settings` (its Hessian mode included),
// to 1e-6. Instantiated (below, extern) only in the part that compiles the problem's shape.
template <class Def>
Outcome run_with(const fmp::SqpSettings<double>& settings) {
  return run_one<double, Def>(ShapeOf<double, Def>::template of<Def>(), settings.hessian, 1e-6, &settings);
}
#define FMP_HS_RUN_WITH(Def, K)                                                                  \
  static_assert(part_of(Def::n, Def::me, Def::mi) == K, #Def "'s shape is compiled in another part"); \
  template Outcome run_with<Def>(const fmp::SqpSettings<double>&)
extern template Outcome run_with<HS46>(const fmp::SqpSettings<double>&);
extern template Outcome run_with<HS56>(const fmp::SqpSettings<double>&);
extern template Outcome run_with<HS106>(const fmp::SqpSettings<double>&);
extern template Outcome run_with<HS116>(const fmp::SqpSettings<double>&);
// HS38, HS71, HS100, HS118: one problem of each shape (hs_shapes.cpp).
Tally run_shapes(bool single, fmp::SqpHessian mode, double tol);

}  // namespace hs
