#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

#include "fmp/can/can.hpp"

using namespace fmp::can;

namespace {
// Physical values of a signal at every raw step.
template <class F>
void sweep(const SignalSpec& s, F f) {
  for (std::int64_t r = raw_min(s); r <= raw_max(s); ++r) f(physical(s, r), r);
}
bool near(double a, double b, const SignalSpec& s) { return std::fabs(a - b) <= s.factor * 1e-6; }
// The k-th raw value of a signal's range, k taken modulo the range size (any sign of k).
double pick(const SignalSpec& s, std::int64_t k) {
  const std::int64_t n = raw_max(s) - raw_min(s) + 1;
  return physical(s, raw_min(s) + ((k % n) + n) % n);
}
}  // namespace

TEST_CASE("ApexState round-trips over its whole range", "[can][messages]") {
  namespace L = layout::apex_state;
  bool ok = true;
  std::uint16_t seq = 0;
  sweep(L::y, [&](double y, std::int64_t r) {
    ApexState m;
    m.y = y;
    m.xd = pick(L::xd, r * 7);
    m.apex_seq = seq;
    seq = static_cast<std::uint16_t>(seq * 31u + 17u);
    m.mode = static_cast<ApexMode>(r % 3);
    const std::uint8_t c = static_cast<std::uint8_t>(r % 16);
    ApexState out;
    std::uint8_t cout = 99;
    if (decode(encode(m, c), out, cout) != DecodeStatus::ok) ok = false;
    if (!near(out.y, m.y, L::y) || !near(out.xd, m.xd, L::xd) || out.apex_seq != m.apex_seq ||
        out.mode != m.mode || cout != c)
      ok = false;
  });
  sweep(L::xd, [&](double xd, std::int64_t) {
    ApexState m;
    m.xd = xd;
    m.y = 1.0;
    ApexState out;
    if (decode(encode(m, 0), out) != DecodeStatus::ok || !near(out.xd, xd, L::xd)) ok = false;
  });
  CHECK(ok);
  // Off-grid values come back within half a step.
  ApexState m;
  m.y = 1.23456789;
  m.xd = -0.98765432;
  ApexState out;
  REQUIRE(decode(encode(m, 1), out) == DecodeStatus::ok);
  CHECK(std::fabs(out.y - m.y) <= L::y.factor / 2);
  CHECK(std::fabs(out.xd - m.xd) <= L::xd.factor / 2);
}

TEST_CASE("PlannedAction round-trips over its whole range", "[can][messages]") {
  namespace L = layout::planned_action;
  bool ok = true;
  sweep(L::alpha, [&](double a, std::int64_t r) {
    PlannedAction m;
    m.alpha = a;
    m.delta_l = pick(L::delta_l, r * 13);
    m.apex_seq = static_cast<std::uint16_t>(r * 3);
    m.source = static_cast<ActionSource>(r & 3);
    m.fallback = (r & 4) != 0;
    PlannedAction out;
    std::uint8_t c = 0;
    if (decode(encode(m, static_cast<std::uint8_t>(r & 15)), out, c) != DecodeStatus::ok) ok = false;
    if (!near(out.alpha, m.alpha, L::alpha) || !near(out.delta_l, m.delta_l, L::delta_l) ||
        out.apex_seq != m.apex_seq || out.source != m.source || out.fallback != m.fallback ||
        c != (r & 15))
      ok = false;
  });
  sweep(L::delta_l, [&](double dl, std::int64_t) {
    PlannedAction m;
    m.delta_l = dl;
    PlannedAction out;
    if (decode(encode(m, 0), out) != DecodeStatus::ok || !near(out.delta_l, dl, L::delta_l)) ok = false;
  });
  CHECK(ok);
}

