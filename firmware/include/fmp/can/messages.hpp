// The hopper bus protocol: message identifiers, signal layouts, encode and decode.
// The DBC file firmware/can/fmp_hopper.dbc describes the same layout; tests/can checks that
// the two agree signal by signal. Documentation: firmware/can/README.md.
//
// Units are the spec's nondimensional ones (docs/model.md §1): lengths in l0,
// speeds in sqrt(g l0), angles in rad; time on the bus is in microseconds / milliseconds.
//
// Every message is a classical CAN data frame, standard 11-bit identifier, DLC 8, protected
// by e2e.hpp (CRC in byte 0, counter in byte 1 bits 0-3).
//
//   encode(msg, counter) -> Frame         never fails: values saturate (signal.hpp rules)
//   decode(frame, msg[, counter]) -> DecodeStatus
//     checks, in order: identifier (standard, data frame, == Msg::kId) -> wrong_id;
//     dlc == 8 -> wrong_length; CRC with Msg::kDataId -> crc_mismatch; every signal inside
//     its declared range (enums: a defined value) -> out_of_range. `msg` and `counter` are
//     written only when the result is ok.
#pragma once
#include <cstddef>
#include <cstdint>

#include "fmp/can/e2e.hpp"
#include "fmp/can/frame.hpp"
#include "fmp/can/signal.hpp"
#include "fmp/status.hpp"

