// Part 0 of the Hock-Schittkowski set: the problems whose shape hs::part_of puts here.
#include "hs_runner.hpp"

namespace hs {
Tally run_part0(bool single, fmp::SqpHessian mode, double tol) { return run_part<0>(single, mode, tol); }
}  // namespace hs
