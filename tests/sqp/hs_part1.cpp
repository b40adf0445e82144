// Part 1 of the Hock-Schittkowski set (hs::ListA): see hs_runner.hpp.
#include "hs_runner.hpp"

namespace hs {
Tally run_part1(bool single, fmp::SqpHessian mode, double tol) {
  return single ? run_list<float>(static_cast<ListA*>(nullptr), mode, tol)
                : run_list<double>(static_cast<ListA*>(nullptr), mode, tol);
}
}  // namespace hs