TEST_CASE("GoalCommand round-trips over its whole range", "[can][messages]") {
  namespace L = layout::goal_command;
  bool ok = true;
  sweep(L::xd_goal, [&](double xd, std::int64_t r) {
    GoalCommand m;
    m.xd_goal = xd;
    m.y_goal = pick(L::y_goal, r * 11);
    m.goal_id = static_cast<std::uint16_t>(r);
    m.horizon = static_cast<std::uint8_t>(r & 15);
    GoalCommand out;
    if (decode(encode(m, 9), out) != DecodeStatus::ok || !near(out.xd_goal, m.xd_goal, L::xd_goal) ||
        !near(out.y_goal, m.y_goal, L::y_goal) || out.goal_id != m.goal_id || out.horizon != m.horizon)
      ok = false;
  });
  CHECK(ok);
}

TEST_CASE("PlannerStatus round-trips over its whole range", "[can][messages]") {
  namespace L = layout::planner_status;
  bool ok = true;
  sweep(L::min_margin, [&](double mm, std::int64_t r) {
    PlannerStatus m;
    m.min_margin = mm;
    m.status = static_cast<fmp::Status>((r + 16000) % 9);
    m.apex_seq_lo = static_cast<std::uint8_t>(r & 0xFF);
    m.iterations = static_cast<std::uint8_t>((r * 7) & 0xFF);
    m.solve_time_us = static_cast<std::uint16_t>(r * 5);
    m.fallback = (r & 1) != 0;
    PlannerStatus out;
    if (decode(encode(m, 2), out) != DecodeStatus::ok || !near(out.min_margin, mm, L::min_margin) ||
        out.status != m.status || out.apex_seq_lo != m.apex_seq_lo ||
        out.iterations != m.iterations || out.solve_time_us != m.solve_time_us ||
        out.fallback != m.fallback)
      ok = false;
  });
  for (int s = 0; s <= 8; ++s) {
    PlannerStatus m;
    m.status = static_cast<fmp::Status>(s);
    PlannerStatus out;
    REQUIRE(decode(encode(m, 0), out) == DecodeStatus::ok);
    CHECK(out.status == m.status);
  }
  CHECK(ok);
}

TEST_CASE("Heartbeats round-trip, and the two sides are distinct messages", "[can][messages]") {
  PlannerHeartbeat p;
  p.state = NodeState::degraded;
  p.uptime_ms = 4294967295u;
  p.rx_errors = 65535;
  PlannerHeartbeat po;
  REQUIRE(decode(encode(p, 15), po) == DecodeStatus::ok);
  CHECK(po.state == NodeState::degraded);
  CHECK(po.uptime_ms == 4294967295u);
  CHECK(po.rx_errors == 65535);
  PlantHeartbeat q;
  q.state = NodeState::operational;
  q.uptime_ms = 123456789;
  PlantHeartbeat qo;
  REQUIRE(decode(encode(q, 0), qo) == DecodeStatus::ok);
  CHECK(qo.uptime_ms == 123456789u);
  // A planner heartbeat with its id rewritten to the plant's fails the CRC (different data ID).
  Frame f = encode(p, 1);
  f.id = PlantHeartbeat::kId;
  CHECK(decode(f, qo) == DecodeStatus::crc_mismatch);
}

TEST_CASE("decode rejects wrong id, length, extended and remote frames", "[can][messages]") {
  ApexState out;
  Frame f = encode(ApexState{ApexMode::running, 1, 1.0, 0.0}, 0);
  REQUIRE(decode(f, out) == DecodeStatus::ok);
  Frame g = f;
  g.id = 0x101;
  CHECK(decode(g, out) == DecodeStatus::wrong_id);
  g = f;
  g.extended = true;
  CHECK(decode(g, out) == DecodeStatus::wrong_id);
  g = f;
  g.remote = true;
  CHECK(decode(g, out) == DecodeStatus::wrong_id);
  for (std::uint8_t dlc = 0; dlc < 8; ++dlc) {
    g = f;
    g.dlc = dlc;
    CHECK(decode(g, out) == DecodeStatus::wrong_length);
  }
  CHECK(find_message(f) == &kMessages[0]);
  g = f;
  g.id = 0x555;
  CHECK(find_message(g) == nullptr);
}

