#include "planning/planning.hpp"

#include <memory>

#include "common/csv.hpp"
#include "fmp/planner_instances.hpp"
#include "planning/plan_one.hpp"

namespace fmp::host {


template <typename Scalar>
PlanRecord plan_task(int horizon, const PlannerSettings<Scalar>& settings, double y0, double xd0, double yg,
                     double xdg, bool warm) {
  if (settings.goal_tolerance_y > Scalar(0) || settings.goal_tolerance_xd > Scalar(0))
    return plan_task_goal_box(horizon, settings, y0, xd0, yg, xdg, warm);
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
  return h + ",a0_safe,goal_relaxed";  // last, so that the columns before them keep their places
}

std::string plan_csv_row(const PlanRecord& r) {
  std::string s = std::string(to_string(r.status)) + ',' + std::to_string(r.iterations) + ',' +
                  std::to_string(r.solve_us) + ',' + format_double(r.min_margin);
  for (int n = 0; n < r.horizon; ++n) {
    s += ',' + format_double(r.alpha[n]) + ',' + format_double(r.dL[n]);
    s += ',' + format_double(r.y[n + 1]) + ',' + format_double(r.xd[n + 1]);
  }
  return s + (r.first_action_safe ? ",1" : ",0") + (r.goal_relaxed ? ",1" : ",0");
}

}  // namespace fmp::host
