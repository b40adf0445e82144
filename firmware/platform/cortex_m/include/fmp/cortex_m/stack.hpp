// Stack usage of a bare-metal image: the reset handler paints the whole main stack with
// kStackPaint before anything runs (startup.cpp); the high-water mark is the deepest word
// that no longer holds the paint. (A function that writes the paint value itself at its
// deepest point would be under-counted by a word: harmless.)
#pragma once
#include <cstddef>
#include <cstdint>

extern "C" {
// Defined by the linker script (mps2_an500.ld).
extern std::uint32_t __stack_limit__[];
extern std::uint32_t __stack_top__[];
}

namespace fmp::cortex_m {

constexpr std::uint32_t kStackPaint = 0xC0FFEE5Au;

inline std::size_t stack_size_bytes() noexcept {
  return reinterpret_cast<std::uintptr_t>(__stack_top__) -
         reinterpret_cast<std::uintptr_t>(__stack_limit__);
}

// Bytes of the main stack used so far (deepest point since reset).
inline std::size_t stack_high_water_bytes() noexcept {
  const volatile std::uint32_t* p = __stack_limit__;
  const std::uintptr_t top = reinterpret_cast<std::uintptr_t>(__stack_top__);
  while (reinterpret_cast<std::uintptr_t>(p) < top && *p == kStackPaint) ++p;
  return top - reinterpret_cast<std::uintptr_t>(p);
}

}  // namespace fmp::cortex_m
