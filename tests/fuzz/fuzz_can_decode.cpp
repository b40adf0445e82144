// Fuzzes the bus protocol receive path: decode() of every message and RxChannel (E2E).
//
// Input: a 4-byte E2E configuration, then 13-byte records, one frame each:
//   flags, id lo, id hi, dlc (any value, > 8 included), data[8], time step.
// flags bits 0-2 pick the identifier (0-5: a protocol message, 6-7: id from the record),
// bit 3 extended, bit 4 remote, bit 5 "seal": the CRC is recomputed for the picked message,
// so the range checks behind the CRC get exercised too (a random CRC passes 1 time in 256).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fmp/can/can.hpp"
#include "fuzz_support.hpp"

using namespace fmp::can;

namespace {

constexpr std::size_t kRecordBytes = 13;

// What decode() must answer, worked out from the message table alone (id, dlc, CRC, raw
// ranges of every signal after the E2E header).
DecodeStatus expected_status(const Frame& f, const MessageSpec& spec) {
  if (f.extended || f.remote || f.id != spec.id) return DecodeStatus::wrong_id;
  if (f.dlc != 8) return DecodeStatus::wrong_length;
  if (!e2e_crc_ok(f.data, spec.data_id)) return DecodeStatus::crc_mismatch;
  for (std::size_t i = 2; i < spec.signal_count; ++i)
    if (!raw_in_range(spec.signals[i], extract_bits(f.data, spec.signals[i])))
      return DecodeStatus::out_of_range;
  return DecodeStatus::ok;
}

// Decoded physical values sit inside the declared range (up to the double rounding of
// raw * factor, far below half a step).
bool within(const SignalSpec& s, double v) {
  const double slack = s.factor * 1e-6;
  return std::isfinite(v) && v >= s.min - slack && v <= s.max + slack;
}

bool values_in_range(const ApexState& m) {
  namespace L = layout::apex_state;
  return static_cast<unsigned>(m.mode) <= 2 && within(L::y, m.y) && within(L::xd, m.xd);
}
bool values_in_range(const PlannedAction& m) {
  namespace L = layout::planned_action;
  return static_cast<unsigned>(m.source) <= 3 && within(L::alpha, m.alpha) &&
         within(L::delta_l, m.delta_l);
}
bool values_in_range(const GoalCommand& m) {
  namespace L = layout::goal_command;
  return m.horizon <= 15 && within(L::y_goal, m.y_goal) && within(L::xd_goal, m.xd_goal);
}
bool values_in_range(const PlannerStatus& m) {
  return static_cast<unsigned>(m.status) <= 8 && within(layout::planner_status::min_margin, m.min_margin);
}
bool values_in_range(const Heartbeat& m) { return static_cast<unsigned>(m.state) <= 2; }

// A message with in-range, non-default values, to see that a failed decode leaves it alone:
// 0x5A bytes with every signal's raw value saturated into its declared range.
template <class Msg>
Msg sentinel(const MessageSpec& spec) {
  Frame f = encode(Msg{}, 0);
  for (std::uint8_t& b : f.data) b = 0x5A;
  for (std::size_t i = 2; i < spec.signal_count; ++i)
    insert_bits(f.data, spec.signals[i], saturate_raw(spec.signals[i], extract_bits(f.data, spec.signals[i])));
  e2e_protect(f.data, Msg::kDataId, 7);
  Msg m{};
  std::uint8_t counter = 0;
  if (decode(f, m, counter) != DecodeStatus::ok) fmp::fuzz::invariant_failed("sentinel frame", __FILE__, __LINE__);
  return m;
}

template <class Msg>
void check_decode(const Frame& f, const MessageSpec& spec) {
  static const Msg untouched = sentinel<Msg>(spec);
  Msg m = untouched;
  std::uint8_t counter = 0xAA;
  const DecodeStatus st = decode(f, m, counter);
  FMP_FUZZ_CHECK(st == expected_status(f, spec));
  Msg m2 = untouched;
  FMP_FUZZ_CHECK(decode(f, m2) == st);  // the overload without a counter agrees
  if (st != DecodeStatus::ok) {
    // Outputs are written only on success.
    FMP_FUZZ_CHECK(counter == 0xAA);
    FMP_FUZZ_CHECK(encode(m, 0) == encode(untouched, 0));
    return;
  }
  FMP_FUZZ_CHECK(counter == read_counter(f.data));
  FMP_FUZZ_CHECK(values_in_range(m));
  // The signals cover all 64 bits and every in-range raw value is a physical value that
  // encodes back to itself, so an accepted frame re-encodes to exactly its own bytes.
  FMP_FUZZ_CHECK(encode(m, counter) == f);
  FMP_FUZZ_CHECK(find_message(f) == &spec);
}

// RxChannel plus what the harness can predict of the E2E verdicts on its own.
template <class Msg>
struct ChannelProbe {
  RxChannel<Msg> channel;
  E2EConfig cfg;
  std::uint32_t fed = 0;       // frames with this id (not wrong_id)
  std::uint32_t decoded = 0;   // of those, decode ok
  bool ref_known = false;      // ref_counter is the checker's last in-sequence counter
  std::uint8_t ref_counter = 0;

