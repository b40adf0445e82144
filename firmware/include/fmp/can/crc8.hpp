// CRC-8/SAE-J1850: polynomial 0x1D, initial value 0xFF, final XOR 0xFF, no reflection.
// Check value: crc8_sae_j1850("123456789") == 0x4B. This is the CRC of AUTOSAR E2E Profile 1
// (Crc_CalculateCRC8). Table-driven, the table built at compile time.
#pragma once
#include <cstddef>
#include <cstdint>

namespace fmp::can {

namespace detail {
struct Crc8Table {
  std::uint8_t v[256];
};
constexpr Crc8Table make_crc8_table(std::uint8_t poly) noexcept {
  Crc8Table t{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned c = i;
    for (int b = 0; b < 8; ++b) c = (c & 0x80u) ? ((c << 1) ^ poly) & 0xFFu : (c << 1) & 0xFFu;
    t.v[i] = static_cast<std::uint8_t>(c);
  }
  return t;
}
inline constexpr Crc8Table kCrc8J1850Table = make_crc8_table(0x1D);
}  // namespace detail

inline constexpr std::uint8_t kCrc8J1850Init = 0xFF;
inline constexpr std::uint8_t kCrc8J1850XorOut = 0xFF;

// Continues a CRC over more bytes. `state` is the raw register (start with kCrc8J1850Init);
// apply the final XOR with crc8_finish.
constexpr std::uint8_t crc8_update(std::uint8_t state, const std::uint8_t* bytes,
                                   std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i)
    state = detail::kCrc8J1850Table.v[static_cast<std::uint8_t>(state ^ bytes[i])];
  return state;
}
constexpr std::uint8_t crc8_update(std::uint8_t state, std::uint8_t byte) noexcept {
  return detail::kCrc8J1850Table.v[static_cast<std::uint8_t>(state ^ byte)];
}
constexpr std::uint8_t crc8_finish(std::uint8_t state) noexcept {
  return static_cast<std::uint8_t>(state ^ kCrc8J1850XorOut);
}

// One-shot CRC-8/SAE-J1850 over n bytes.
constexpr std::uint8_t crc8_sae_j1850(const std::uint8_t* bytes, std::size_t n) noexcept {
  return crc8_finish(crc8_update(kCrc8J1850Init, bytes, n));
}

}  // namespace fmp::can
