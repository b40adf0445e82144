// The planner node on a Cortex-M7 board: what a firmware engineer supplies is a clock, CAN
// receive and CAN transmit. Here they are stubs (the mps2-an500 APB timer; a bus whose plant
// lands where the learned return map predicts), so the loop runs under qemu-system-arm.
#include "fmp/cortex_m/semihosting.hpp"
#include "fmp/cortex_m/text.hpp"
#include "fmp/node.hpp"

namespace {
// Board clock: the CMSDK APB timer 0 counts down at 25 MHz; widened to 64 bits by polling.
struct BoardClock {
  volatile std::uint32_t* timer = reinterpret_cast<volatile std::uint32_t*>(0x40000000u);
  mutable std::uint32_t last = 0xFFFFFFFFu;
  mutable std::uint64_t ticks = 0;
  void start() const {
    timer[2] = 0xFFFFFFFFu;  // reload
    timer[1] = 0xFFFFFFFFu;  // value
    timer[0] = 1u;           // enable
  }
  std::uint64_t now_us() const {
    const std::uint32_t v = timer[1];
    ticks += last - v;  // unsigned: correct across one wrap (171 s)
    last = v;
    return ticks / 25u;
  }
};
// Stub bus: instead of a transceiver, a plant that lands on the return map's prediction.
struct StubBus {
  fmp::Mlp<float, fmp::models::ReturnMapModel> return_map;
  fmp::can::TxChannel<fmp::can::ApexState> apex_tx;
  fmp::can::ApexState apex;
  fmp::can::Frame receive() { return apex_tx.make(apex); }  // your CAN RX interrupt's frame
  bool transmit(const fmp::can::Frame& f) {                   // your CAN TX mailbox
    fmp::can::PlannedAction a;
    if (f.id != fmp::can::kPlannedActionId || fmp::can::decode(f, a) != fmp::can::DecodeStatus::ok) return false;
    Eigen::Vector4f in(float(apex.y), float(apex.xd), float(a.alpha), float(a.delta_l));
    Eigen::Vector3f out;  // dx, y', xd'
    if (return_map.evaluate(in, out) != fmp::Status::solved) return false;
    apex.apex_seq = static_cast<std::uint16_t>(apex.apex_seq + 1);
    apex.y = out(1);
    apex.xd = out(2);
    fmp::cortex_m::Line line;
    line << "apex " << int(a.apex_seq) << (a.fallback ? " fallback" : " plan") << ": alpha ";
    line.fixed(a.alpha, 4) << ", dL ";
    line.fixed(a.delta_l, 4) << " -> apex (";
    line.fixed(apex.y, 4) << ", ";
    line.fixed(apex.xd, 4) << ")";
    line.flush();
    return !a.fallback;
  }
};
fmp::PlannerNode<float, 4> node;  // ~70 kB: static storage, never the stack
StubBus bus;
}  // namespace

int main() {
  const BoardClock clock;
  clock.start();
  if (node.setup(fmp::NodeConfig<float>{}) != fmp::Status::solved) return 100;
  fmp::can::TxChannel<fmp::can::GoalCommand> goal_tx;
  fmp::can::GoalCommand goal;
  goal.goal_id = 1;
  goal.y_goal = 1.08;
  goal.xd_goal = 0.6;
  node.on_frame(goal_tx.make(goal), clock.now_us(), clock);
  bus.apex.y = 1.05;  // the hopper's first apex (height, forward speed)
  bus.apex.xd = 0.3;
  int not_planned = 0;
  for (int hop = 0; hop < 8; ++hop) {  // the main loop, one apex per pass
    node.on_frame(bus.receive(), clock.now_us(), clock);
    node.tick(clock);
    fmp::can::Frame out;
    while (node.outbox().pop(out))
      if (out.id == fmp::can::kPlannedActionId && !bus.transmit(out)) ++not_planned;
  }
  // The goal stays N hops ahead of every apex, so the apexes approach it without arriving.
  return not_planned;  // the exit status (semihosting): 0 = every apex got a fresh plan
}
