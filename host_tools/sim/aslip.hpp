// The aSLIP hopper simulator: one apex-to-apex step, exactly as docs/model.md §1-4 defines
// it. Flight is closed form; stance is integrated with an adaptive Dormand-Prince
// 8(5,3) method (DOP853), and every event (touchdown, maximum compression, liftoff, each failure) is
// located on the dense output and polished with Newton steps, not taken at the nearest step.
//
// Everything is a pure function of its arguments: no hidden state, safe from any thread.
#pragma once
#include <cstdint>
#include <vector>

namespace fmp::sim {

// Outcome of one step (spec §4). `valid` or the first failure met; `bad_input` for non-finite
// inputs or parameters.
enum class StepStatus : std::uint8_t {
  valid = 0,
  no_touchdown,
  unloaded_at_touchdown,
  slip,
  body_hits_ground,
  stance_timeout,
  no_apex,
  bad_input,
};
constexpr int kStepStatusCount = 8;
const char* to_string(StepStatus s);
// Parses a status name; returns false if unknown.
bool parse_status(const char* name, StepStatus& out);

// Actuator profile during stance (spec §3.2): a step of the rest length at maximum
// compression (the default and the reference), or a linear ramp over `ramp_time`.
enum class ActuatorProfile : std::uint8_t { step = 0, ramp = 1 };

// Model parameters and integration tolerances, with the spec's defaults.
struct Params {
  double stiffness = 20.0;      // k
  double damping_ratio = 0.1;   // zeta; damping b = 2 zeta sqrt(k)
  double friction = 0.5;        // mu
  ActuatorProfile actuator = ActuatorProfile::step;
  double ramp_time = 0.1;       // T_r, used only with ActuatorProfile::ramp
  double stance_timeout = 10.0; // stance longer than this fails
  double rel_tol = 1e-10;       // integrator: relative error per step
  double abs_tol = 1e-11;       // integrator: absolute error per step
  int max_integrator_steps = 200000;

  double damping() const;       // b
  // Empty string if valid, otherwise which field is wrong and why.
  const char* validate() const;
};

// The state-action box is the robot's, not the simulator's: robot::Model (robot/description.hpp).
// The simulator simulates any finite input.

enum class Phase : std::uint8_t { flight_down = 0, compression = 1, extension = 2, flight_up = 3 };
const char* to_string(Phase p);

// One sample of the dense trajectory (absolute time and position).
struct TrajectoryPoint {
  double t, x, y, xd, yd;
  double foot_x, foot_y;  // foot position (in flight: where the leg tip is held)
  double leg_length;      // |body - foot|
  double leg_force;       // axial force, 0 in flight
  Phase phase;
};

struct StepResult {
  StepStatus status = StepStatus::bad_input;
  // Next apex relative to this one (valid steps only; NaN otherwise).
  double dx, y1, xd1;
  // Phase durations: flight to touchdown, stance, flight from liftoff to apex.
  double t_touchdown, t_stance, t_apex;
  double t_max_compression;  // time from touchdown to maximum compression
  double foot_x;             // foot position relative to the starting apex x
  int integrator_steps = 0;  // accepted stance steps (for diagnostics and benchmarks)
};

// Optional request for the dense trajectory: `sample_dt` spacing (events are always included).
struct TrajectoryRequest {
  std::vector<TrajectoryPoint>* out = nullptr;
  double sample_dt = 0.01;
  double x0 = 0.0;  // absolute x of the starting apex
  double t0 = 0.0;  // absolute time of the starting apex
};

// Simulates one apex-to-apex step from apex (x, y, xd) with action (alpha, dL).
StepResult step(const Params& p, double y, double xd, double alpha, double dL,
                const TrajectoryRequest& traj = {});

}  // namespace fmp::sim
