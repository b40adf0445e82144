// The runner shared by the bare-metal test images (runner.cpp): checks, then under -icount
// the counter calibration and the measurements, then the stack high-water mark.
#pragma once
#include <cstddef>

#include "selftest.hpp"

namespace fmp::selftest {

// Returns the exit status: the number of failed expectations (capped at 125).
int run_image(const char* banner, const Check* checks, std::size_t check_count,
              const Measurement* measurements, std::size_t measurement_count);

template <std::size_t NC, std::size_t NM>
int run_image(const char* banner, const Check (&checks)[NC], const Measurement (&measurements)[NM]) {
  return run_image(banner, checks, NC, measurements, NM);
}

}  // namespace fmp::selftest
