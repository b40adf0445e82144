// Every Hock-Schittkowski transcription (tests/sqp/hs_list.hpp) checked against Ipopt: from the
// standard start, with exact derivatives from the same hand-written f, h, g, Ipopt must reach
// the published optimum f* (|f - f*| <= 1e-6 max(1, |f*|), violation <= 1e-6). A typo in a
// transcription then shows as a disagreement with the book, not as a solver result.
#include <catch2/catch.hpp>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>
#include <cstdio>
#include <tuple>

#include "../sqp/hs_list.hpp"

namespace {

using Ipopt::Index;
using Ipopt::Number;

template <class Def>
class HsTnlp : public Ipopt::TNLP {
 public:
  static constexpr int n = Def::n, me = Def::me, mi = Def::mi, m = me + mi;
  using P = hs::Nlp<double, Def>;
  using Vec = Eigen::Matrix<double, n, 1>;
  double f_final = 0, violation = 0;
  Vec x_final = Vec::Zero();

  bool get_nlp_info(Index& nv, Index& mc, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    nv = n;
    mc = m;
    nnz_jac = n * m;
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* xl, Number* xu, Index, Number* gl, Number* gu) override {
    Vec l, u;
    P{}.bounds(l, u);
    for (int i = 0; i < n; ++i) {
      xl[i] = std::isfinite(l(i)) ? l(i) : -2e19;
      xu[i] = std::isfinite(u(i)) ? u(i) : 2e19;
    }
    for (int i = 0; i < m; ++i) {
      gl[i] = 0;
      gu[i] = i < me ? 0 : 2e19;
    }
    return true;
  }
  bool get_starting_point(Index, bool init_x, Number* x, bool init_z, Number*, Number*, Index, bool init_lambda,
                          Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (int i = 0; i < n; ++i) x[i] = Def::x0[i];
    return true;
  }
  static Vec vec(const Number* x) {
    Vec v;
    for (int i = 0; i < n; ++i) v(i) = x[i];
    return v;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = hs::Values<Def, double>(vec(x)).f.v;
    return std::isfinite(f);
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    const auto v = hs::Values<Def, double>(vec(x));
    for (int i = 0; i < n; ++i) g[i] = v.f.g(i);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    const auto v = hs::Values<Def, double>(vec(x));
    for (int i = 0; i < me; ++i) g[i] = v.h[i].v;
    for (int i = 0; i < mi; ++i) g[me + i] = v.g[i].v;
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* row, Index* col, Number* val) override {
    if (!val) {
      for (int i = 0, k = 0; i < m; ++i)
        for (int j = 0; j < n; ++j, ++k) {
          row[k] = i;
          col[k] = j;
        }
      return true;
    }
    const auto v = hs::Values<Def, double>(vec(x));
    for (int i = 0, k = 0; i < m; ++i)
      for (int j = 0; j < n; ++j, ++k) val[k] = i < me ? v.h[i].g(j) : v.g[i - me].g(j);
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number sigma, Index, const Number* lambda, bool, Index, Index* row,
              Index* col, Number* val) override {
    if (!val) {
      for (int i = 0, k = 0; i < n; ++i)
        for (int j = 0; j <= i; ++j, ++k) {
          row[k] = i;
          col[k] = j;
        }
      return true;
    }
    const auto v = hs::Values<Def, double>(vec(x));
    Eigen::Matrix<double, n, n> H = sigma * v.f.h;
    for (int i = 0; i < me; ++i) H += lambda[i] * v.h[i].h;
    for (int i = 0; i < mi; ++i) H += lambda[me + i] * v.g[i].h;
    for (int i = 0, k = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j, ++k) val[k] = H(i, j);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index, const Number* x, const Number*, const Number*, Index,
                         const Number* g, const Number*, Number f, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    f_final = f;
    x_final = vec(x);
    Vec l, u;
    P{}.bounds(l, u);
    violation = 0;
    for (int i = 0; i < me; ++i) violation = std::max(violation, std::abs(g[i]));
    for (int i = 0; i < mi; ++i) violation = std::max(violation, -g[me + i]);
    for (int i = 0; i < n; ++i) violation = std::max({violation, l(i) - x[i], x[i] - u(i)});
  }
};

struct Count {
  int problems = 0, agree = 0;
};

template <class Def>
void check_one(Count& c) {
  Ipopt::SmartPtr<HsTnlp<Def>> nlp = new HsTnlp<Def>();
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-10);
  app->Options()->SetIntegerValue("max_iter", 3000);
  REQUIRE(app->Initialize() == Ipopt::Solve_Succeeded);
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(nlp));
  const bool ok = (st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level) &&
                  std::abs(nlp->f_final - Def::fstar) <= 1e-6 * std::max(1.0, std::abs(Def::fstar)) &&
                  nlp->violation <= 1e-6;
  ++c.problems;
  c.agree += ok;
  if (!ok || std::getenv("FMP_HS_VERBOSE"))
    std::printf("%-6s Ipopt status %d f %.12g f* %.12g viol %.2g%s\n", Def::name, int(st), nlp->f_final, Def::fstar,
                nlp->violation, ok ? "" : "  DISAGREES");
  INFO(Def::name << ": Ipopt status " << int(st) << ", f " << nlp->f_final << ", f* " << Def::fstar << ", violation "
                 << nlp->violation);
  CHECK(ok);
}

template <class... Defs>
Count check_all(std::tuple<Defs...>*) {
  Count c;
  (check_one<Defs>(c), ...);
  return c;
}

}  // namespace

TEST_CASE("Hock-Schittkowski transcriptions: Ipopt reaches every published optimum", "[hs][ipopt]") {
  const Count c = check_all(static_cast<hs::AllProblems*>(nullptr));
  std::printf("Ipopt: %d / %d problems at the published optimum\n", c.agree, c.problems);
  CHECK(c.agree == c.problems);
}
