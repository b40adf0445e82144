// Two-process SocketCAN exercise of the bus layer, run on vcan0 (in the guest kernel when the
// host has no CAN):
//   hil_can_peer node  --iface vcan0            answers every usable ApexState with a
//                                               PlannedAction + PlannerStatus, like the planner
//   hil_can_peer plant --iface vcan0 --count N  publishes N apex states with injected faults
//                                               (dropped, duplicated, corrupted frames) and
//                                               checks every answer and every silence
//   hil_can_peer decode-log FILE                decodes a `candump -L` log with the protocol
// Exit status 0 = all checks passed. This is test code, not firmware: it may use the heap.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fmp/can/can.hpp"
#include "fmp/platform/socketcan.hpp"

using namespace fmp::can;
using fmp::platform::CanIoStatus;
using fmp::platform::RxMeta;
using fmp::platform::SocketCan;

namespace {

const char* arg(int argc, char** argv, const char* name, const char* def) {
  for (int i = 2; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return argv[i + 1];
  return def;
}

// The node's deterministic "plan": the plant recomputes it from the same quantised state.
PlannedAction answer_for(const ApexState& s) {
  PlannedAction a;
  a.apex_seq = s.apex_seq;
  a.alpha = std::max(-0.6, std::min(0.6, 0.2 * s.xd + 0.01));
  a.delta_l = 0.1 * (s.y - 1.0);
  a.fallback = (s.apex_seq % 7) == 3;
  a.source = a.fallback ? ActionSource::max_margin : ActionSource::plan;
  return a;
}

ApexState state_for(std::uint32_t k) {
  ApexState s;
  s.apex_seq = static_cast<std::uint16_t>(k);
  s.y = 0.8 + 0.4 * std::fabs(std::sin(0.37 * k));
  s.xd = std::cos(0.11 * k);
  return s;
}

// Faults the plant injects into its own ApexState stream, by apex index.
enum class Fault { none, drop, duplicate, corrupt_then_good, corrupt_only };
Fault fault_for(std::uint32_t k) {
  if (k < 5) return Fault::none;
  switch (k % 50) {
    case 17: return Fault::drop;
    case 29: return Fault::duplicate;
    case 41: return Fault::corrupt_then_good;
    case 5: return Fault::corrupt_only;
    default: return Fault::none;
  }
}

int open_bus(SocketCan& bus, const char* iface) {
  // Receive the protocol's identifiers only, as planner_node does: a kernel acceptance filter
  // keeps a cangen flood on foreign IDs from overflowing the socket (junk on our own IDs
  // still arrives and must be rejected by CRC, length and counter checks).
  static constexpr std::uint32_t kProtocolIds[] = {
      fmp::can::ApexState::kId,     fmp::can::PlannedAction::kId,    fmp::can::GoalCommand::kId,
      fmp::can::PlannerStatus::kId, fmp::can::PlannerHeartbeat::kId, fmp::can::PlantHeartbeat::kId};
  fmp::platform::SocketCanOptions opt;
  opt.rcvbuf_bytes = 1 << 20;
  opt.filter_ids = kProtocolIds;
  opt.filter_count = sizeof(kProtocolIds) / sizeof(kProtocolIds[0]);
  const CanIoStatus st = bus.open(iface, opt);
  if (st != CanIoStatus::ok) {
    std::fprintf(stderr, "open %s: %s (%s)\n", iface, fmp::platform::to_string(st),
                 std::strerror(bus.last_errno()));
    return 1;
  }
  return 0;
}

// ------------------------------------------------------------------------------------------
int run_node(int argc, char** argv) {
  const char* iface = arg(argc, argv, "--iface", "vcan0");
  const double idle_s = std::atof(arg(argc, argv, "--idle-timeout-s", "30"));
  SocketCan bus;
  if (open_bus(bus, iface)) return 2;

  RxChannel<ApexState> state{E2EConfig{3, 500000, 200000}};
  RxChannel<PlantHeartbeat> plant_hb{E2EConfig{3, 1000000, 0}};
  TxChannel<PlannedAction> tx_action;
  TxChannel<PlannerStatus> tx_status;
  TxChannel<PlannerHeartbeat> tx_hb;
  std::uint64_t frames = 0, foreign = 0, bus_errors = 0, answered = 0, send_fail = 0;
  std::uint64_t other_proto = 0;
  std::uint64_t last_activity = SocketCan::monotonic_us();
  const std::uint64_t t0 = last_activity;
  bool stopped = false;
  while (!stopped) {
    Frame f;
    RxMeta meta;
    const CanIoStatus st = bus.receive(f, meta, 100);
    const std::uint64_t now = SocketCan::monotonic_us();
    if (st == CanIoStatus::timeout) {
      if (static_cast<double>(now - last_activity) > idle_s * 1e6) {
        std::fprintf(stderr, "node: no apex state for %.0f s, giving up\n", idle_s);
        break;
      }
      continue;
    }
    if (st == CanIoStatus::bus_error) { ++bus_errors; continue; }
    if (st != CanIoStatus::ok) {
      std::fprintf(stderr, "node: receive: %s (%s)\n", fmp::platform::to_string(st), std::strerror(bus.last_errno()));
      if (st == CanIoStatus::unsupported_frame) continue;
      return 2;
    }
    ++frames;
    // Timestamps: the E2E checker runs on the monotonic clock at read time.
    const std::uint64_t rx = meta.mono_time_us;
    if (f.id == ApexState::kId && !f.extended) {
      const RxResult r = state.on_frame(f, rx, now);
      if (!r.usable()) continue;
      last_activity = now;
      const ApexState& s = state.latest();
      if (s.mode == ApexMode::stopped) { stopped = true; continue; }
      const PlannedAction a = answer_for(s);
      if (bus.send(tx_action.make(a), 5) != CanIoStatus::ok) ++send_fail;
      PlannerStatus ps;
      ps.status = fmp::Status::solved;
      ps.apex_seq_lo = static_cast<std::uint8_t>(s.apex_seq & 0xFF);
      ps.iterations = 3;
      ps.solve_time_us = static_cast<std::uint16_t>(std::min<std::uint64_t>(SocketCan::monotonic_us() - now, 65535));
      ps.min_margin = 0.05;
      ps.fallback = a.fallback;
      if (bus.send(tx_status.make(ps), 5) != CanIoStatus::ok) ++send_fail;
      ++answered;
      if (answered % 10 == 0) {
        PlannerHeartbeat hb;
        hb.state = NodeState::operational;
        hb.uptime_ms = static_cast<std::uint32_t>((now - t0) / 1000);
        hb.rx_errors = static_cast<std::uint16_t>(std::min<std::uint32_t>(state.rejected(), 65535));
        if (bus.send(tx_hb.make(hb), 5) != CanIoStatus::ok) ++send_fail;
      }
    } else if (f.id == PlantHeartbeat::kId && !f.extended) {
      plant_hb.on_frame(f, rx, now);
    } else if (find_message(f) != nullptr) {
      ++other_proto;
    } else {
      ++foreign;
    }
  }
  const E2EChecker& e = state.e2e();
  std::printf("node: frames %llu foreign %llu other-protocol %llu bus-errors %llu kernel-drops %u\n",
              (unsigned long long)frames, (unsigned long long)foreign, (unsigned long long)other_proto,
              (unsigned long long)bus_errors, bus.rx_dropped());
  std::printf("node: ApexState accepted %u, rejected %u (wrong_length %u crc %u range %u | repeated %u "
              "wrong_sequence %u stale %u), ok %u ok_some_lost %u initial %u lost %u\n",
              state.accepted(), state.rejected(), state.decode_errors(DecodeStatus::wrong_length),
              state.decode_errors(DecodeStatus::crc_mismatch), state.decode_errors(DecodeStatus::out_of_range),
              e.count(E2EStatus::repeated), e.count(E2EStatus::wrong_sequence), e.count(E2EStatus::stale),
              e.count(E2EStatus::ok), e.count(E2EStatus::ok_some_lost), e.count(E2EStatus::initial),
              e.lost_frames());
  std::printf("node: PlantHeartbeat accepted %u rejected %u; answered %llu, send failures %llu, stopped %d\n",
              plant_hb.accepted(), plant_hb.rejected(), (unsigned long long)answered,
              (unsigned long long)send_fail, stopped ? 1 : 0);
  return stopped && send_fail == 0 ? 0 : 1;
}

// ------------------------------------------------------------------------------------------
int run_plant(int argc, char** argv) {
  const char* iface = arg(argc, argv, "--iface", "vcan0");
  const auto count = static_cast<std::uint32_t>(std::atol(arg(argc, argv, "--count", "1000")));
  const auto period_us = static_cast<std::uint64_t>(std::atol(arg(argc, argv, "--period-us", "2000")));
  // A hang guard, not a deadline: the node answers every usable frame it reads.
  const int answer_timeout_ms = std::atoi(arg(argc, argv, "--answer-timeout-ms", "10000"));
  // Junk by count: so many random foreign frames, and so many frames on the ApexState
  // identifier with a bad CRC, after every apex (lockstep with the run, not a wall-clock rate).
  const long junk_per_apex = std::atol(arg(argc, argv, "--junk-per-apex", "0"));
  const long bad_crc_per_apex = std::atol(arg(argc, argv, "--bad-crc-per-apex", "0"));
  std::uint64_t junk_sent = 0, bad_crc_sent = 0;
  std::uint32_t jstate = 0x2545F491u;
  auto next_junk = [&]() {
    jstate ^= jstate << 13;
    jstate ^= jstate >> 17;
    jstate ^= jstate << 5;
    return jstate;
  };
  SocketCan bus;
  if (open_bus(bus, iface)) return 2;

  TxChannel<ApexState> tx_state;
  TxChannel<PlantHeartbeat> tx_hb;
  RxChannel<PlannedAction> rx_action{E2EConfig{3, 0, 0}};
  RxChannel<PlannerStatus> rx_status{E2EConfig{3, 0, 0}};
  std::vector<double> latency_us;
  std::uint32_t expected = 0, answered = 0, missed = 0, wrong_content = 0, unexpected = 0,
                late = 0, statuses = 0, fallbacks = 0, faults[5] = {0, 0, 0, 0, 0};
  std::uint64_t foreign = 0, send_fail = 0;
  std::vector<std::uint8_t> answered_seq(count + 1, 0);
  const std::uint64_t t0 = SocketCan::monotonic_us();
  std::uint32_t xstate = 0x9E3779B9u;

  // Reads frames until `until_us`; returns true once the answer for `want` (if any) arrived.
  auto pump = [&](std::uint64_t until_us, std::int64_t want, std::uint64_t sent_us,
                  const ApexState* sent) -> bool {
    for (;;) {
      const std::uint64_t now = SocketCan::monotonic_us();
      if (now >= until_us) return false;
      Frame f;
      RxMeta meta;
      const int wait_ms = static_cast<int>((until_us - now + 999) / 1000);
      const CanIoStatus st = bus.receive(f, meta, wait_ms);
      if (st == CanIoStatus::timeout) continue;
      if (st != CanIoStatus::ok) continue;
      if (f.id == PlannedAction::kId && !f.extended) {
        const RxResult r = rx_action.on_frame(f, meta.mono_time_us, meta.mono_time_us);
        if (!r.usable()) continue;
        const PlannedAction& a = rx_action.latest();
        if (a.apex_seq <= count && answered_seq[a.apex_seq]++) ++unexpected;  // answered twice
        if (want >= 0 && a.apex_seq == want) {
          const PlannedAction exp = answer_for(*sent);
          PlannedAction q;  // the expected action after quantisation
          decode(encode(exp, 0), q);
          if (std::fabs(q.alpha - a.alpha) > 1e-9 || std::fabs(q.delta_l - a.delta_l) > 1e-9 ||
              q.fallback != a.fallback || q.source != a.source)
            ++wrong_content;
          if (a.fallback) ++fallbacks;
          latency_us.push_back(static_cast<double>(meta.mono_time_us - sent_us));
          return true;
        }
        if (a.apex_seq > count || fault_for(a.apex_seq) == Fault::drop ||
            fault_for(a.apex_seq) == Fault::corrupt_only)
          ++unexpected;  // an answer to a frame the node must not have used
        else
          ++late;
      } else if (f.id == PlannerStatus::kId && !f.extended) {
        if (rx_status.on_frame(f, meta.mono_time_us, meta.mono_time_us).usable()) ++statuses;
      } else if (find_message(f) == nullptr) {
        ++foreign;
      }
    }
  };

  for (std::uint32_t k = 0; k < count; ++k) {
    const std::uint64_t slot = t0 + static_cast<std::uint64_t>(k) * period_us;
    ApexState s = state_for(k);
    Frame f = tx_state.make(s);
    ApexState sent;  // what the node will decode
    decode(f, sent);
    const Fault fault = fault_for(k);
    ++faults[static_cast<int>(fault)];
    bool expect_answer = true;
    std::uint64_t sent_us = SocketCan::monotonic_us();
    auto send = [&](const Frame& fr) {
      if (bus.send(fr, 10) != CanIoStatus::ok) ++send_fail;
    };
    switch (fault) {
      case Fault::none: send(f); break;
      case Fault::drop: expect_answer = false; break;  // counter consumed, frame never sent
      case Fault::duplicate: send(f); send(f); break;
      case Fault::corrupt_then_good:
      case Fault::corrupt_only: {
        Frame bad = f;
        xstate = xstate * 1664525u + 1013904223u;
        const unsigned bit = (xstate >> 8) % 64u;
        bad.data[bit / 8] = static_cast<std::uint8_t>(bad.data[bit / 8] ^ (1u << (bit % 8)));
        send(bad);
        if (fault == Fault::corrupt_then_good) send(f);
        else expect_answer = false;
        break;
      }
    }
    for (long j = 0; j < junk_per_apex; ++j) {
      Frame junk;
      do {
        junk.id = next_junk() % 0x800u;
      } while (find_message(junk) != nullptr);
      junk.dlc = static_cast<std::uint8_t>(next_junk() % 9u);
      for (std::uint8_t i = 0; i < junk.dlc; ++i) junk.data[i] = static_cast<std::uint8_t>(next_junk());
      send(junk);
      ++junk_sent;
    }
    for (long j = 0; j < bad_crc_per_apex; ++j) {
      Frame junk;
      junk.id = ApexState::kId;
      junk.dlc = 8;
      for (auto& b : junk.data) b = static_cast<std::uint8_t>(next_junk());
      if (e2e_crc_ok(junk.data, ApexState::kDataId)) junk.data[0] = static_cast<std::uint8_t>(junk.data[0] ^ 1u);
      send(junk);
      ++bad_crc_sent;
    }
    if (k % 10 == 0) {
      PlantHeartbeat hb;
      hb.state = NodeState::operational;
      hb.uptime_ms = static_cast<std::uint32_t>((sent_us - t0) / 1000);
      send(tx_hb.make(hb));
    }
    if (expect_answer) {
      ++expected;
      if (pump(sent_us + static_cast<std::uint64_t>(answer_timeout_ms) * 1000, k, sent_us, &sent))
        ++answered;
      else
        ++missed;
    }
    // Keep the period (and watch for answers that must not come).
    pump(std::max(slot + period_us, SocketCan::monotonic_us()), -1, 0, nullptr);
  }
  // Stop the node; give a last chance for stray answers.
  ApexState stop = state_for(count);
  stop.mode = ApexMode::stopped;
  for (int i = 0; i < 3; ++i) {
    if (bus.send(tx_state.make(stop), 10) != CanIoStatus::ok) ++send_fail;
    pump(SocketCan::monotonic_us() + 20000, -1, 0, nullptr);
  }

  std::sort(latency_us.begin(), latency_us.end());
  auto pct = [&](double p) {
    if (latency_us.empty()) return 0.0;
    const std::size_t i = std::min(latency_us.size() - 1, static_cast<std::size_t>(p * static_cast<double>(latency_us.size())));
    return latency_us[i];
  };
  const double secs = static_cast<double>(SocketCan::monotonic_us() - t0) * 1e-6;
  std::printf("plant: %u apexes in %.2f s; faults: drop %u duplicate %u corrupt+good %u corrupt-only %u\n",
              count, secs, faults[1], faults[2], faults[3], faults[4]);
  std::printf("plant: expected %u answered %u missed %u wrong-content %u unexpected %u late %u; "
              "status frames %u fallbacks %u; foreign frames seen %llu; send failures %llu; kernel drops %u\n",
              expected, answered, missed, wrong_content, unexpected, late, statuses, fallbacks,
              (unsigned long long)foreign, (unsigned long long)send_fail, bus.rx_dropped());
  std::printf("plant: junk sent: %llu foreign, %llu on ApexState with a bad CRC\n", (unsigned long long)junk_sent,
              (unsigned long long)bad_crc_sent);
  std::printf("plant: round-trip latency over the bus: median %.0f us, p99 %.0f us, max %.0f us\n",
              pct(0.5), pct(0.99), latency_us.empty() ? 0.0 : latency_us.back());
  const bool ok = missed == 0 && wrong_content == 0 && unexpected == 0 && send_fail == 0 &&
                  answered == expected && expected > 0;
  std::printf("plant: %s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}

// ------------------------------------------------------------------------------------------
// `candump -L` lines: "(1700000000.123456) vcan0 100#0011223344556677"
int run_decode_log(int argc, char** argv) {
  if (argc < 3) return 2;
  std::FILE* in = std::fopen(argv[2], "r");
  if (!in) { std::perror(argv[2]); return 2; }
  const auto min_ok = static_cast<unsigned long>(std::atol(arg(argc, argv, "--min-ok", "1")));
  char line[256];
  unsigned long lines = 0, foreign = 0, unparsed = 0;
  unsigned long ok[kMessageCount] = {}, bad[kMessageCount] = {};
  double t_first = 0, t_last = 0;
  while (std::fgets(line, sizeof line, in)) {
    double ts = 0;
    char ifn[32], body[128];
    if (std::sscanf(line, "(%lf) %31s %127s", &ts, ifn, body) != 3) { ++unparsed; continue; }
    if (lines++ == 0) t_first = ts;
    t_last = ts;
    char* hash = std::strchr(body, '#');
    if (!hash) { ++unparsed; continue; }
    *hash = 0;
    Frame f;
    f.extended = std::strlen(body) > 3;
    f.id = static_cast<std::uint32_t>(std::strtoul(body, nullptr, 16));
    const char* hex = hash + 1;
    if (*hex == 'R') { f.remote = true; }
    std::size_t n = std::strlen(hex);
    while (n > 0 && (hex[n - 1] == '\n' || hex[n - 1] == '\r')) --n;
    if (!f.remote) {
      f.dlc = static_cast<std::uint8_t>(std::min<std::size_t>(n / 2, 8));
      for (std::uint8_t i = 0; i < f.dlc; ++i) {
        char b[3] = {hex[2 * i], hex[2 * i + 1], 0};
        f.data[i] = static_cast<std::uint8_t>(std::strtoul(b, nullptr, 16));
      }
    }
    const MessageSpec* m = find_message(f);
    if (!m) { ++foreign; continue; }
    const std::size_t idx = static_cast<std::size_t>(m - kMessages);
    DecodeStatus st = DecodeStatus::wrong_id;
    switch (f.id) {
      case kApexStateId: { ApexState x; st = decode(f, x); break; }
      case kPlannedActionId: { PlannedAction x; st = decode(f, x); break; }
      case kGoalCommandId: { GoalCommand x; st = decode(f, x); break; }
      case kPlannerStatusId: { PlannerStatus x; st = decode(f, x); break; }
      case kPlannerHeartbeatId: { PlannerHeartbeat x; st = decode(f, x); break; }
      case kPlantHeartbeatId: { PlantHeartbeat x; st = decode(f, x); break; }
      default: break;
    }
    (st == DecodeStatus::ok ? ok : bad)[idx]++;
  }
  std::fclose(in);
  const double span = t_last - t_first;
  const double nlines = static_cast<double>(lines);
  std::printf("log: %lu frames over %.2f s (%.0f frames/s, %.0f%% of a 500 kbit/s bus at ~125 bit/frame), "
              "foreign %lu, unparsed %lu\n", lines, span, span > 0 ? nlines / span : 0.0,
              span > 0 ? 100.0 * nlines / span * 125.0 / 500000.0 : 0.0, foreign, unparsed);
  bool pass = unparsed == 0;
  for (std::size_t i = 0; i < kMessageCount; ++i)
    std::printf("log: %-16s ok %lu rejected %lu\n", kMessages[i].name, ok[i], bad[i]);
  if (ok[0] < min_ok || ok[1] < min_ok) pass = false;
  std::printf("log: %s\n", pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "node") == 0) return run_node(argc, argv);
  if (argc >= 2 && std::strcmp(argv[1], "plant") == 0) return run_plant(argc, argv);
  if (argc >= 2 && std::strcmp(argv[1], "decode-log") == 0) return run_decode_log(argc, argv);
  std::fprintf(stderr, "usage: %s node|plant|decode-log ...\n", argv[0]);
  return 2;
}
