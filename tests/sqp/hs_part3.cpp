// Part 3 of the Hock-Schittkowski set: the problems whose shape hs::part_of puts here.
#include "hs_runner.hpp"

namespace hs {
Tally run_part3(bool single, fmp::SqpHessian mode, double tol) { return run_part<3>(single, mode, tol); }
FMP_HS_RUN_WITH(HS46, 3);
FMP_HS_RUN_WITH(HS56, 3);
FMP_HS_RUN_WITH(HS106, 3);
}  // namespace hs
