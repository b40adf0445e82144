#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>

#include "fmp/can/can.hpp"

using namespace fmp::can;

namespace {
// Independent bit-by-bit CRC-8/SAE-J1850 (no table), written from the definition.
std::uint8_t ref_crc8(const std::uint8_t* p, std::size_t n) {
  unsigned c = 0xFF;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int b = 0; b < 8; ++b) c = (c & 0x80) ? ((c << 1) ^ 0x1D) & 0xFF : (c << 1) & 0xFF;
  }
  return static_cast<std::uint8_t>(c ^ 0xFF);
}
// E2E variant: data ID low byte, high byte, then bytes 1..7.
std::uint8_t ref_e2e(const std::uint8_t (&d)[8], std::uint16_t data_id) {
  std::uint8_t buf[9];
  buf[0] = static_cast<std::uint8_t>(data_id & 0xFF);
  buf[1] = static_cast<std::uint8_t>(data_id >> 8);
  std::memcpy(buf + 2, d + 1, 7);
  return ref_crc8(buf, 9);
}
constexpr std::uint8_t kCheck[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
static_assert(crc8_sae_j1850(kCheck, 9) == 0x4B, "CRC-8/SAE-J1850 check value");
}  // namespace

TEST_CASE("CRC-8/SAE-J1850 check value of \"123456789\" is 0x4B", "[can][crc]") {
  const char* s = "123456789";
  const auto* p = reinterpret_cast<const std::uint8_t*>(s);
  CHECK(crc8_sae_j1850(p, 9) == 0x4B);
  CHECK(ref_crc8(p, 9) == 0x4B);
}

TEST_CASE("CRC-8 table matches the bitwise definition on many inputs", "[can][crc]") {
  std::uint8_t buf[16];
  std::uint32_t x = 12345;
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t n = static_cast<std::size_t>(trial % 17);
    for (std::size_t i = 0; i < n; ++i) {
      x = x * 1664525u + 1013904223u;
      buf[i] = static_cast<std::uint8_t>(x >> 24);
    }
    REQUIRE(crc8_sae_j1850(buf, n) == ref_crc8(buf, n));
  }
  // Empty input: init XOR xorout.
  CHECK(crc8_sae_j1850(buf, 0) == 0x00);
}

TEST_CASE("E2E CRC mixes in the data ID (independent computation)", "[can][crc][e2e]") {
  std::uint8_t d[8] = {0, 0x05, 0x34, 0x12, 0x04, 0x29, 0xA0, 0x0F};
  for (std::uint32_t id : {0x0000u, 0x1100u, 0x1101u, 0x1700u, 0xFFFFu, 0xA55Au})
    CHECK(e2e_crc(d, static_cast<std::uint16_t>(id)) == ref_e2e(d, static_cast<std::uint16_t>(id)));
  // Different data IDs give different CRCs for the same payload (here: all six protocol IDs).
  for (std::size_t i = 0; i < kMessageCount; ++i)
    for (std::size_t j = i + 1; j < kMessageCount; ++j)
      CHECK(e2e_crc(d, kMessages[i].data_id) != e2e_crc(d, kMessages[j].data_id));
}

TEST_CASE("E2E reference frames (computed outside C++)", "[can][crc][e2e]") {
  // ApexState{running, seq 0x1234, y 1.05, xd 0.5}, counter 5 -> 77 05 34 12 04 29 A0 0F
  ApexState m;
  m.apex_seq = 0x1234;
  m.y = 1.05;
  m.xd = 0.5;
  const Frame f = encode(m, 5);
  const std::uint8_t expect[8] = {0x77, 0x05, 0x34, 0x12, 0x04, 0x29, 0xA0, 0x0F};
  CHECK(f.id == 0x100u);
  CHECK(f.dlc == 8);
  for (int i = 0; i < 8; ++i) CHECK(f.data[i] == expect[i]);
  // All-zero ApexState, counter 0 -> BA 00 00 00 00 00 00 00
  const Frame z = encode(ApexState{}, 0);
  CHECK(z.data[0] == 0xBA);
  for (int i = 1; i < 8; ++i) CHECK(z.data[i] == 0);
}
