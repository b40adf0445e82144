// The planner-node image: PlannerNode<float, 4> as the product would run it, fed the frames a
// node received in a HIL run (recorded_replay.hpp: goals, apex states, dropped, corrupted,
// duplicated and delayed frames, junk on the node's identifiers). The loop is the HIL node's
// (host_tools/cli/planner_node.cpp, lockstep): the bus time is the plant's heartbeat, and after
// every frame the node gets on_frame(), tick() and its outbox drained.
//
// Check: the node answers the same apexes, in the same order, as the node of the HIL run
// (which ran in double precision: which answers are fallbacks may differ, and is reported).
// Measurements (-icount): instructions per frame that the node answered, split into plans and
// fallbacks, and per frame it did not answer; the fallback search alone (max_margin_action, the
// node's last resort) at recorded apex states, which must fit the M7's fallback reserve.
// The bus time stands still while the node works (lockstep), so no solve budget cuts a solve.
//
// Same command line as the other images (selftest/runner.cpp).
#include "fmp/cortex_m/text.hpp"
#include "fmp/node.hpp"
#include "planner_checks.hpp"
#include "recorded_replay.hpp"
#include "runner.hpp"

namespace {

using namespace fmp::selftest;
using Node = fmp::PlannerNode<float, 4>;
Node node;  // static (.bss): part of the image's static RAM, like the planner image's planner

constexpr int kInputs = static_cast<int>(sizeof(fmp::replay::kNodeInputs) / sizeof(fmp::replay::kNodeInputs[0]));
constexpr int kRecorded =
    static_cast<int>(sizeof(fmp::replay::kRecordedAnswers) / sizeof(fmp::replay::kRecordedAnswers[0]));
constexpr int kMaxAnswers = 256;
static_assert(kRecorded <= kMaxAnswers, "the replay holds more answers than the image keeps");

// The M7 this image stands for: 400 MHz at about one instruction per cycle, so the node's
// microsecond budgets are 400 instructions each.
constexpr std::uint64_t kInstructionsPerUs = 400;
// The fallback reserve such an M7 needs (NodeConfig::fallback_reserve_us), sized from this
// image's measurement of the search (up to 3.34 M instructions, 8.3 ms) with 8 % to spare; the
// default 2000 us is a host's. The measurement fails when a search does not fit it.
constexpr std::uint64_t kM7FallbackReserveUs = 9000;

// The bus time of the lockstep HIL run: the plant's heartbeat uptime.
struct BusClock {
  std::uint64_t us = 0;
  std::uint64_t now_us() const noexcept { return us; }
  void observe(const fmp::can::Frame& f) noexcept {
    fmp::can::PlantHeartbeat hb{};
    if (f.id == fmp::can::PlantHeartbeat::kId && fmp::can::decode(f, hb) == fmp::can::DecodeStatus::ok)
      us = static_cast<std::uint64_t>(hb.uptime_ms) * 1000u;
  }
};

fmp::can::Frame to_frame(const fmp::replay::RecordedFrame& r) {
  fmp::can::Frame f;
  f.id = r.id;
  f.dlc = r.dlc;
  for (int i = 0; i < 8; ++i) f.data[i] = r.data[i];
  return f;
}

fmp::NodeConfig<float> hil_config() {  // the HIL run's: --horizon 4 --budget-us 20000 --margin on
  fmp::NodeConfig<float> cfg;            //   --missing-timeout-ms 25 --clock plant
  cfg.solve_budget_us = 20000;
  cfg.missing_state_timeout_us = 25000;
  cfg.heartbeat_period_us = 1;  // lockstep: one heartbeat per advance of the bus time
  return cfg;
}

struct Answer {
  std::uint16_t apex_seq = 0;
  bool fallback = false;
};

// The node's answers (decoded PlannedActions); `count` may exceed the capacity (then it fails).
struct Answers {
  Answer a[kMaxAnswers];
  int count = 0;
  void add(const fmp::can::PlannedAction& pa) {
    if (count < kMaxAnswers) a[count] = Answer{pa.apex_seq, pa.fallback};
    ++count;
  }
};

// Drains the outbox; returns the number of PlannedActions it held, and how many were fallbacks.
int drain(Answers& out, int& fallbacks) {
  int n = 0;
  fmp::can::Frame f;
  while (node.outbox().pop(f)) {
    fmp::can::PlannedAction pa;
    if (f.id != fmp::can::kPlannedActionId || fmp::can::decode(f, pa) != fmp::can::DecodeStatus::ok) continue;
    out.add(pa);
    ++n;
    fallbacks += pa.fallback ? 1 : 0;
  }
  return n;
}

// Replays every frame; step(work) is called once a frame, and must call work() (the node's
// on_frame and tick), so that a measurement can wrap it.
template <class Step>
bool replay(Answers& out, Step&& step) {
  if (node.setup(hil_config()) != fmp::Status::solved) return false;
  BusClock clock;
  node.tick(clock);  // bus time 0: the node's time base is the bus clock's
  int ignored = 0;
  drain(out, ignored);
  for (int i = 0; i < kInputs; ++i) {
    const fmp::can::Frame f = to_frame(fmp::replay::kNodeInputs[i]);
    clock.observe(f);
    step([&] {
      node.on_frame(f, clock.now_us(), clock);
      node.tick(clock);
    });
  }
  return true;
}

Answers recorded_answers() {
  Answers r;
  for (int i = 0; i < kRecorded; ++i) {
    fmp::can::PlannedAction pa;
    if (fmp::can::decode(to_frame(fmp::replay::kRecordedAnswers[i]), pa) == fmp::can::DecodeStatus::ok) r.add(pa);
  }
  return r;
}

void check_replay(Checker& c) {
  static Answers got;
  got = Answers{};
  const bool ran = replay(got, [&](auto&& work) {
    work();
    int fb = 0;
    drain(got, fb);
  });
  if (!c.expect(ran, "the node accepts the HIL run's settings")) return;
  static Answers want;
  want = recorded_answers();
  c.expect(want.count > 0 && want.count <= kMaxAnswers, "the replay holds answers");
  c.expect(got.count == want.count, "as many answers as the HIL node sent");
  int same_seq = 0, same_kind = 0;
  for (int i = 0; i < got.count && i < want.count && i < kMaxAnswers; ++i) {
    same_seq += got.a[i].apex_seq == want.a[i].apex_seq ? 1 : 0;
    same_kind += got.a[i].apex_seq == want.a[i].apex_seq && got.a[i].fallback == want.a[i].fallback ? 1 : 0;
  }
  c.expect(same_seq == want.count, "the same apexes answered, in the same order");
  const fmp::NodeCounters& k = node.counters();
  fmp::cortex_m::Line line = c.note();
  line << static_cast<unsigned>(kInputs) << " frames replayed, " << static_cast<unsigned>(got.count) << " answers ("
       << static_cast<unsigned>(k.plans) << " plans, " << static_cast<unsigned>(k.fallbacks())
       << " fallbacks), HIL node " << static_cast<unsigned>(want.count) << "; same apex and kind "
       << static_cast<unsigned>(same_kind) << "; rx errors " << static_cast<unsigned>(k.rx_errors())
       << ", ApexStates accepted " << static_cast<unsigned>(k.apex.accepted);
  line.flush();
}

void measure_replay(Meter& m) {
  static std::uint64_t plans[kMaxAnswers], fallbacks[kMaxAnswers], quiet[1024];
  int np = 0, nf = 0, nq = 0;
  static Answers got;
  got = Answers{};
  const bool ran = replay(got, [&](auto&& work) {
    const std::uint64_t insns = m.count(work);
    int fb = 0;
    const int answered = drain(got, fb);
    if (answered == 0 && nq < 1024) quiet[nq++] = insns;
    else if (fb > 0 && nf < kMaxAnswers) fallbacks[nf++] = insns;
    else if (answered > 0 && np < kMaxAnswers) plans[np++] = insns;
  });
  if (!ran) {
    m.fail("node setup refused the HIL run's settings");
    return;
  }
  // The planner image's 3 M per solve is a reported target; the fallback's reserve is checked.
  const std::uint64_t reserve = kM7FallbackReserveUs * kInstructionsPerUs;
  print_counts(m, "replay, frames answered with a plan", plans, np, 3000000);
  print_counts(m, "replay, frames answered with a fallback (the failed solve included)", fallbacks, nf, 3000000);
  print_counts(m, "replay, frames not answered (heartbeats, goals, rejected frames)", quiet, nq, 10000);
  // The fallback search alone at the recorded apex states (every 4th, so n <= 64 per sort).
  static std::uint64_t search[64];
  int ns = 0;
  for (int i = 0; i < kInputs && ns < 64; ++i) {
    fmp::can::ApexState s;
    if (fmp::replay::kNodeInputs[i].id != fmp::can::kApexStateId ||
        fmp::can::decode(to_frame(fmp::replay::kNodeInputs[i]), s) != fmp::can::DecodeStatus::ok || (i % 4) != 0)
      continue;
    const Node::Vec2 st(static_cast<float>(s.y), static_cast<float>(s.xd));
    Node::Vec2 a;
    search[ns++] = m.count([&] { a = node.max_margin_action(st); });
    keep(a);
  }
  fmp::cortex_m::Line line;
  line << "  measure " << m.name() << "/fallback reserve: " << kM7FallbackReserveUs << " us = " << reserve
       << " instructions at " << kInstructionsPerUs << " per us";
  line.flush();
  print_counts(m, "fallback search (max_margin_action) at recorded apex states", search, ns, reserve);
  if (ns == 0) m.fail("no recorded apex state to search from");
  else if (m.icount() && search[ns - 1] > reserve) m.fail("a fallback search does not fit the M7 fallback reserve");
}

constexpr Check kChecks[] = {
    {"node.replay", check_replay},
};
constexpr Measurement kMeasurements[] = {
    {"node.replay", measure_replay},
};

}  // namespace

int main() {
  return run_image("fmp node image: PlannerNode<float, 4> on a recorded HIL frame sequence, Cortex-M7 (mps2-an500)",
                   kChecks, kMeasurements);
}
