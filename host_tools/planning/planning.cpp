#include "planning/planning.hpp"

#include <memory>

#include "common/csv.hpp"
#include "fmp/planner_instances.hpp"

namespace fmp::host {

namespace {
template <typename Scalar, int N>
PlanRecord plan_n(const PlannerSettings<Scalar>& settings, double y0, double xd0, double yg, double xdg,
                  bool warm) {
  // One planner per thread and horizon: the planner holds the SQP workspace (and the warm
  // start), and is far too large for a stack frame.
  thread_local std::unique_ptr<FootstepPlanner<Scalar, N>> planner;
  if (!planner) planner = std::make_unique<FootstepPlanner<Scalar, N>>();
  Plan<Scalar, N> out;
  const Status s = planner->setup(settings);
  if (s != Status::solved) {
    out.status = s;
    return to_record(out);
  }
  const typename FootstepPlanner<Scalar, N>::Vec2 s0{Scalar(y0), Scalar(xd0)}, g{Scalar(yg), Scalar(xdg)};
  // The status is also in out.status, which to_record reports.
  if (warm)
    static_cast<void>(planner->replan(s0, g, out, SteadyClock{}));
  else
    static_cast<void>(planner->plan(s0, g, out, SteadyClock{}));
  return to_record(out);
}
}  // namespace

template <typename Scalar>
PlanRecord plan_task(int horizon, const PlannerSettings<Scalar>& settings, double y0, double xd0, double yg,
                     double xdg, bool warm) {
  switch (horizon) {
    case 1: return plan_n<Scalar, 1>(settings, y0, xd0, yg, xdg, warm);
    case 2: return plan_n<Scalar, 2>(settings, y0, xd0, yg, xdg, warm);
    case 3: return plan_n<Scalar, 3>(settings, y0, xd0, yg, xdg, warm);
    case 4: return plan_n<Scalar, 4>(settings, y0, xd0, yg, xdg, warm);
    case 5: return plan_n<Scalar, 5>(settings, y0, xd0, yg, xdg, warm);
    case 6: return plan_n<Scalar, 6>(settings, y0, xd0, yg, xdg, warm);
    default: throw std::invalid_argument("horizon must be 1.." + std::to_string(kMaxHorizon));
  }
}
template PlanRecord plan_task<double>(int, const PlannerSettings<double>&, double, double, double, double, bool);
template PlanRecord plan_task<float>(int, const PlannerSettings<float>&, double, double, double, double, bool);

std::string plan_csv_header(int horizon) {
  std::string h = "status,iterations,solve_us,min_margin";
  for (int n = 0; n < horizon; ++n) {
    h += ",a" + std::to_string(n) + "_alpha,a" + std::to_string(n) + "_dL";
    h += ",s" + std::to_string(n + 1) + "_y,s" + std::to_string(n + 1) + "_xd";
  }
  return h + ",a0_safe";  // last, so that the columns before it keep their places
}

std::string plan_csv_row(const PlanRecord& r) {
  std::string s = std::string(to_string(r.status)) + ',' + std::to_string(r.iterations) + ',' +
                  std::to_string(r.solve_us) + ',' + format_double(r.min_margin);
  for (int n = 0; n < r.horizon; ++n) {
    s += ',' + format_double(r.alpha[n]) + ',' + format_double(r.dL[n]);
    s += ',' + format_double(r.y[n + 1]) + ',' + format_double(r.xd[n + 1]);
  }
  return s + (r.first_action_safe ? ",1" : ",0");
}

}  // namespace fmp::host
