// Host-only reference: the footstep NLP of spec §7 (fmp::FootstepNlp, exactly the problem the
// firmware SQP solves) handed to Ipopt through its C++ interface (Ipopt::TNLP), as the paper
// did through cyipopt.
//
//   formulation  the SQP's scaled one: u in [-1, 1]^NX, x = center + radius .* u, evaluated by
//                FootstepNlp::evaluate (the firmware networks' forward pass and exact Jacobians)
//   constraints  g = [c_E; c_I], c_E = 0, c_I >= 0 (the margin rows are dropped with the margin
//                off); dense Jacobian structure
//   Hessian      hessian_approximation = limited-memory (L-BFGS); all tolerances Ipopt's defaults
//   start        FootstepPlanner::initial_guess (the SQP's cold start)
//   success      Solve_Succeeded only ("Solved_To_Acceptable_Level" counts as not solved, like
//                every other non-success return)
//
// The Ipopt headers stay in ipopt_planner.cpp: nothing else (and never the firmware) sees them.
// Safe to call from several threads (one IpoptApplication per thread).
#pragma once
#include <string>

#include "fmp/footstep_planner.hpp"
#include "planning/planning.hpp"

namespace fmp::eval {

// True if this build has the Ipopt reference (FMP_WITH_IPOPT and Ipopt found).
bool ipopt_available();

struct IpoptOptions {
  int print_level = 0;
  // 0: Ipopt's defaults (max_iter 3000, no CPU time limit).
  int max_iter = 0;
  double max_cpu_time = 0;
};

struct IpoptPlan {
  host::PlanRecord plan;     // status: solved, infeasible, iteration_limit, time_limit or numerical_failure
  std::string ipopt_status;  // Ipopt's ApplicationReturnStatus name
  double solve_us = 0;       // wall time of OptimizeTNLP
};

// Solves one task (horizon 1..6). Throws std::runtime_error if Ipopt is not available.
IpoptPlan ipopt_plan(int horizon, const PlannerSettings<double>& settings, double y0, double xd0, double yg,
                     double xdg, const IpoptOptions& options = {});

}  // namespace fmp::eval
