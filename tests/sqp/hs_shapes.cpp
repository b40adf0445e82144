// The sanitizer build's Hock-Schittkowski subset (FMP_HS_FULL_SET=OFF): one problem per shape
// (bounds only; equality and inequality rows with bounds; inequalities only; the largest
// problem, n = 15 with 29 rows), so every workspace layout runs under ASan + UBSan without the
// 58 solver instantiations of the whole set. The whole set runs in the other builds.
#include "hs_runner.hpp"

namespace hs {
using Shapes = std::tuple<HS38, HS71, HS100, HS118>;
Tally run_shapes(bool single, fmp::SqpHessian mode, double tol) {
  return single ? run_list<float>(static_cast<Shapes*>(nullptr), mode, tol)
                : run_list<double>(static_cast<Shapes*>(nullptr), mode, tol);
}
}  // namespace hs