TEST_CASE("every single-bit corruption of every message is detected", "[can][messages][e2e]") {
  const Frame frames[] = {
      encode(ApexState{ApexMode::running, 4711, 1.05, 0.5}, 3),
      encode(PlannedAction{true, ActionSource::max_margin, 4711, 0.189, 0.0335}, 4),
      encode(GoalCommand{4, 2, 1.1, -0.25}, 5),
      encode(PlannerStatus{fmp::Status::iteration_limit, 0x67, 12, 850, 0.051, true}, 6),
      encode(PlannerHeartbeat{}, 7),
      encode(PlantHeartbeat{}, 8),
  };
  for (const Frame& f : frames) {
    for (int bit = 0; bit < 64; ++bit) {
      Frame g = f;
      g.data[bit / 8] = static_cast<std::uint8_t>(g.data[bit / 8] ^ (1u << (bit % 8)));
      INFO("id " << f.id << " bit " << bit);
      REQUIRE(!e2e_crc_ok(g.data, find_message(f)->data_id));
    }
    // Also every double-bit error within one byte (the CRC's burst guarantee).
    for (int byte = 0; byte < 8; ++byte)
      for (int a = 0; a < 8; ++a)
        for (int b = a + 1; b < 8; ++b) {
          Frame g = f;
          g.data[byte] = static_cast<std::uint8_t>(g.data[byte] ^ (1u << a) ^ (1u << b));
          REQUIRE(!e2e_crc_ok(g.data, find_message(f)->data_id));
        }
  }
  ApexState out;
  Frame g = frames[0];
  g.data[5] ^= 0x10;
  CHECK(decode(g, out) == DecodeStatus::crc_mismatch);
}

TEST_CASE("a frame with a valid CRC but an out-of-range signal is out_of_range", "[can][messages]") {
  Frame f = encode(ApexState{ApexMode::running, 1, 1.0, 0.0}, 0);
  insert_bits(f.data, layout::apex_state::y, 20001);  // y = 2.0001 > 2
  e2e_protect(f.data, ApexState::kDataId, 0);
  ApexState out;
  out.y = -7;
  CHECK(decode(f, out) == DecodeStatus::out_of_range);
  CHECK(out.y == -7);  // untouched
  insert_bits(f.data, layout::apex_state::y, 20000);
  insert_bits(f.data, layout::apex_state::mode, 3);  // undefined mode
  e2e_protect(f.data, ApexState::kDataId, 0);
  CHECK(decode(f, out) == DecodeStatus::out_of_range);

  Frame s = encode(PlannerStatus{}, 0);
  insert_bits(s.data, layout::planner_status::status, 9);  // no such fmp::Status
  e2e_protect(s.data, PlannerStatus::kDataId, 0);
  PlannerStatus ps;
  CHECK(decode(s, ps) == DecodeStatus::out_of_range);

  Frame a = encode(PlannedAction{}, 0);
  insert_bits(a.data, layout::planned_action::alpha, -20001);
  e2e_protect(a.data, PlannedAction::kDataId, 0);
  PlannedAction pa;
  CHECK(decode(a, pa) == DecodeStatus::out_of_range);

  Frame h = encode(PlannerHeartbeat{}, 0);
  insert_bits(h.data, layout::heartbeat::state, 3);  // no such NodeState
  e2e_protect(h.data, PlannerHeartbeat::kDataId, 0);
  PlannerHeartbeat ph;
  CHECK(decode(h, ph) == DecodeStatus::out_of_range);
}

TEST_CASE("encode saturates instead of wrapping", "[can][messages]") {
  PlannedAction m;
  m.alpha = 5.0;
  m.delta_l = -1.0;
  PlannedAction out;
  REQUIRE(decode(encode(m, 0), out) == DecodeStatus::ok);
  CHECK(out.alpha == Approx(1.0));
  CHECK(out.delta_l == Approx(-0.3));
  ApexState s;
  s.y = std::nan("");
  s.xd = -1e300;
  ApexState so;
  REQUIRE(decode(encode(s, 0), so) == DecodeStatus::ok);
  CHECK(so.y == 0.0);
  CHECK(so.xd == Approx(-4.0));
  PlannerStatus st;
  st.min_margin = 9.0;
  PlannerStatus sto;
  REQUIRE(decode(encode(st, 0), sto) == DecodeStatus::ok);
  CHECK(sto.min_margin == Approx(1.6));
}
