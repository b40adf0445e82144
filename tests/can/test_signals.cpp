#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>

#include "fmp/can/can.hpp"

using namespace fmp::can;

namespace {
// Every signal of every message, including the E2E header signals.
template <class F>
void for_each_signal(F f) {
  for (const MessageSpec& m : kMessages)
    for (std::size_t i = 0; i < m.signal_count; ++i) f(m, m.signals[i]);
}
// Raw values to visit: all of them when the range is small, else a dense stride + edges.
template <class F>
void for_each_raw(const SignalSpec& s, F f) {
  const std::int64_t lo = raw_min(s), hi = raw_max(s);
  const std::int64_t span = hi - lo;
  const std::int64_t stride = span <= 70000 ? 1 : span / 65536 + 1;
  for (std::int64_t r = lo; r <= hi; r += stride) f(r);
  for (std::int64_t r = hi - 3; r <= hi; ++r)
    if (r >= lo) f(r);
}
}  // namespace

TEST_CASE("declared ranges fit their bit fields", "[can][signal]") {
  for_each_signal([](const MessageSpec& m, const SignalSpec& s) {
    INFO(m.name << "." << s.name);
    CHECK(s.length >= 1);
    CHECK(s.length <= 32);
    CHECK(s.start_bit + s.length <= 64);
    CHECK(raw_min(s) >= field_min(s));
    CHECK(raw_max(s) <= field_max(s));
    CHECK(raw_min(s) < raw_max(s));
    // Ranges are whole multiples of the step, so min and max round-trip exactly.
    CHECK(std::fabs(physical(s, raw_min(s)) - s.min) < 1e-9);
    CHECK(std::fabs(physical(s, raw_max(s)) - s.max) < 1e-9);
  });
}

TEST_CASE("signals of a message do not overlap and fill the 8 bytes", "[can][signal]") {
  for (const MessageSpec& m : kMessages) {
    INFO(m.name);
    std::uint64_t used = 0;
    for (std::size_t i = 0; i < m.signal_count; ++i) {
      const SignalSpec& s = m.signals[i];
      const std::uint64_t mask = (s.length == 64 ? ~0ull : ((1ull << s.length) - 1)) << s.start_bit;
      CHECK((used & mask) == 0);
      used |= mask;
    }
    CHECK(used == ~0ull);  // no reserved bits
  }
}

TEST_CASE("bit packing round-trips every raw value and leaves other bits alone", "[can][signal]") {
  for_each_signal([](const MessageSpec& m, const SignalSpec& s) {
    INFO(m.name << "." << s.name);
    const std::uint64_t mask = ((1ull << s.length) - 1) << s.start_bit;
    bool ok = true;
    for_each_raw(s, [&](std::int64_t raw) {
      for (std::uint8_t fill : {std::uint8_t{0x00}, std::uint8_t{0xFF}, std::uint8_t{0xA5}}) {
        std::uint8_t d[8];
        for (auto& b : d) b = fill;
        insert_bits(d, s, raw);
        if (extract_bits(d, s) != raw) ok = false;
        std::uint64_t word = 0, ref = 0;
        for (int i = 0; i < 8; ++i) {
          word |= std::uint64_t{d[i]} << (8 * i);
          ref |= std::uint64_t{fill} << (8 * i);
        }
        if ((word & ~mask) != (ref & ~mask)) ok = false;
        // Intel layout: the field holds raw's two's complement bits at start_bit.
        const std::uint64_t field = (word & mask) >> s.start_bit;
        if (field != (static_cast<std::uint64_t>(raw) & ((1ull << s.length) - 1))) ok = false;
      }
    });
    CHECK(ok);
  });
}

TEST_CASE("physical <-> raw round-trips over the whole range, with the rounding step",
          "[can][signal]") {
  for_each_signal([](const MessageSpec& m, const SignalSpec& s) {
    INFO(m.name << "." << s.name);
    bool exact = true, round_down = true, round_up = true;
    for_each_raw(s, [&](std::int64_t raw) {
      const double p = physical(s, raw);
      if (to_raw(s, p) != raw) exact = false;
      // Anything within just under half a step rounds to the same raw ...
      if (raw < raw_max(s) && to_raw(s, p + 0.49 * s.factor) != raw) round_down = false;
      if (raw > raw_min(s) && to_raw(s, p - 0.49 * s.factor) != raw) round_down = false;
      // ... and just over half a step to the neighbour.
      if (raw < raw_max(s) && to_raw(s, p + 0.51 * s.factor) != raw + 1) round_up = false;
      if (raw > raw_min(s) && to_raw(s, p - 0.51 * s.factor) != raw - 1) round_up = false;
    });
    CHECK(exact);
    CHECK(round_down);
    CHECK(round_up);
  });
}

TEST_CASE("saturation: out of range, infinities and NaN", "[can][signal]") {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for_each_signal([&](const MessageSpec& m, const SignalSpec& s) {
    INFO(m.name << "." << s.name);
    CHECK(to_raw(s, s.max + 10 * s.factor) == raw_max(s));
    CHECK(to_raw(s, s.max * 2 + 1) == raw_max(s));
    CHECK(to_raw(s, s.min - 10 * s.factor) == raw_min(s));
    CHECK(to_raw(s, inf) == raw_max(s));
    CHECK(to_raw(s, -inf) == raw_min(s));
    const double zero_clamped = s.min > 0 ? s.min : (s.max < 0 ? s.max : 0.0);
    CHECK(to_raw(s, nan) == to_raw(s, zero_clamped));
    CHECK(saturate_raw(s, raw_max(s) + 1) == raw_max(s));
    CHECK(saturate_raw(s, raw_min(s) - 1) == raw_min(s));
  });
  // Concrete: y saturates at 2.0, alpha at +-1 rad, delta L at +-0.3.
  CHECK(physical(layout::apex_state::y, to_raw(layout::apex_state::y, 2.7)) == Approx(2.0));
  CHECK(physical(layout::apex_state::y, to_raw(layout::apex_state::y, -0.1)) == 0.0);
  CHECK(physical(layout::planned_action::alpha, to_raw(layout::planned_action::alpha, -3.0)) ==
        Approx(-1.0));
  CHECK(physical(layout::planned_action::delta_l, to_raw(layout::planned_action::delta_l, 0.31)) ==
        Approx(0.3));
  // Rounding is half away from zero.
  CHECK(to_raw(layout::planned_action::alpha, 2.5 * 0.00005) == 3);
  CHECK(to_raw(layout::planned_action::alpha, -2.5 * 0.00005) == -3);
}

TEST_CASE("signal layout is usable at compile time", "[can][signal]") {
  constexpr Frame f = encode(PlannedAction{false, ActionSource::plan, 7, 0.25, -0.05}, 3);
  static_assert(f.dlc == 8, "constexpr encode");
  constexpr std::int64_t a = extract_bits(f.data, layout::planned_action::alpha);
  static_assert(a == 5000, "0.25 rad / 5e-5");
  constexpr std::int64_t dl = extract_bits(f.data, layout::planned_action::delta_l);
  static_assert(dl == -5000, "-0.05 / 1e-5");
  CHECK(a == 5000);
}
