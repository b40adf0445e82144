// End-to-end protection in the manner of AUTOSAR E2E Profile 1 (CRC-8/SAE-J1850, 4-bit
// counter, 16-bit data ID, DataIDMode "both"), adapted to a 0..15 counter like Profile 2.
//
// Every protocol frame is 8 bytes:
//   byte 0          CRC   = CRC-8/SAE-J1850 over [data_id & 0xFF, data_id >> 8, byte 1..7]
//   byte 1 bits 0-3 Counter, 0..15, +1 per transmission of that message, wraps 15 -> 0
//   byte 1 bits 4-7 and bytes 2..7: the message's signals
// The data ID is per message (never sent), so a frame of one message type can never pass as
// another even if its identifier were altered; see messages.hpp for the values.
//
// The receiver: decode() checks id, length, CRC and ranges; E2EChecker then classifies the
// counter and the timing of each frame that decoded.
#pragma once
#include <cstdint>

#include "fmp/can/crc8.hpp"
#include "fmp/can/frame.hpp"

namespace fmp::can {

inline constexpr std::uint8_t kCounterModulo = 16;

constexpr std::uint8_t e2e_crc(const std::uint8_t (&data)[8], std::uint16_t data_id) noexcept {
  std::uint8_t st = kCrc8J1850Init;
  st = crc8_update(st, static_cast<std::uint8_t>(data_id & 0xFFu));
  st = crc8_update(st, static_cast<std::uint8_t>(data_id >> 8));
  st = crc8_update(st, &data[1], 7);
  return crc8_finish(st);
}

constexpr std::uint8_t read_counter(const std::uint8_t (&data)[8]) noexcept {
  return static_cast<std::uint8_t>(data[1] & 0x0Fu);
}

// Writes the counter (mod 16) into byte 1 and the CRC into byte 0. Call after the signals.
constexpr void e2e_protect(std::uint8_t (&data)[8], std::uint16_t data_id,
                           std::uint8_t counter) noexcept {
  data[1] = static_cast<std::uint8_t>((data[1] & 0xF0u) | (counter & 0x0Fu));
  data[0] = e2e_crc(data, data_id);
}

constexpr bool e2e_crc_ok(const std::uint8_t (&data)[8], std::uint16_t data_id) noexcept {
  return data[0] == e2e_crc(data, data_id);
}

// Sender side: one per message type.
struct TxCounter {
  std::uint8_t value = 0;
  // Returns the counter for this transmission and advances.
  constexpr std::uint8_t next() noexcept {
    const std::uint8_t c = value;
    value = static_cast<std::uint8_t>((value + 1u) % kCounterModulo);
    return c;
  }
};

enum class E2EStatus : std::uint8_t {
  ok = 0,              // counter advanced by exactly 1: use the data
  ok_some_lost = 1,    // counter advanced by 2..max_delta_counter: frames lost, use the data
  initial = 2,         // first frame, or first after a reception gap > timeout_us: use the data
  repeated = 3,        // same counter as the last frame: a duplicate, do not use
  wrong_sequence = 4,  // counter jumped back or too far (out of order / many lost): do not use;
                       // the checker re-synchronises on this frame
  stale = 5,           // frame older than max_age_us when checked (sat in a queue): do not use
};

constexpr bool usable(E2EStatus s) noexcept {
  return s == E2EStatus::ok || s == E2EStatus::ok_some_lost || s == E2EStatus::initial;
}

constexpr const char* to_string(E2EStatus s) noexcept {
  switch (s) {
    case E2EStatus::ok: return "ok";
    case E2EStatus::ok_some_lost: return "ok_some_lost";
    case E2EStatus::initial: return "initial";
    case E2EStatus::repeated: return "repeated";
    case E2EStatus::wrong_sequence: return "wrong_sequence";
    case E2EStatus::stale: return "stale";
  }
  return "unknown";
}

struct E2EConfig {
  // Largest accepted counter step (1..14). 1 accepts no loss; the default tolerates 2 lost.
  std::uint8_t max_delta_counter = 3;
  // A reception gap longer than this restarts counter tracking (status `initial`), because
  // the counter may have wrapped unseen. Also the limit used by timed_out(). 0 = never.
  std::uint64_t timeout_us = 0;
  // A frame whose reception timestamp is more than this before `now` is `stale`. 0 = never.
  std::uint64_t max_age_us = 0;
};

// Receiver side: one per message type. Holds no pointers; trivially copyable; resettable.
class E2EChecker {
 public:
  constexpr E2EChecker() noexcept = default;
  constexpr explicit E2EChecker(const E2EConfig& cfg) noexcept : cfg_(cfg) {}