namespace fmp::can {

enum class DecodeStatus : std::uint8_t {
  ok = 0,
  wrong_id = 1,      // not this message (other id, extended id, or remote frame)
  wrong_length = 2,  // dlc != 8
  crc_mismatch = 3,  // corrupted, or a frame of another message/data ID
  out_of_range = 4,  // CRC fine but a signal outside its declared range
};

constexpr const char* to_string(DecodeStatus s) noexcept {
  switch (s) {
    case DecodeStatus::ok: return "ok";
    case DecodeStatus::wrong_id: return "wrong_id";
    case DecodeStatus::wrong_length: return "wrong_length";
    case DecodeStatus::crc_mismatch: return "crc_mismatch";
    case DecodeStatus::out_of_range: return "out_of_range";
  }
  return "unknown";
}

// ---- identifiers and data IDs ------------------------------------------------------------
// Lower identifier = higher arbitration priority: the apex state and the planned action are
// the time-critical pair.
inline constexpr std::uint32_t kApexStateId = 0x100;
inline constexpr std::uint32_t kPlannedActionId = 0x101;
inline constexpr std::uint32_t kGoalCommandId = 0x110;
inline constexpr std::uint32_t kPlannerStatusId = 0x120;
inline constexpr std::uint32_t kPlannerHeartbeatId = 0x700;
inline constexpr std::uint32_t kPlantHeartbeatId = 0x701;

inline constexpr std::uint16_t kApexStateDataId = 0x1100;
inline constexpr std::uint16_t kPlannedActionDataId = 0x1101;
inline constexpr std::uint16_t kGoalCommandDataId = 0x1110;
inline constexpr std::uint16_t kPlannerStatusDataId = 0x1120;
inline constexpr std::uint16_t kPlannerHeartbeatDataId = 0x1700;
inline constexpr std::uint16_t kPlantHeartbeatDataId = 0x1701;

// ---- enumerations carried on the bus (values are stable) ----------------------------------
enum class ApexMode : std::uint8_t {
  running = 0,           // a regular apex of the ongoing run
  reset_after_fall = 1,  // the previous step failed; the plant re-initialised at this apex
  stopped = 2,           // the plant is not hopping; do not plan
};
enum class ActionSource : std::uint8_t {
  plan = 0,           // first action of a fresh plan for this apex (fallback = 0)
  previous_plan = 1,  // next action of the last valid plan (fallback)
  max_margin = 2,     // action of greatest learned margin for the measured state (fallback)
  hold = 3,           // repeat of the last action sent (fallback)
};
enum class NodeState : std::uint8_t {
  booting = 0,
  operational = 1,
  degraded = 2,  // running on fallbacks / missing inputs
};

// ---- the common E2E header ----------------------------------------------------------------
inline constexpr SignalSpec kCrcSignal{"CRC", 0, 8, false, 1.0, 0.0, 0.0, 255.0, ""};
inline constexpr SignalSpec kCounterSignal{"Counter", 8, 4, false, 1.0, 0.0, 0.0, 15.0, ""};

// ---- signal layouts (name, start bit, length, signed, factor, offset, min, max, unit) ------
namespace layout {
namespace apex_state {
inline constexpr SignalSpec mode{"Mode", 12, 4, false, 1.0, 0.0, 0.0, 2.0, ""};
inline constexpr SignalSpec apex_seq{"ApexSeq", 16, 16, false, 1.0, 0.0, 0.0, 65535.0, ""};
inline constexpr SignalSpec y{"Y", 32, 16, false, 0.0001, 0.0, 0.0, 2.0, "l0"};
inline constexpr SignalSpec xd{"Xd", 48, 16, true, 0.000125, 0.0, -4.0, 4.0, "sqrt(g*l0)"};
inline constexpr SignalSpec all[] = {kCrcSignal, kCounterSignal, mode, apex_seq, y, xd};
}  // namespace apex_state
namespace planned_action {
inline constexpr SignalSpec fallback{"Fallback", 12, 1, false, 1.0, 0.0, 0.0, 1.0, ""};
inline constexpr SignalSpec source{"Source", 13, 3, false, 1.0, 0.0, 0.0, 3.0, ""};
inline constexpr SignalSpec apex_seq{"ApexSeq", 16, 16, false, 1.0, 0.0, 0.0, 65535.0, ""};
inline constexpr SignalSpec alpha{"Alpha", 32, 16, true, 0.00005, 0.0, -1.0, 1.0, "rad"};
inline constexpr SignalSpec delta_l{"DeltaL", 48, 16, true, 0.00001, 0.0, -0.3, 0.3, "l0"};
inline constexpr SignalSpec all[] = {kCrcSignal, kCounterSignal, fallback, source,
                                     apex_seq,   alpha,          delta_l};
}  // namespace planned_action
namespace goal_command {
inline constexpr SignalSpec horizon{"Horizon", 12, 4, false, 1.0, 0.0, 0.0, 15.0, "steps"};
inline constexpr SignalSpec goal_id{"GoalId", 16, 16, false, 1.0, 0.0, 0.0, 65535.0, ""};
inline constexpr SignalSpec y_goal{"YGoal", 32, 16, false, 0.0001, 0.0, 0.0, 2.0, "l0"};
inline constexpr SignalSpec xd_goal{"XdGoal", 48, 16, true, 0.000125, 0.0, -4.0, 4.0,
                                    "sqrt(g*l0)"};
inline constexpr SignalSpec all[] = {kCrcSignal, kCounterSignal, horizon, goal_id, y_goal, xd_goal};
}  // namespace goal_command
namespace planner_status {
inline constexpr SignalSpec status{"Status", 12, 4, false, 1.0, 0.0, 0.0, 8.0, ""};
inline constexpr SignalSpec apex_seq_lo{"ApexSeqLo", 16, 8, false, 1.0, 0.0, 0.0, 255.0, ""};
inline constexpr SignalSpec iterations{"Iterations", 24, 8, false, 1.0, 0.0, 0.0, 255.0, ""};
inline constexpr SignalSpec solve_time_us{"SolveTime", 32, 16, false, 1.0, 0.0, 0.0, 65535.0,
                                          "us"};
inline constexpr SignalSpec min_margin{"MinMargin", 48, 15, true, 0.0001, 0.0, -1.6, 1.6, ""};
inline constexpr SignalSpec fallback{"Fallback", 63, 1, false, 1.0, 0.0, 0.0, 1.0, ""};
inline constexpr SignalSpec all[] = {kCrcSignal,    kCounterSignal, status,  apex_seq_lo,
                                     iterations,    solve_time_us,  min_margin, fallback};
}  // namespace planner_status
namespace heartbeat {  // PlannerHeartbeat and PlantHeartbeat share this layout
inline constexpr SignalSpec state{"State", 12, 4, false, 1.0, 0.0, 0.0, 2.0, ""};
inline constexpr SignalSpec uptime_ms{"Uptime", 16, 32, false, 1.0, 0.0, 0.0, 4294967295.0, "ms"};
inline constexpr SignalSpec rx_errors{"RxErrors", 48, 16, false, 1.0, 0.0, 0.0, 65535.0, ""};
inline constexpr SignalSpec all[] = {kCrcSignal, kCounterSignal, state, uptime_ms, rx_errors};
}  // namespace heartbeat
}  // namespace layout

// ---- the messages -------------------------------------------------------------------------
// Estimator / plant -> planner, once per flight apex.
struct ApexState {
  static constexpr std::uint32_t kId = kApexStateId;
  static constexpr std::uint16_t kDataId = kApexStateDataId;
  ApexMode mode = ApexMode::running;
  std::uint16_t apex_seq = 0;  // +1 per apex, wraps
  double y = 0.0;              // apex height [0, 2] l0, step 1e-4
  double xd = 0.0;             // apex forward speed [-4, 4] sqrt(g l0), step 1.25e-4
};

// Planner -> leg controller / plant: the action to apply at the coming touchdown.
struct PlannedAction {
  static constexpr std::uint32_t kId = kPlannedActionId;
  static constexpr std::uint16_t kDataId = kPlannedActionDataId;
  bool fallback = false;                   // true: not a fresh plan (see source)
  ActionSource source = ActionSource::plan;
  std::uint16_t apex_seq = 0;              // the ApexState.apex_seq this action answers
  double alpha = 0.0;                      // leg angle [-1, 1] rad, step 5e-5
  double delta_l = 0.0;                    // actuator extension [-0.3, 0.3] l0, step 1e-5
};

// Operator / supervisor -> planner.
struct GoalCommand {
  static constexpr std::uint32_t kId = kGoalCommandId;
  static constexpr std::uint16_t kDataId = kGoalCommandDataId;
  std::uint8_t horizon = 0;    // steps to the goal (0..15): 0 = the node's horizon; another value must equal it
  std::uint16_t goal_id = 0;   // changes when the goal changes
  double y_goal = 0.0;         // [0, 2] l0
  double xd_goal = 0.0;        // [-4, 4] sqrt(g l0)
};

// Planner -> anyone: how the solve for an apex went. Sent right after the PlannedAction.
struct PlannerStatus {
  static constexpr std::uint32_t kId = kPlannerStatusId;
  static constexpr std::uint16_t kDataId = kPlannerStatusDataId;
  Status status = Status::solved;  // fmp::Status of the planner for this apex
  std::uint8_t apex_seq_lo = 0;    // low 8 bits of the apex sequence it refers to
  std::uint8_t iterations = 0;     // solver iterations, saturating at 255
  std::uint16_t solve_time_us = 0; // saturating at 65535 us
  double min_margin = 0.0;         // min_n M(s_n, a_n) of the plan, [-1.6, 1.6], step 1e-4
  bool fallback = false;           // the action sent for this apex was a fallback
};

// Liveness of each node, periodic (e.g. 10 Hz) and independent of the apex rhythm.
struct Heartbeat {
  NodeState state = NodeState::booting;
  std::uint32_t uptime_ms = 0;      // wraps after 49.7 days
  std::uint16_t rx_errors = 0;      // frames this node rejected (decode or E2E), saturating
};
struct PlannerHeartbeat : Heartbeat {
  static constexpr std::uint32_t kId = kPlannerHeartbeatId;
  static constexpr std::uint16_t kDataId = kPlannerHeartbeatDataId;
};
struct PlantHeartbeat : Heartbeat {
  static constexpr std::uint32_t kId = kPlantHeartbeatId;
  static constexpr std::uint16_t kDataId = kPlantHeartbeatDataId;
};

// ---- the message table (what the DBC must describe) ---------------------------------------
struct MessageSpec {
  const char* name;  // DBC message name
  std::uint32_t id;
  std::uint16_t data_id;
  const char* sender;  // DBC node
  const SignalSpec* signals;
  std::size_t signal_count;
};
inline constexpr MessageSpec kMessages[] = {
    {"ApexState", kApexStateId, kApexStateDataId, "Plant", layout::apex_state::all,
     sizeof(layout::apex_state::all) / sizeof(SignalSpec)},
    {"PlannedAction", kPlannedActionId, kPlannedActionDataId, "Planner",
     layout::planned_action::all, sizeof(layout::planned_action::all) / sizeof(SignalSpec)},
    {"GoalCommand", kGoalCommandId, kGoalCommandDataId, "Supervisor", layout::goal_command::all,
     sizeof(layout::goal_command::all) / sizeof(SignalSpec)},
    {"PlannerStatus", kPlannerStatusId, kPlannerStatusDataId, "Planner",
     layout::planner_status::all, sizeof(layout::planner_status::all) / sizeof(SignalSpec)},
    {"PlannerHeartbeat", kPlannerHeartbeatId, kPlannerHeartbeatDataId, "Planner",
     layout::heartbeat::all, sizeof(layout::heartbeat::all) / sizeof(SignalSpec)},
    {"PlantHeartbeat", kPlantHeartbeatId, kPlantHeartbeatDataId, "Plant", layout::heartbeat::all,
     sizeof(layout::heartbeat::all) / sizeof(SignalSpec)},
};
inline constexpr std::size_t kMessageCount = sizeof(kMessages) / sizeof(MessageSpec);

// Which protocol message a frame claims to be (by identifier only); nullptr if none.
constexpr const MessageSpec* find_message(const Frame& f) noexcept {
  if (f.extended || f.remote) return nullptr;
  for (const MessageSpec& m : kMessages)
    if (m.id == f.id) return &m;
  return nullptr;
}

// ---- encode / decode ----------------------------------------------------------------------
namespace detail {
constexpr Frame start_frame(std::uint32_t id) noexcept {
  Frame f{};
  f.id = id;
  f.dlc = 8;
  return f;
}
constexpr DecodeStatus check_frame(const Frame& f, std::uint32_t id, std::uint16_t data_id) noexcept {
  if (f.extended || f.remote || f.id != id) return DecodeStatus::wrong_id;
  if (f.dlc != 8) return DecodeStatus::wrong_length;
  if (!e2e_crc_ok(f.data, data_id)) return DecodeStatus::crc_mismatch;
  return DecodeStatus::ok;
}
// Reads an integer/enum signal; false if outside its declared range.
template <class T>
constexpr bool get(const std::uint8_t (&d)[8], const SignalSpec& s, T& out) noexcept {
  const std::int64_t raw = extract_bits(d, s);
  if (!raw_in_range(s, raw)) return false;
  out = static_cast<T>(raw);
  return true;
}
constexpr bool get_phys(const std::uint8_t (&d)[8], const SignalSpec& s, double& out) noexcept {
  const std::int64_t raw = extract_bits(d, s);
  if (!raw_in_range(s, raw)) return false;
  out = physical(s, raw);
  return true;
}
constexpr void put_int(std::uint8_t (&d)[8], const SignalSpec& s, std::int64_t v) noexcept {
  insert_bits(d, s, saturate_raw(s, v));
}
}  // namespace detail

// ApexState
constexpr Frame encode(const ApexState& m, std::uint8_t counter) noexcept {
  namespace L = layout::apex_state;
  Frame f = detail::start_frame(ApexState::kId);
  detail::put_int(f.data, L::mode, static_cast<std::int64_t>(m.mode));
  detail::put_int(f.data, L::apex_seq, m.apex_seq);
  encode_physical(f.data, L::y, m.y);
  encode_physical(f.data, L::xd, m.xd);
  e2e_protect(f.data, ApexState::kDataId, counter);
  return f;
}
constexpr DecodeStatus decode(const Frame& f, ApexState& out, std::uint8_t& counter) noexcept {
  namespace L = layout::apex_state;
  const DecodeStatus st = detail::check_frame(f, ApexState::kId, ApexState::kDataId);
  if (st != DecodeStatus::ok) return st;
  ApexState m{};
  if (!detail::get(f.data, L::mode, m.mode) || !detail::get(f.data, L::apex_seq, m.apex_seq) ||
      !detail::get_phys(f.data, L::y, m.y) || !detail::get_phys(f.data, L::xd, m.xd))
    return DecodeStatus::out_of_range;
  out = m;
  counter = read_counter(f.data);
  return DecodeStatus::ok;
}

// PlannedAction
constexpr Frame encode(const PlannedAction& m, std::uint8_t counter) noexcept {
  namespace L = layout::planned_action;
  Frame f = detail::start_frame(PlannedAction::kId);
  detail::put_int(f.data, L::fallback, m.fallback ? 1 : 0);
  detail::put_int(f.data, L::source, static_cast<std::int64_t>(m.source));
  detail::put_int(f.data, L::apex_seq, m.apex_seq);
  encode_physical(f.data, L::alpha, m.alpha);
  encode_physical(f.data, L::delta_l, m.delta_l);
  e2e_protect(f.data, PlannedAction::kDataId, counter);
  return f;
}
constexpr DecodeStatus decode(const Frame& f, PlannedAction& out, std::uint8_t& counter) noexcept {
  namespace L = layout::planned_action;
  const DecodeStatus st = detail::check_frame(f, PlannedAction::kId, PlannedAction::kDataId);
  if (st != DecodeStatus::ok) return st;
  PlannedAction m{};
  std::uint8_t fb = 0;
  if (!detail::get(f.data, L::fallback, fb) || !detail::get(f.data, L::source, m.source) ||
      !detail::get(f.data, L::apex_seq, m.apex_seq) ||
      !detail::get_phys(f.data, L::alpha, m.alpha) ||
      !detail::get_phys(f.data, L::delta_l, m.delta_l))
    return DecodeStatus::out_of_range;
  m.fallback = fb != 0;
  out = m;
  counter = read_counter(f.data);
  return DecodeStatus::ok;
}

// GoalCommand
constexpr Frame encode(const GoalCommand& m, std::uint8_t counter) noexcept {
  namespace L = layout::goal_command;
  Frame f = detail::start_frame(GoalCommand::kId);
  detail::put_int(f.data, L::horizon, m.horizon);
  detail::put_int(f.data, L::goal_id, m.goal_id);
  encode_physical(f.data, L::y_goal, m.y_goal);
  encode_physical(f.data, L::xd_goal, m.xd_goal);
  e2e_protect(f.data, GoalCommand::kDataId, counter);
  return f;
}
constexpr DecodeStatus decode(const Frame& f, GoalCommand& out, std::uint8_t& counter) noexcept {
  namespace L = layout::goal_command;
  const DecodeStatus st = detail::check_frame(f, GoalCommand::kId, GoalCommand::kDataId);
  if (st != DecodeStatus::ok) return st;
  GoalCommand m{};
  if (!detail::get(f.data, L::horizon, m.horizon) || !detail::get(f.data, L::goal_id, m.goal_id) ||
      !detail::get_phys(f.data, L::y_goal, m.y_goal) ||
      !detail::get_phys(f.data, L::xd_goal, m.xd_goal))
    return DecodeStatus::out_of_range;
  out = m;
  counter = read_counter(f.data);
  return DecodeStatus::ok;
}

// PlannerStatus
constexpr Frame encode(const PlannerStatus& m, std::uint8_t counter) noexcept {
  namespace L = layout::planner_status;
  Frame f = detail::start_frame(PlannerStatus::kId);
  detail::put_int(f.data, L::status, static_cast<std::int64_t>(m.status));
  detail::put_int(f.data, L::apex_seq_lo, m.apex_seq_lo);
  detail::put_int(f.data, L::iterations, m.iterations);
  detail::put_int(f.data, L::solve_time_us, m.solve_time_us);
  encode_physical(f.data, L::min_margin, m.min_margin);
  detail::put_int(f.data, L::fallback, m.fallback ? 1 : 0);
  e2e_protect(f.data, PlannerStatus::kDataId, counter);
  return f;
}
constexpr DecodeStatus decode(const Frame& f, PlannerStatus& out, std::uint8_t& counter) noexcept {
  namespace L = layout::planner_status;
  const DecodeStatus st = detail::check_frame(f, PlannerStatus::kId, PlannerStatus::kDataId);
  if (st != DecodeStatus::ok) return st;
  PlannerStatus m{};
  std::uint8_t fb = 0;
  if (!detail::get(f.data, L::status, m.status) ||
      !detail::get(f.data, L::apex_seq_lo, m.apex_seq_lo) ||
      !detail::get(f.data, L::iterations, m.iterations) ||
      !detail::get(f.data, L::solve_time_us, m.solve_time_us) ||
      !detail::get_phys(f.data, L::min_margin, m.min_margin) ||
      !detail::get(f.data, L::fallback, fb))
    return DecodeStatus::out_of_range;
  m.fallback = fb != 0;
  out = m;
  counter = read_counter(f.data);
  return DecodeStatus::ok;
}

// Heartbeats
namespace detail {
constexpr Frame encode_heartbeat(const Heartbeat& m, std::uint32_t id, std::uint16_t data_id,
                                 std::uint8_t counter) noexcept {
  namespace L = layout::heartbeat;
  Frame f = start_frame(id);
  put_int(f.data, L::state, static_cast<std::int64_t>(m.state));
  put_int(f.data, L::uptime_ms, m.uptime_ms);
  put_int(f.data, L::rx_errors, m.rx_errors);
  e2e_protect(f.data, data_id, counter);
  return f;
}
constexpr DecodeStatus decode_heartbeat(const Frame& f, std::uint32_t id, std::uint16_t data_id,
                                        Heartbeat& out, std::uint8_t& counter) noexcept {
  namespace L = layout::heartbeat;
  const DecodeStatus st = check_frame(f, id, data_id);
  if (st != DecodeStatus::ok) return st;
  Heartbeat m{};
  if (!get(f.data, L::state, m.state) || !get(f.data, L::uptime_ms, m.uptime_ms) ||
      !get(f.data, L::rx_errors, m.rx_errors))
    return DecodeStatus::out_of_range;
  out = m;
  counter = read_counter(f.data);
  return DecodeStatus::ok;
}
}  // namespace detail
constexpr Frame encode(const PlannerHeartbeat& m, std::uint8_t counter) noexcept {
  return detail::encode_heartbeat(m, PlannerHeartbeat::kId, PlannerHeartbeat::kDataId, counter);
}
constexpr Frame encode(const PlantHeartbeat& m, std::uint8_t counter) noexcept {
  return detail::encode_heartbeat(m, PlantHeartbeat::kId, PlantHeartbeat::kDataId, counter);
}
constexpr DecodeStatus decode(const Frame& f, PlannerHeartbeat& out, std::uint8_t& counter) noexcept {
  return detail::decode_heartbeat(f, PlannerHeartbeat::kId, PlannerHeartbeat::kDataId, out, counter);
}
constexpr DecodeStatus decode(const Frame& f, PlantHeartbeat& out, std::uint8_t& counter) noexcept {
  return detail::decode_heartbeat(f, PlantHeartbeat::kId, PlantHeartbeat::kDataId, out, counter);
}

// Overload without the counter, for tools that only read values.
template <class Msg>
constexpr DecodeStatus decode(const Frame& f, Msg& out) noexcept {
  std::uint8_t counter = 0;
  return decode(f, out, counter);
}

}  // namespace fmp::can
