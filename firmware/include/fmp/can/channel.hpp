// Per-message send and receive state, the glue a node or plant needs on top of
// encode/decode/E2E: one TxChannel per message it sends, one RxChannel per message it reads.
//
//   RxChannel<ApexState> state{E2EConfig{3, 200000, 50000}};
//   if (frame.id == ApexState::kId) {
//     RxResult r = state.on_frame(frame, rx_time_us, now_us);
//     if (r.usable()) replan(state.latest());      // else: counted in state.rejected()
//   }
//   if (!state.fresh(now_us)) ... fallback ...
#pragma once
#include <cstdint>

#include "fmp/can/e2e.hpp"
#include "fmp/can/frame.hpp"
#include "fmp/can/messages.hpp"

namespace fmp::can {

struct RxResult {
  DecodeStatus decode = DecodeStatus::wrong_id;
  E2EStatus e2e = E2EStatus::wrong_sequence;  // meaningful only when decode == ok
  constexpr bool usable() const noexcept { return decode == DecodeStatus::ok && fmp::can::usable(e2e); }
};

template <class Msg>
class RxChannel {
 public:
  constexpr RxChannel() noexcept = default;
  constexpr explicit RxChannel(const E2EConfig& cfg) noexcept : e2e_(cfg) {}

  // Feed every frame with Msg::kId (others return wrong_id and are not counted).
  constexpr RxResult on_frame(const Frame& f, std::uint64_t rx_time_us, std::uint64_t now_us) noexcept {
    RxResult r;
    Msg m{};
    std::uint8_t counter = 0;
    r.decode = decode(f, m, counter);
    if (r.decode == DecodeStatus::wrong_id) return r;
    if (r.decode != DecodeStatus::ok) {
      ++decode_errors_[static_cast<unsigned>(r.decode)];
      return r;
    }
    decoded_ = m;
    r.e2e = e2e_.check(counter, rx_time_us, now_us);
    if (fmp::can::usable(r.e2e)) {
      latest_ = m;
      latest_time_us_ = rx_time_us;
      has_value_ = true;
      ++accepted_;
    } else {
      ++e2e_rejected_;
    }
    return r;
  }

  constexpr bool has_value() const noexcept { return has_value_; }
  constexpr const Msg& latest() const noexcept { return latest_; }
  // The last frame that decoded (CRC and ranges good), whatever its E2E verdict: a receiver
  // that still wants a stale value's content reads it here.
  constexpr const Msg& last_decoded() const noexcept { return decoded_; }
  constexpr std::uint64_t latest_time_us() const noexcept { return latest_time_us_; }
  // A usable value exists and the last in-sequence frame is within the E2E timeout.
  constexpr bool fresh(std::uint64_t now_us) const noexcept {
    return has_value_ && !e2e_.timed_out(now_us);
  }

  constexpr std::uint32_t accepted() const noexcept { return accepted_; }
  constexpr std::uint32_t decode_errors(DecodeStatus s) const noexcept {
    return decode_errors_[static_cast<unsigned>(s)];
  }
  constexpr std::uint32_t e2e_rejected() const noexcept { return e2e_rejected_; }
  // Frames of this id that were not used (bad length/CRC/range, repeated, out of order, stale).
  constexpr std::uint32_t rejected() const noexcept {
    std::uint32_t n = e2e_rejected_;
    for (std::uint32_t c : decode_errors_) n += c;
    return n;
  }
  constexpr const E2EChecker& e2e() const noexcept { return e2e_; }
  // Forgets the counter sequence and its timing (the next frame is `initial`): for a receiver
  // whose clock stepped, or whose sender restarted. Counts and the latest value are kept.
  constexpr void restart_sequence() noexcept { e2e_.reset(); }

 private:
  E2EChecker e2e_{};
  Msg latest_{}, decoded_{};
  std::uint64_t latest_time_us_ = 0;
  bool has_value_ = false;
  std::uint32_t accepted_ = 0;
  std::uint32_t e2e_rejected_ = 0;
  std::uint32_t decode_errors_[5] = {0, 0, 0, 0, 0};
};

template <class Msg>
class TxChannel {
 public:
  // The frame for the next transmission of `m` (advances the counter: call once per send).
  constexpr Frame make(const Msg& m) noexcept { return encode(m, counter_.next()); }

 private:
  TxCounter counter_{};
};

}  // namespace fmp::can
