// A line of text in a fixed buffer, written out through semihosting: numbers are formatted
// here (newlib's printf would pull in malloc for floating point). Output that does not fit
// the buffer is cut, never overflows.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fmp/cortex_m/semihosting.hpp"

namespace fmp::cortex_m {

class Line {
 public:
  static constexpr std::size_t kCapacity = 200;

  Line& str(const char* s) noexcept {
    while (s != nullptr && *s != '\0') put(*s++);
    return *this;
  }
  Line& operator<<(const char* s) noexcept { return str(s); }
  Line& operator<<(char c) noexcept {
    put(c);
    return *this;
  }
  Line& operator<<(std::int64_t v) noexcept {
    if (v < 0) {
      put('-');
      return unsigned_(static_cast<std::uint64_t>(-(v + 1)) + 1u);
    }
    return unsigned_(static_cast<std::uint64_t>(v));
  }
  Line& operator<<(std::uint64_t v) noexcept { return unsigned_(v); }
  Line& operator<<(int v) noexcept { return *this << static_cast<std::int64_t>(v); }
  Line& operator<<(unsigned v) noexcept { return unsigned_(v); }
  Line& operator<<(long v) noexcept { return *this << static_cast<std::int64_t>(v); }
  Line& operator<<(unsigned long v) noexcept { return unsigned_(v); }

  // Fixed-point with `decimals` digits after the point (|v| >= 1e15 falls back to sci()).
  // (noinline: formatting is cold code; keep it out of the measured and checked functions.)
  __attribute__((noinline)) Line& fixed(double v, int decimals = 6) noexcept {
    if (special(v)) return *this;
    if (v < 0) {
      put('-');
      v = -v;
    }
    if (v >= 1e15) return sci(v, decimals);
    double scale = 1.0;
    for (int i = 0; i < decimals; ++i) scale *= 10.0;
    const auto total = static_cast<std::uint64_t>(v * scale + 0.5);
    const auto pscale = static_cast<std::uint64_t>(scale);
    unsigned_(total / pscale);
    if (decimals > 0) {
      put('.');
      pad_unsigned(total % pscale, decimals);
    }
    return *this;
  }

  // Scientific, `digits` digits after the point: 1.234567e-05.
  // Normalised by repeated scaling by 10 (cold code, at most ~330 steps), not log10/pow:
  // those would link newlib's double log/pow and their tables (~11 KB of flash) into every
  // image for a few log lines. Each step rounds once; the printed digits are exact to
  // ~1e-13 relative, far beyond the 9 digits printed anywhere.
  __attribute__((noinline)) Line& sci(double v, int digits = 6) noexcept {
    if (special(v)) return *this;
    if (v < 0) {
      put('-');
      v = -v;
    }
    int e = 0;
    if (v != 0.0) {
      while (v >= 1e16) { v *= 1e-16; e += 16; }
      while (v < 1e-16) { v *= 1e16; e -= 16; }
      while (v >= 10.0) { v /= 10.0; ++e; }
      while (v < 1.0) { v *= 10.0; --e; }
      // Rounding to `digits` may carry into a tenth digit (9.9999999 -> 10.000000).
      double scale = 1.0;
      for (int i = 0; i < digits; ++i) scale *= 10.0;
      if (v * scale + 0.5 >= 10.0 * scale) {
        v /= 10.0;
        ++e;
      }
    }
    fixed(v, digits);
    put('e');
    put(e < 0 ? '-' : '+');
    const int ae = e < 0 ? -e : e;
    pad_unsigned(static_cast<std::uint64_t>(ae), ae >= 100 ? 3 : 2);
    return *this;
  }

  Line& hex(std::uint32_t v) noexcept {
    put('0');
    put('x');
    for (int shift = 28; shift >= 0; shift -= 4) put("0123456789abcdef"[(v >> shift) & 0xFu]);
    return *this;
  }

  // Appends a newline, writes the line, starts a new one.
  __attribute__((noinline)) void flush() noexcept {
    buf_[n_++] = '\n';
    buf_[n_] = '\0';
    semihosting::write0(buf_);
    n_ = 0;
  }

 private:
  void put(char c) noexcept {
    if (n_ < kCapacity) buf_[n_++] = c;
  }
  bool special(double v) noexcept {
    if (std::isnan(v)) {
      str("nan");
      return true;
    }
    if (std::isinf(v)) {
      str(v < 0 ? "-inf" : "inf");
      return true;
    }
    return false;
  }
  __attribute__((noinline)) Line& unsigned_(std::uint64_t v) noexcept {
    char digits[20];
    int k = 0;
    do {
      digits[k++] = static_cast<char>('0' + v % 10u);
      v /= 10u;
    } while (v != 0u);
    while (k > 0) put(digits[--k]);
    return *this;
  }
  void pad_unsigned(std::uint64_t v, int width) noexcept {
    char digits[20];
    int k = 0;
    while (k < width && k < 20) {
      digits[k++] = static_cast<char>('0' + v % 10u);
      v /= 10u;
    }
    while (k > 0) put(digits[--k]);
  }

  char buf_[kCapacity + 2] = {};  // + newline + NUL
  std::size_t n_ = 0;
};

}  // namespace fmp::cortex_m
