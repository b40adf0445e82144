#include "eval/ipopt_planner.hpp"

#include <stdexcept>

#ifdef FMP_HAVE_IPOPT
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpTNLP.hpp>
#endif

namespace fmp::eval {

#ifndef FMP_HAVE_IPOPT

bool ipopt_available() { return false; }
IpoptPlan ipopt_plan(int, const PlannerSettings<double>&, double, double, double, double, const IpoptOptions&) {
  throw std::runtime_error("this build has no Ipopt (FMP_WITH_IPOPT is OFF or Ipopt was not found)");
}

#else

namespace {

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown";
}

Status to_status(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return Status::solved;
    case Ipopt::Infeasible_Problem_Detected: return Status::infeasible;
    case Ipopt::Maximum_Iterations_Exceeded: return Status::iteration_limit;
    case Ipopt::Maximum_CpuTime_Exceeded: return Status::time_limit;
    default: return Status::numerical_failure;
  }
}

// The FootstepNlp in Ipopt's TNLP interface, on the scaled variables u (bounds [-1, 1]).
template <int N>
class FootstepTnlp : public Ipopt::TNLP {
 public:
  using Planner = FootstepPlanner<double, N>;
  using Nlp = typename Planner::Nlp;
  using Vec = typename Nlp::Vec;
  static constexpr int NX = Nlp::NX, NE = Nlp::NE, NI = Nlp::NI;

  FootstepTnlp(const Nlp& nlp, const Vec& u0) : nlp_(nlp), u0_(u0), m_(NE + (nlp.margin_on ? NI : 0)) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = NX;
    m = m_;
    nnz_jac_g = m_ * NX;
    nnz_h_lag = 0;  // limited-memory Hessian
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    Vec ul, uu;
    nlp_.bounds(ul, uu);
    for (Ipopt::Index i = 0; i < n; ++i) {
      x_l[i] = ul(i);
      x_u[i] = uu(i);
    }
    for (Ipopt::Index i = 0; i < m; ++i) {
      g_l[i] = 0;
      g_u[i] = i < NE ? 0.0 : 2e19;  // 2e19 = Ipopt's +infinity (nlp_upper_bound_inf 1e19)
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool, Ipopt::Number*) override {
    if (init_x)
      for (Ipopt::Index i = 0; i < n; ++i) x[i] = u0_(i);
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number& f) override {
    if (!update(x, new_x)) return false;
    f = e_.f;
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* g) override {
    if (!update(x, new_x)) return false;
    for (Ipopt::Index i = 0; i < n; ++i) g[i] = e_.grad(i);
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) override {
    if (!update(x, new_x)) return false;
    for (Ipopt::Index i = 0; i < m; ++i) g[i] = i < NE ? e_.cE(i) : e_.cI(i - NE);
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {  // structure: dense, row-major
      for (Ipopt::Index i = 0; i < m; ++i)
        for (Ipopt::Index j = 0; j < NX; ++j) {
          iRow[i * NX + j] = i;
          jCol[i * NX + j] = j;
        }
      return true;
    }
    if (!update(x, new_x)) return false;
    for (Ipopt::Index i = 0; i < m; ++i)
      for (Ipopt::Index j = 0; j < NX; ++j) values[i * NX + j] = i < NE ? e_.JE(i, j) : e_.JI(i - NE, j);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number, const Ipopt::IpoptData* ip_data, Ipopt::IpoptCalculatedQuantities*) override {
    for (Ipopt::Index i = 0; i < n; ++i) u_(i) = x[i];
    have_solution_ = true;
    iterations_ = ip_data ? ip_data->iter_count() : 0;
  }

  bool have_solution() const { return have_solution_; }
  const Vec& solution() const { return u_; }
  int iterations() const { return iterations_; }

 private:
  bool update(const Ipopt::Number* x, bool new_x) {
    if (new_x || !valid_) {
      Vec u;
      for (int i = 0; i < NX; ++i) u(i) = x[i];
      valid_ = nlp_.evaluate(u, e_);
    }
    return valid_;
  }

  const Nlp& nlp_;
  Vec u0_;
  int m_;
  NlpEvaluation<double, NX, NE, NI> e_{};
  bool valid_ = false;
  Vec u_ = Vec::Zero();
  bool have_solution_ = false;
  int iterations_ = 0;
};

Ipopt::SmartPtr<Ipopt::IpoptApplication> thread_app(const IpoptOptions& o) {
  thread_local Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  thread_local IpoptOptions applied{-1, -1, -1};
  if (!Ipopt::IsValid(app)) {
    app = IpoptApplicationFactory();
    app->Options()->SetStringValue("hessian_approximation", "limited-memory");
    app->Options()->SetStringValue("sb", "yes");  // no banner
    if (app->Initialize() != Ipopt::Solve_Succeeded) throw std::runtime_error("Ipopt failed to initialise");
  }
  if (applied.print_level != o.print_level || applied.max_iter != o.max_iter ||
      applied.max_cpu_time != o.max_cpu_time) {
    app->Options()->SetIntegerValue("print_level", o.print_level);
    app->Options()->SetStringValue("print_timing_statistics", o.print_level >= 5 ? "yes" : "no");
    app->Options()->SetIntegerValue("max_iter", o.max_iter > 0 ? o.max_iter : 3000);
    app->Options()->SetNumericValue("max_cpu_time", o.max_cpu_time > 0 ? o.max_cpu_time : 1e6);
    applied = o;
  }
  return app;
}

