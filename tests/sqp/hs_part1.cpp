// Part 1 of the Hock-Schittkowski set: the problems whose shape hs::part_of puts here.
#include "hs_runner.hpp"

namespace hs {
Tally run_part1(bool single, fmp::SqpHessian mode, double tol) { return run_part<1>(single, mode, tol); }
Outcome run_hs116(fmp::SqpHessian mode, fmp::SqpPenalty penalty) {
  static_assert(part_of(HS116::n, HS116::me, HS116::mi) == 1, "HS116's shape is compiled in another part");
  fmp::SqpSettings<double> set;
  set.penalty = penalty;
  return run_one<double, HS116>(ShapeOf<double, HS116>::of<HS116>(), mode, 1e-6, &set);
}
}  // namespace hs
