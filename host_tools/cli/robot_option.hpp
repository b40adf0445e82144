// --robot FILE, shared by the tools: a description that cannot be read or is malformed is an
// input error (exit 66) naming the file, the field and the reason, before any work starts.
#pragma once
#include <string>

#include "cli/args.hpp"
#include "cli/tool.hpp"
#include "fmp/robot.hpp"
#include "robot/description.hpp"

namespace fmp::host {

inline robot::Description load_robot(const std::string& path) {
  try {
    return robot::load(path);
  } catch (const robot::DescriptionError& e) {
    throw InputError(e.what());
  }
}

// The robot of --robot FILE (default: the build's, compiled in: the paper's unless CMake's FMP_ROBOT says otherwise).
inline robot::Description robot_option(const Args& args) {
  return args.has("robot") ? load_robot(args.str("robot")) : robot::builtin();
}

// The same, for a tool that plans with the build's compiled models (`models`, a header's
// RobotData): a description of another robot is refused, since the models know nothing of it.
inline robot::Description robot_option(const Args& args, const RobotData& models) {
  robot::Description d = robot_option(args);
  if (d.hash != models.hash)
    throw InputError(d.source + ": describes " + robot::identify(d) + ", but this build's models were trained for " +
                     models.name + " (fnv1a64:" + robot::hash_hex(models.hash) +
                     "); build against that robot's model headers to plan for it");
  return d;
}

}  // namespace fmp::host
