// Compiled by ctest, not linked: with FMP_DISCARD it drops a status and must not compile.
#include "fmp/qp/settings.hpp"
#include "fmp/status.hpp"

int main() {
  const fmp::QpSettings<double> s{};
#ifdef FMP_DISCARD
  fmp::validate(s);
  return 0;
#else
  return fmp::validate(s) == fmp::Status::solved ? 0 : 1;
#endif
}
