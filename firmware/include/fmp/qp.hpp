// Dense convex QP solver in fixed memory (umbrella header).
//   fmp::QpProblem<Scalar, NV, NE, NI>   the data (capacities NV, NE, NI; actual sizes inside)
//   fmp::QpSettings<Scalar>              tolerances and caps; validate(settings)
//   fmp::QpWorkspace<Scalar, NV, NE, NI> the only mutable state (fixed size)
//   fmp::QpResult<Scalar, NV, NE, NI>    status, x, multipliers, objective, active set
//   fmp::QpSolver<Scalar, NV, NE, NI>    setup / update / solve / solve(warm active set)
// Method: Goldfarb-Idnani dual active set + proximal point for semidefinite H
// (see fmp/qp/solver.hpp for the reasoning).
#pragma once
#include "fmp/qp/problem.hpp"
#include "fmp/qp/result.hpp"
#include "fmp/qp/settings.hpp"
#include "fmp/qp/solver.hpp"
#include "fmp/qp/workspace.hpp"
