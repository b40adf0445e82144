// A deadline on the caller's clock, for work below the templated solvers. It reads the clock
// through a ClockRef, so the QP solver and the planner's searches can check it without a Clock
// template parameter of their own. Nothing is allocated; the clock must outlive the Deadline
// (it lives for one solve).
#pragma once
#include <cstdint>

#include "fmp/clock.hpp"

namespace fmp {

struct Deadline {
  ClockRef clock{};
  std::uint64_t at_us = 0;

  // No deadline: passed() is always false.
  constexpr Deadline() noexcept = default;

  template <class Clock>
  static Deadline on(const Clock& c, std::uint64_t at_us) noexcept {
    Deadline d;
    d.clock = ClockRef::to(c);
    d.at_us = at_us;
    return d;
  }

  bool armed() const noexcept { return clock.valid(); }
  bool passed() const noexcept { return clock.valid() && clock.now_us() >= at_us; }
};

// How often the QP's active-set loop reads the clock: every this many active-set changes (and
// once on entry). The planner's searches and its NLP read it before every network evaluation.
inline constexpr int kDeadlineCheckInterval = 2;

}  // namespace fmp
