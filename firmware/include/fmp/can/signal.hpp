// Scaled integer signals in the Intel (little-endian) layout of a DBC file.
//
// A signal occupies `length` bits starting at `start_bit`, where frame bit b is bit (b % 8) of
// data byte (b / 8) and the signal's least significant bit sits at start_bit (DBC "@1").
// Signed signals are two's complement within their length (DBC "-").
//
//   physical = raw * factor + offset
//
// Encoding rules (physical -> raw), applied by encode_physical():
//   1. NaN encodes as physical 0 clamped into [min, max] (callers must not send NaN; this is a
//      defined value, not a signal of success);
//   2. the value is saturated to the declared physical range [min, max] (+inf -> max,
//      -inf -> min);
//   3. raw = round((physical - offset) / factor), rounding half away from zero, so the
//      decoded value is within factor / 2 of the saturated input;
//   4. raw is clamped to [raw_min, raw_max], the declared range in raw counts.
// Decoding (raw -> physical) never saturates: a raw value outside [raw_min, raw_max] makes
// the whole frame `out_of_range` (see messages.hpp).
#pragma once
#include <cstddef>
#include <cstdint>

namespace fmp::can {

struct SignalSpec {
  const char* name;        // signal name in the DBC file
  std::uint8_t start_bit;  // Intel start bit (LSB position)
  std::uint8_t length;     // bits, 1..32
  bool is_signed;
  double factor;
  double offset;
  double min;              // declared physical range (DBC [min|max])
  double max;
  const char* unit;
};

namespace detail {
constexpr std::int64_t round_half_away(double v) noexcept {
  return v >= 0.0 ? static_cast<std::int64_t>(v + 0.5) : -static_cast<std::int64_t>(-v + 0.5);
}
}  // namespace detail

// Declared range in raw counts.
constexpr std::int64_t raw_min(const SignalSpec& s) noexcept {
  return detail::round_half_away((s.min - s.offset) / s.factor);
}
constexpr std::int64_t raw_max(const SignalSpec& s) noexcept {
  return detail::round_half_away((s.max - s.offset) / s.factor);
}
// Range the bit field can hold at all.
constexpr std::int64_t field_min(const SignalSpec& s) noexcept {
  return s.is_signed ? -(std::int64_t{1} << (s.length - 1)) : 0;
}
constexpr std::int64_t field_max(const SignalSpec& s) noexcept {
  return s.is_signed ? (std::int64_t{1} << (s.length - 1)) - 1 : (std::int64_t{1} << s.length) - 1;
}

constexpr double physical(const SignalSpec& s, std::int64_t raw) noexcept {
  return static_cast<double>(raw) * s.factor + s.offset;
}
constexpr bool raw_in_range(const SignalSpec& s, std::int64_t raw) noexcept {
  return raw >= raw_min(s) && raw <= raw_max(s);
}

// Physical -> raw with the saturation and rounding rules above.
constexpr std::int64_t to_raw(const SignalSpec& s, double phys) noexcept {
  if (phys != phys) phys = 0.0;  // NaN
  if (phys < s.min) phys = s.min;
  if (phys > s.max) phys = s.max;
  std::int64_t raw = detail::round_half_away((phys - s.offset) / s.factor);
  const std::int64_t lo = raw_min(s), hi = raw_max(s);
  return raw < lo ? lo : (raw > hi ? hi : raw);
}
// Integer (factor 1, offset 0) signal values: saturated into the declared range.
constexpr std::int64_t saturate_raw(const SignalSpec& s, std::int64_t raw) noexcept {
  const std::int64_t lo = raw_min(s), hi = raw_max(s);
  return raw < lo ? lo : (raw > hi ? hi : raw);
}

// Bit-level packing into 8 data bytes (Intel layout).
constexpr void insert_bits(std::uint8_t (&data)[8], const SignalSpec& s, std::int64_t raw) noexcept {
  const std::uint64_t v = static_cast<std::uint64_t>(raw);
  for (unsigned i = 0; i < s.length; ++i) {
    const unsigned bit = s.start_bit + i;
    const auto mask = static_cast<std::uint8_t>(1u << (bit % 8u));
    if ((v >> i) & 1u)
      data[bit / 8u] = static_cast<std::uint8_t>(data[bit / 8u] | mask);
    else
      data[bit / 8u] = static_cast<std::uint8_t>(data[bit / 8u] & static_cast<std::uint8_t>(~mask));
  }
}
constexpr std::int64_t extract_bits(const std::uint8_t (&data)[8], const SignalSpec& s) noexcept {
  std::uint64_t v = 0;
  for (unsigned i = 0; i < s.length; ++i) {
    const unsigned bit = s.start_bit + i;
    if ((data[bit / 8u] >> (bit % 8u)) & 1u) v |= std::uint64_t{1} << i;
  }
  if (s.is_signed && ((v >> (s.length - 1)) & 1u)) v |= ~std::uint64_t{0} << s.length;  // sign-extend
  return static_cast<std::int64_t>(v);
}

// Convenience: encode a physical value straight into the data bytes.
constexpr void encode_physical(std::uint8_t (&data)[8], const SignalSpec& s, double phys) noexcept {
  insert_bits(data, s, to_raw(s, phys));
}

}  // namespace fmp::can
