// Part 3 of the Hock-Schittkowski set: the problems whose shape hs::part_of puts here.
#include "hs_runner.hpp"

namespace hs {
Tally run_part3(bool single, fmp::SqpHessian mode, double tol) { return run_part<3>(single, mode, tol); }
Outcome run_hs106_bfgs(bool box_scaling) {
  static_assert(part_of(HS106::n, HS106::me, HS106::mi) == 3, "HS106's shape is compiled in another part");
  fmp::SqpSettings<double> set;
  set.bfgs_box_scaling = box_scaling;
  set.penalty = fmp::SqpPenalty::monotone;  // per-row merit weights solve it in the identity's units too
  return run_one<double, HS106>(ShapeOf<double, HS106>::of<HS106>(), fmp::SqpHessian::bfgs, 1e-6, &set);
}
Outcome run_hs56_exact(double step_limit) {
  static_assert(part_of(HS56::n, HS56::me, HS56::mi) == 3, "HS56's shape is compiled in another part");
  fmp::SqpSettings<double> set;
  set.exact_step_limit = step_limit;
  return run_one<double, HS56>(ShapeOf<double, HS56>::of<HS56>(), fmp::SqpHessian::exact, 1e-6, &set);
}
Outcome run_hs46_bfgs(fmp::SqpPenalty penalty) {
  static_assert(part_of(HS46::n, HS46::me, HS46::mi) == 3, "HS46's shape is compiled in another part");
  fmp::SqpSettings<double> set;
  set.penalty = penalty;
  return run_one<double, HS46>(ShapeOf<double, HS46>::of<HS46>(), fmp::SqpHessian::bfgs, 1e-6, &set);
}
}  // namespace hs
