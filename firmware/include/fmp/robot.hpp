// The robot a pair of learned models was trained for, as the planner needs it: its safe
// state-action box, goal tolerance and weights, in the model's nondimensional units (lengths
// over the leg's rest length, speeds over sqrt(g L0)). The code generator writes one into
// every model header (`static constexpr fmp::RobotData robot`) from the robot's description
// file (robots/NAME.json), so the planner's box has exactly one source.
#pragma once
#include <cstdint>

namespace fmp {

struct Range {
  double lo, hi;
  constexpr bool contains(double v) const noexcept { return v >= lo && v <= hi; }
  constexpr double mid() const noexcept { return 0.5 * (lo + hi); }
  constexpr double half_width() const noexcept { return 0.5 * (hi - lo); }
};

struct RobotData {
  const char* name;        // the description's name
  std::uint64_t hash;      // FNV-1a 64 of the description's canonical text
  Range y, xd;             // apex state box: height, forward speed
  Range alpha, dL;         // action box: leg angle at touchdown, leg extension
  double goal_tolerance_y, goal_tolerance_xd;  // what counts as the goal reached
  double objective_y, objective_xd;            // state objective H = diag(objective_y, objective_xd)
  double margin_weights[4];                    // W of the margin's norm, over (y, xd, alpha, dL)
};

// Two models belong together when they were trained for the same description.
constexpr bool same_robot(const RobotData& a, const RobotData& b) noexcept { return a.hash == b.hash; }

}  // namespace fmp