  explicit ChannelProbe(const E2EConfig& c) : channel(c), cfg(c) {}

  void feed(const Frame& f, std::uint64_t rx_time_us, std::uint64_t now_us) {
    const bool had_value = channel.has_value();
    const Msg before = channel.latest();
    const std::uint64_t last_time = channel.e2e().last_time_us();
    const bool synced = channel.e2e().synchronised();
    Msg m{};
    std::uint8_t counter = 0;
    const DecodeStatus st = decode(f, m, counter);
    const RxResult r = channel.on_frame(f, rx_time_us, now_us);
    FMP_FUZZ_CHECK(r.decode == st);
    if (st == DecodeStatus::wrong_id) {
      FMP_FUZZ_CHECK(channel.has_value() == had_value);
      return;
    }
    ++fed;
    FMP_FUZZ_CHECK(channel.accepted() + channel.rejected() == fed);
    if (st != DecodeStatus::ok) {
      FMP_FUZZ_CHECK(!r.usable());
      FMP_FUZZ_CHECK(encode(channel.latest(), 0) == encode(before, 0));
      return;
    }
    ++decoded;
    std::uint32_t verdicts = 0;
    for (unsigned s = 0; s < 6; ++s) verdicts += channel.e2e().count(static_cast<E2EStatus>(s));
    FMP_FUZZ_CHECK(verdicts == decoded);
    FMP_FUZZ_CHECK(encode(channel.last_decoded(), 0) == encode(m, 0));

    const bool too_old = cfg.max_age_us != 0 && now_us > rx_time_us && now_us - rx_time_us > cfg.max_age_us;
    FMP_FUZZ_CHECK((r.e2e == E2EStatus::stale) == too_old);
    const bool gap = cfg.timeout_us != 0 && rx_time_us > last_time && rx_time_us - last_time > cfg.timeout_us;
    if (!too_old) FMP_FUZZ_CHECK((r.e2e == E2EStatus::initial) == (!synced || gap));
    if (!too_old && synced && !gap && ref_known) {
      const unsigned delta = (counter + 16u - ref_counter) % 16u;
      switch (r.e2e) {
        case E2EStatus::ok: FMP_FUZZ_CHECK(delta == 1); break;
        case E2EStatus::ok_some_lost: FMP_FUZZ_CHECK(delta >= 2 && delta <= cfg.max_delta_counter); break;
        case E2EStatus::repeated: FMP_FUZZ_CHECK(delta == 0); break;
        case E2EStatus::wrong_sequence: FMP_FUZZ_CHECK(delta > cfg.max_delta_counter); break;
        default: FMP_FUZZ_CHECK(false);
      }
    }
    // Track the sequence the checker follows: every fresh verdict but `repeated` moves it to
    // this counter; a stale frame may or may not, so the reference is lost.
    if (too_old) {
      ref_known = false;
    } else if (r.e2e != E2EStatus::repeated) {
      ref_known = true;
      ref_counter = counter;
    }

    if (r.usable()) {
      FMP_FUZZ_CHECK(channel.has_value());
      FMP_FUZZ_CHECK(channel.latest_time_us() == rx_time_us);
      FMP_FUZZ_CHECK(encode(channel.latest(), 0) == encode(m, 0));
    } else {
      FMP_FUZZ_CHECK(channel.has_value() == had_value);
      FMP_FUZZ_CHECK(encode(channel.latest(), 0) == encode(before, 0));
    }
    if (channel.fresh(now_us)) FMP_FUZZ_CHECK(channel.has_value());
  }
};

struct Probes {
  ChannelProbe<ApexState> apex;
  ChannelProbe<PlannedAction> action;
  ChannelProbe<GoalCommand> goal;
  ChannelProbe<PlannerStatus> status;
  ChannelProbe<PlannerHeartbeat> planner_hb;
  ChannelProbe<PlantHeartbeat> plant_hb;
  explicit Probes(const E2EConfig& c) : apex(c), action(c), goal(c), status(c), planner_hb(c), plant_hb(c) {}
  void feed(const Frame& f, std::uint64_t rx, std::uint64_t now) {
    apex.feed(f, rx, now);
    action.feed(f, rx, now);
    goal.feed(f, rx, now);
    status.feed(f, rx, now);
    planner_hb.feed(f, rx, now);
    plant_hb.feed(f, rx, now);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fmp::fuzz::ByteCursor in(data, size);
  E2EConfig cfg;
  cfg.max_delta_counter = static_cast<std::uint8_t>(1 + in.u8() % 14);
  const std::uint8_t timing = in.u8();
  cfg.timeout_us = (timing & 0x0F) * 1000u;        // 0 (never) .. 15 ms
  cfg.max_age_us = (timing >> 4) * 500u;           // 0 (never) .. 7.5 ms
  std::uint64_t now = 1000000 + in.u16();
  (void)in.u8();  // reserved: keeps records aligned for the mutator's sake
  Probes probes(cfg);

  while (in.remaining() >= kRecordBytes) {
    const std::uint8_t flags = in.u8();
    const std::uint16_t raw_id = in.u16();
    Frame f;
    const unsigned pick = flags & 0x07u;
    f.id = pick < kMessageCount ? kMessages[pick].id : (raw_id & kStandardIdMask);
    f.extended = (flags & 0x08u) != 0;
    f.remote = (flags & 0x10u) != 0;
    if (f.extended) f.id = (static_cast<std::uint32_t>(raw_id) << 13 | f.id) & kExtendedIdMask;
    f.dlc = in.u8();
    for (std::uint8_t& b : f.data) b = in.u8();
    if ((flags & 0x20u) && pick < kMessageCount) f.data[0] = e2e_crc(f.data, kMessages[pick].data_id);
    // Time moves forward in steps of up to ~4 ms; the frame's age is up to ~8 ms.
    const std::uint8_t step = in.u8();
    now += (step & 0x3Fu) * 64u;
    const std::uint64_t age = (flags >> 6) * (step >> 6) * 1000u;
    const std::uint64_t rx_time = now - age;

    check_decode<ApexState>(f, kMessages[0]);
    check_decode<PlannedAction>(f, kMessages[1]);
    check_decode<GoalCommand>(f, kMessages[2]);
    check_decode<PlannerStatus>(f, kMessages[3]);
    check_decode<PlannerHeartbeat>(f, kMessages[4]);
    check_decode<PlantHeartbeat>(f, kMessages[5]);
    probes.feed(f, rx_time, now);
  }
  return 0;
}
