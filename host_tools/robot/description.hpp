// A robot description file (robots/<name>.json): a hopper's physical parameters in SI, its
// actuator limits, safe state-action box, goal tolerance and weights. Every tool reads the
// robot from one (--robot FILE; the default is the build's, compiled in) and works in the
// model's nondimensional units internally: lengths over the leg's rest length L0, speeds over
// sqrt(g L0), times over sqrt(L0 / g), stiffness k = K L0 / (m g).
#pragma once
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fmp/robot.hpp"
#include "sim/aslip.hpp"

namespace fmp::robot {

// A description that cannot be read or is malformed. what() reads
// "FILE: field 'physical.mass_kg': must be > 0 (got -1)", or names the line for bad JSON.
struct DescriptionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Interval {
  double lo = 0, hi = 0;
};

// The description as written, in SI units.
struct Description {
  std::string name;
  int version = 0;
  std::string comment;
  // physical
  double mass = 0, leg_rest_length = 0, gravity = 0, leg_stiffness = 0, damping_ratio = 0, friction = 0;
  // actuator limits and the boxes
  Interval leg_angle_limits, leg_extension_limits;
  Interval apex_height, forward_speed;  // state box
  Interval leg_angle, leg_extension;    // action box
  double stance_timeout = 0;
  double goal_tolerance_height = 0, goal_tolerance_speed = 0;
  // Weights act on the nondimensional coordinates, so they are dimensionless.
  double objective_height = 0, objective_speed = 0;
  std::array<double, 4> margin_weights{};  // over (apex height, forward speed, leg angle, leg extension)

  std::string source;      // the file it came from, or "built-in aslip-paper.json"
  std::uint64_t hash = 0;  // FNV-1a 64 of the canonical text (whitespace, key order and comment ignored)

  double length_scale() const { return leg_rest_length; }
  double speed_scale() const;  // sqrt(g L0)
  double time_scale() const;   // sqrt(L0 / g)
};

// Model units -> SI for one robot: a quantity in model units times its scale is in SI. The
// identity unless `si` (the tools' --si, which read and write SI).
struct SiScales {
  bool si = false;
  double length = 1, speed = 1, time = 1, force = 1;
  // The scales of robot d when si, else the identity.
  static SiScales of(const Description& d, bool si);
};

// The same robot in model units: what the simulator, the sampler and the planner use.
struct Model {
  std::string name;        // the description's
  std::uint64_t hash = 0;  // the description's
  sim::Params params;  // stiffness, damping ratio, friction, stance timeout; default tolerances
  Range y{}, xd{}, alpha{}, dL{};
  double goal_tolerance_y = 0, goal_tolerance_xd = 0;
  double objective_y = 0, objective_xd = 0;
  std::array<double, 4> margin_weights{};

  bool contains_state(double y_, double xd_) const { return y.contains(y_) && xd.contains(xd_); }
  bool contains(double y_, double xd_, double alpha_, double dL_) const {
    return contains_state(y_, xd_) && alpha.contains(alpha_) && dL.contains(dL_);
  }
};

// Parses and checks a description. `source` names it in errors. Throws DescriptionError on
// the first problem: bad JSON (with its line), a missing, unknown or mistyped field, a value
// out of its range, an empty or inverted interval, an action box outside the actuator
// limits, or a state box in which no step can touch down.
Description parse(const std::string& text, const std::string& source);
// Reads and parses a file. Throws DescriptionError (also when it cannot be read).
Description load(const std::string& path);
// The build's robot (CMake FMP_ROBOT, by default robots/aslip-paper.json), compiled in: every
// tool's default, and the robot of the build's model headers.
const Description& builtin();
// Its text as compiled in, and the file name it came from.
const char* builtin_text();
const char* builtin_file();

Model nondimensional(const Description& d);
// nondimensional(builtin()), computed once.
const Model& builtin_model();
// Model units -> SI, for what a person reads.
double height_si(const Description& d, double y);
double speed_si(const Description& d, double xd);

// The planner's view, as the code generator writes it into model headers. The returned
// name points into `d`, so `d` must outlive the result.
RobotData robot_data(const Description& d);

// "aslip-paper (fnv1a64:0123456789abcdef)"
std::string identify(const Description& d);
std::string hash_hex(std::uint64_t hash);

}  // namespace fmp::robot
