// Part 2 of the Hock-Schittkowski set (hs::ListB1): see hs_runner.hpp.
#include "hs_runner.hpp"

namespace hs {
Tally run_part2(bool single, fmp::SqpHessian mode, double tol) {
  return single ? run_list<float>(static_cast<ListB1*>(nullptr), mode, tol)
                : run_list<double>(static_cast<ListB1*>(nullptr), mode, tol);
}
}  // namespace hs
