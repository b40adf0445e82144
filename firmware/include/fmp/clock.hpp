// Time sources for bounded work. The firmware never reads a global clock: a solver that
// honours a time budget is handed a clock object with `std::uint64_t now_us() const`.
#pragma once
#include <cstdint>

namespace fmp {

// A clock that never advances: time budgets are never hit (iteration caps still bound work).
struct NullClock {
  std::uint64_t now_us() const noexcept { return 0; }
};

// Any clock behind one type: a pointer to it and a function that reads it. Code below the
// public entry points takes a ClockRef, so it is compiled once whatever clock the caller has
// (and can be instantiated explicitly). Nothing is allocated; the clock must outlive the
// ClockRef (it lives for one call).
struct ClockRef {
  const void* clock = nullptr;
  std::uint64_t (*read)(const void*) noexcept = nullptr;

  template <class Clock>
  static ClockRef to(const Clock& c) noexcept {
    ClockRef r;
    r.clock = &c;
    r.read = [](const void* p) noexcept { return static_cast<const Clock*>(p)->now_us(); };
    return r;
  }
  static ClockRef to(const ClockRef& c) noexcept { return c; }

  bool valid() const noexcept { return read != nullptr; }
  std::uint64_t now_us() const noexcept { return read(clock); }
};

}  // namespace fmp
