// Linux SocketCAN transport for fmp::can::Frame: a raw CAN socket bound to one interface
// (vcan0, can0, ... unchanged), non-blocking, every wait bounded by poll() with a timeout.
// No heap in send/receive; no exceptions; errors are statuses (errno kept for diagnostics).
//
//   fmp::platform::SocketCan bus;
//   if (bus.open("vcan0") != CanIoStatus::ok) { ... bus.last_errno() ... }
//   fmp::can::Frame f; fmp::platform::RxMeta meta;
//   switch (bus.receive(f, meta, /*timeout_ms=*/5)) {
//     case CanIoStatus::ok:        ... f, meta.kernel_time_us ...
//     case CanIoStatus::timeout:   ... nothing arrived in 5 ms ...
//     case CanIoStatus::bus_error: ... meta.error_class (CAN_ERR_* bits), frame is the error frame
//     default:                     ... socket trouble ...
//   }
//   bus.send(fmp::can::encode(msg, counter), /*timeout_ms=*/2);
#pragma once
#include <cstddef>
#include <cstdint>

#include "fmp/can/frame.hpp"

namespace fmp::platform {

enum class CanIoStatus : std::uint8_t {
  ok = 0,
  timeout = 1,            // nothing to receive / no room to send within the timeout
  not_open = 2,
  no_such_interface = 3,  // the interface name does not exist
  socket_error = 4,       // socket()/setsockopt() failed (e.g. no AF_CAN in this kernel)
  bind_error = 5,
  send_error = 6,         // write failed for another reason (interface down, ...)
  receive_error = 7,
  bus_error = 8,          // an error frame arrived (controller/bus problem); meta.error_class
  unsupported_frame = 9,  // a frame this transport cannot represent (e.g. CAN FD) was skipped
  bad_frame = 10,         // send() refused a frame (dlc > 8, id too wide)
  interface_down = 11,    // the interface is administratively down (ENETDOWN): the socket stays
                          // bound and works again once the interface is up; retry later
};

constexpr const char* to_string(CanIoStatus s) noexcept {
  switch (s) {
    case CanIoStatus::ok: return "ok";
    case CanIoStatus::timeout: return "timeout";
    case CanIoStatus::not_open: return "not_open";
    case CanIoStatus::no_such_interface: return "no_such_interface";
    case CanIoStatus::socket_error: return "socket_error";
    case CanIoStatus::bind_error: return "bind_error";
    case CanIoStatus::send_error: return "send_error";
    case CanIoStatus::receive_error: return "receive_error";
    case CanIoStatus::bus_error: return "bus_error";
    case CanIoStatus::unsupported_frame: return "unsupported_frame";
    case CanIoStatus::bad_frame: return "bad_frame";
    case CanIoStatus::interface_down: return "interface_down";
  }
  return "unknown";
}

struct RxMeta {
  std::uint64_t kernel_time_us = 0;  // SO_TIMESTAMP reception time, CLOCK_REALTIME (0: none)
  std::uint64_t mono_time_us = 0;    // CLOCK_MONOTONIC when the frame was read from the socket
  std::uint32_t error_class = 0;     // CAN_ERR_* bits when the status is bus_error
  std::uint32_t dropped_total = 0;   // kernel receive-queue overflow count (SO_RXQ_OVFL)
};

struct SocketCanOptions {
  bool receive_own_messages = false;  // CAN_RAW_RECV_OWN_MSGS
  bool loopback = true;               // CAN_RAW_LOOPBACK: other local sockets see our frames
  bool error_frames = true;           // deliver error frames (as bus_error)
  int rcvbuf_bytes = 0;               // SO_RCVBUF (0: kernel default)
  int sndbuf_bytes = 0;               // SO_SNDBUF (0: kernel default)
  // Optional kernel filter: only these standard identifiers are received (nullptr: all).
  const std::uint32_t* filter_ids = nullptr;
  std::size_t filter_count = 0;
};

class SocketCan {
 public:
  SocketCan() noexcept = default;
  ~SocketCan();
  SocketCan(const SocketCan&) = delete;
  SocketCan& operator=(const SocketCan&) = delete;
  SocketCan(SocketCan&& o) noexcept;
  SocketCan& operator=(SocketCan&& o) noexcept;

  // Opens a raw CAN socket on `ifname` (at most IFNAMSIZ-1 chars). Closes any previous one.
  CanIoStatus open(const char* ifname, const SocketCanOptions& opt = SocketCanOptions{}) noexcept;
  void close() noexcept;
  bool is_open() const noexcept { return fd_ >= 0; }
  int fd() const noexcept { return fd_; }  // for an external poll() over several sources

  // Sends one classical frame. If the socket buffer is full, waits up to timeout_ms (0: not
  // at all) for room, then returns timeout. Never blocks longer.
  CanIoStatus send(const can::Frame& f, int timeout_ms = 0) noexcept;

  // Receives one frame, waiting up to timeout_ms (0: poll once). timeout_ms is clamped to
  // [0, 60000]: there is no unbounded wait.
  CanIoStatus receive(can::Frame& f, RxMeta& meta, int timeout_ms) noexcept;

  int last_errno() const noexcept { return errno_; }
  std::uint32_t rx_dropped() const noexcept { return dropped_; }

  static std::uint64_t monotonic_us() noexcept;
  static std::uint64_t realtime_us() noexcept;

 private:
  int fd_ = -1;
  int errno_ = 0;
  std::uint32_t dropped_ = 0;
};

}  // namespace fmp::platform
