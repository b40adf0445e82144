// Part 0 of the Hock-Schittkowski set (hs::Original): see hs_runner.hpp.
#include "hs_runner.hpp"

namespace hs {
Tally run_part0(bool single, fmp::SqpHessian mode, double tol) {
  return single ? run_list<float>(static_cast<Original*>(nullptr), mode, tol)
                : run_list<double>(static_cast<Original*>(nullptr), mode, tol);
}
}  // namespace hs
