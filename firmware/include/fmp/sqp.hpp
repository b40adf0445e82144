// Line-search SQP in fixed memory over a problem concept (umbrella header).
//   fmp::NlpEvaluation<Scalar, NX, NE, NI>  what Problem::evaluate fills
//   fmp::SqpSettings<Scalar>, validate()    tolerances, caps, time budget, QP settings
//   fmp::SqpStart<...>                      x0, optional multipliers and Hessian (warm start)
//   fmp::SqpWorkspace<Scalar, NX, NE, NI>   all mutable state (fixed size)
//   fmp::SqpResult<...>                     status, x, multipliers, f, violation, KKT residuals
//   fmp::SqpSolver<Problem>::solve(problem, settings, start, workspace, result, clock)
// Inequalities are c_I(x) >= 0 (see fmp/sqp/types.hpp for the concept).
#pragma once
#include "fmp/sqp/solver.hpp"
#include "fmp/sqp/types.hpp"