  // Classifies one frame that passed decode(): `counter` from decode(), `rx_time_us` its
  // reception timestamp, `now_us` the current time (same clock; times must not run backwards
  // — a timestamp before the last one is treated as equal to it).
  constexpr E2EStatus check(std::uint8_t counter, std::uint64_t rx_time_us,
                            std::uint64_t now_us) noexcept {
    counter = static_cast<std::uint8_t>(counter & 0x0Fu);
    if (cfg_.max_age_us != 0 && now_us > rx_time_us && now_us - rx_time_us > cfg_.max_age_us) {
      // Too old to act on. Counter tracking still follows it, so the next fresh frame is ok.
      if (have_last_ && !gap_exceeded(rx_time_us)) {
        const std::uint8_t d = delta(counter);
        if (d != 0 && d <= cfg_.max_delta_counter) accept(counter, rx_time_us);
      } else {
        accept(counter, rx_time_us);
      }
      ++counts_[static_cast<unsigned>(E2EStatus::stale)];
      return E2EStatus::stale;
    }
    E2EStatus s = E2EStatus::initial;
    if (!have_last_ || gap_exceeded(rx_time_us)) {
      s = E2EStatus::initial;
      accept(counter, rx_time_us);
    } else {
      const std::uint8_t d = delta(counter);
      if (d == 0) {
        s = E2EStatus::repeated;  // state unchanged
      } else if (d == 1) {
        s = E2EStatus::ok;
        accept(counter, rx_time_us);
      } else if (d <= cfg_.max_delta_counter) {
        s = E2EStatus::ok_some_lost;
        lost_ += static_cast<std::uint32_t>(d - 1u);
        accept(counter, rx_time_us);
      } else {
        s = E2EStatus::wrong_sequence;
        accept(counter, rx_time_us);  // re-synchronise on this frame
      }
    }
    ++counts_[static_cast<unsigned>(s)];
    return s;
  }

  // No frame accepted into the counter sequence for longer than timeout_us (or none ever):
  // the last value is too old to use.
  constexpr bool timed_out(std::uint64_t now_us) const noexcept {
    if (!have_last_) return true;
    return cfg_.timeout_us != 0 && now_us > last_time_us_ && now_us - last_time_us_ > cfg_.timeout_us;
  }

  constexpr void reset() noexcept {
    have_last_ = false;
    last_counter_ = 0;
    last_time_us_ = 0;
  }

  constexpr bool synchronised() const noexcept { return have_last_; }
  constexpr std::uint64_t last_time_us() const noexcept { return last_time_us_; }
  // How many frames got each status (index = E2EStatus value), and frames inferred lost.
  constexpr std::uint32_t count(E2EStatus s) const noexcept {
    return counts_[static_cast<unsigned>(s)];
  }
  constexpr std::uint32_t lost_frames() const noexcept { return lost_; }
  constexpr const E2EConfig& config() const noexcept { return cfg_; }

 private:
  constexpr std::uint8_t delta(std::uint8_t counter) const noexcept {
    return static_cast<std::uint8_t>((counter + kCounterModulo - last_counter_) % kCounterModulo);
  }
  constexpr bool gap_exceeded(std::uint64_t t) const noexcept {
    return cfg_.timeout_us != 0 && t > last_time_us_ && t - last_time_us_ > cfg_.timeout_us;
  }
  constexpr void accept(std::uint8_t counter, std::uint64_t t) noexcept {
    have_last_ = true;
    last_counter_ = counter;
    if (t > last_time_us_) last_time_us_ = t;
  }

  E2EConfig cfg_{};
  bool have_last_ = false;
  std::uint8_t last_counter_ = 0;
  std::uint64_t last_time_us_ = 0;
  std::uint32_t counts_[6] = {0, 0, 0, 0, 0, 0};
  std::uint32_t lost_ = 0;
};

}  // namespace fmp::can