template <int N>
IpoptPlan solve_n(const PlannerSettings<double>& settings, double y0, double xd0, double yg, double xdg,
                  const IpoptOptions& options) {
  using Planner = FootstepPlanner<double, N>;
  using Nlp = typename Planner::Nlp;
  using Vec2 = typename Planner::Vec2;
  thread_local std::unique_ptr<Nlp> nlp_ptr;
  if (!nlp_ptr) nlp_ptr = std::make_unique<Nlp>();
  Nlp& nlp = *nlp_ptr;
  IpoptPlan out;
  host::PlanRecord& r = out.plan;
  r.horizon = N;
  r.status = validate(settings);
  const Vec2 s0(y0, xd0), goal(yg, xdg);
  if (r.status != Status::solved) return out;
  if (!s0.allFinite() || !goal.allFinite() || !Planner::Box::contains_state(y0, xd0) ||
      !Planner::Box::contains_state(yg, xdg)) {
    r.status = Status::bad_input;
    return out;
  }
  nlp.s0 = s0;
  nlp.goal = goal;
  nlp.margin_on = settings.margin_constraints;
  nlp.epsilon = settings.epsilon;
  nlp.objective = settings.objective;

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = thread_app(options);
  Ipopt::SmartPtr<FootstepTnlp<N>> tnlp = new FootstepTnlp<N>(nlp, Nlp::to_scaled(Planner::initial_guess(s0, goal)));
  const auto t0 = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
  out.solve_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  out.ipopt_status = status_name(st);
  r.status = to_status(st);
  r.solve_us = static_cast<std::uint64_t>(out.solve_us);
  r.iterations = tnlp->iterations();

  // The plan at Ipopt's final point, filled like FootstepPlanner::fill.
  const typename Nlp::Vec x = Nlp::from_scaled(tnlp->have_solution() ? tnlp->solution()
                                                                       : Nlp::to_scaled(Planner::initial_guess(s0, goal)));
  NlpEvaluation<double, Nlp::NX, Nlp::NE, Nlp::NI> e;
  double viol = std::numeric_limits<double>::infinity();
  if (nlp.evaluate_unscaled(x, e)) {
    viol = e.cE.cwiseAbs().maxCoeff();
    if (nlp.margin_on) viol = std::max(viol, (-e.cI).cwiseMax(0.0).maxCoeff());
    r.objective = e.f;
  }
  r.max_violation = viol;
  r.min_margin = std::numeric_limits<double>::infinity();
  double apex_x = 0;
  for (int n = 0; n <= N; ++n) {
    const Vec2 sn = nlp.state(x, n);
    r.y.push_back(sn(0));
    r.xd.push_back(sn(1));
    if (n == N) break;
    const double alpha = x(Nlp::action_index(n)), dL = x(Nlp::action_index(n) + 1);
    r.alpha.push_back(alpha);
    r.dL.push_back(dL);
    typename Mlp<double, models::ReturnMapModel>::Input in;
    in << sn(0), sn(1), alpha, dL;
    typename Mlp<double, models::ReturnMapModel>::Output p;
    typename Mlp<double, models::FailureMarginModel>::Output m;
    if (nlp.P.evaluate(in, p) != Status::solved) p(0) = std::numeric_limits<double>::quiet_NaN();
    if (nlp.M.evaluate(in, m) != Status::solved) m(0) = std::numeric_limits<double>::quiet_NaN();
    r.margins.push_back(m(0));
    r.min_margin = std::min(r.min_margin, m(0));
    const double drop = sn(0) - std::cos(alpha);
    r.footsteps.push_back(apex_x + sn(1) * std::sqrt(drop > 0 ? 2 * drop : 0.0) + std::sin(alpha));
    apex_x += p(0);
  }
  return out;
}

}  // namespace

bool ipopt_available() { return true; }

IpoptPlan ipopt_plan(int horizon, const PlannerSettings<double>& settings, double y0, double xd0, double yg,
                     double xdg, const IpoptOptions& options) {
  switch (horizon) {
    case 1: return solve_n<1>(settings, y0, xd0, yg, xdg, options);
    case 2: return solve_n<2>(settings, y0, xd0, yg, xdg, options);
    case 3: return solve_n<3>(settings, y0, xd0, yg, xdg, options);
    case 4: return solve_n<4>(settings, y0, xd0, yg, xdg, options);
    case 5: return solve_n<5>(settings, y0, xd0, yg, xdg, options);
    case 6: return solve_n<6>(settings, y0, xd0, yg, xdg, options);
    default: throw std::invalid_argument("horizon must be 1..6");
  }
}

#endif

}  // namespace fmp::eval
