// Time sources for bounded work. The firmware never reads a global clock: a solver that
// honours a time budget is handed a clock object with `std::uint64_t now_us() const`.
#pragma once
#include <cstdint>

namespace fmp {

// A clock that never advances: time budgets are never hit (iteration caps still bound work).
struct NullClock {
  std::uint64_t now_us() const noexcept { return 0; }
};

}  // namespace fmp
