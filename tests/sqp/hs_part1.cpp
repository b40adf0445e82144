// Part 1 of the Hock-Schittkowski set: the problems whose shape hs::part_of puts here.
#include "hs_runner.hpp"

namespace hs {
Tally run_part1(bool single, fmp::SqpHessian mode, double tol) { return run_part<1>(single, mode, tol); }
FMP_HS_RUN_WITH(HS116, 1);
}  // namespace hs
