// Part 2 of the Hock-Schittkowski set: the problems whose shape hs::part_of puts here.
#include "hs_runner.hpp"

namespace hs {
Tally run_part2(bool single, fmp::SqpHessian mode, double tol) { return run_part<2>(single, mode, tol); }
}  // namespace hs
