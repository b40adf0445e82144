// Part 3 of the Hock-Schittkowski set (hs::ListB2): see hs_runner.hpp.
#include "hs_runner.hpp"

namespace hs {
Tally run_part3(bool single, fmp::SqpHessian mode, double tol) {
  return single ? run_list<float>(static_cast<ListB2*>(nullptr), mode, tol)
                : run_list<double>(static_cast<ListB2*>(nullptr), mode, tol);
}
}  // namespace hs
