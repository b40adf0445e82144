// A classical CAN frame as the firmware sees it: transport-neutral, 8 data bytes at most.
// The SocketCAN transport (firmware/platform/linux) converts to and from struct can_frame;
// a microcontroller driver does the same with its mailbox registers.
#pragma once
#include <cstdint>

namespace fmp::can {

inline constexpr std::uint8_t kMaxDlc = 8;
inline constexpr std::uint32_t kStandardIdMask = 0x7FFu;    // 11-bit identifier
inline constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFFu;  // 29-bit identifier

struct Frame {
  std::uint32_t id = 0;        // 11-bit (standard) or 29-bit (extended) identifier, no flags
  bool extended = false;       // true: 29-bit identifier (never used by this protocol)
  bool remote = false;         // remote transmission request (never used by this protocol)
  std::uint8_t dlc = 0;        // 0..8 data bytes
  std::uint8_t data[kMaxDlc] = {0, 0, 0, 0, 0, 0, 0, 0};
};

constexpr bool operator==(const Frame& a, const Frame& b) noexcept {
  if (a.id != b.id || a.extended != b.extended || a.remote != b.remote || a.dlc != b.dlc)
    return false;
  for (std::uint8_t i = 0; i < a.dlc && i < kMaxDlc; ++i)
    if (a.data[i] != b.data[i]) return false;
  return true;
}
constexpr bool operator!=(const Frame& a, const Frame& b) noexcept { return !(a == b); }

}  // namespace fmp::can
