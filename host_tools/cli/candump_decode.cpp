// candump_decode: decodes a `candump -L` log with the protocol's firmware decoder
// (firmware/include/fmp/can, checked against firmware/can/fmp_hopper.dbc by tests/can).
//   candump_decode LOG [--print] [--json FILE] [--min-ok N] [--si [--robot FILE]]
// --print writes every protocol frame decoded (signal names as in the DBC; in the bus's model
// units, or with --si in m and m/s of the robot, by default the build's). Exit 0 when the
// log parsed, has no unparsable line, and ApexState and PlannedAction each decoded >= N
// times (default 1); 2 when too few decoded; 66 when the log cannot be read or has a line
// that is not candump -L format (the summary is printed first).
#include <cstdio>
#include <iostream>

#include "cli/args.hpp"
#include "cli/robot_option.hpp"
#include "cli/tool.hpp"
#include "hil/candump.hpp"

namespace {
const char* kUsage =
    "usage: candump_decode LOG [--print] [--json FILE] [--min-ok N (1)] [--si] [--robot FILE]\n"
    "Decodes a candump -L log; PASS (exit 0) when ApexState and PlannedAction each decoded at\n"
    "least N times, FAIL (exit 2) when fewer, exit 66 when a line is not candump -L format.\n"
    "--print shows the signals in the bus's model units (l0, sqrt(g l0)); with --si in m and m/s of\n"
    "the robot of --robot FILE (default: the build's).\n";
}

int main(int argc, char** argv) {
  return fmp::host::run_tool("candump_decode", kUsage, argc, argv, [&] {
    fmp::host::Args args(argc, argv, 1, {"json", "min-ok", "robot"}, {"print", "si"}, 1);
    if (args.has("robot") && !args.has("si")) throw fmp::host::UsageError("--robot is for --si (the scales of SI units)");
    fmp::robot::SiScales units;
    if (args.has("si")) units = fmp::robot::SiScales::of(fmp::host::robot_option(args), true);
    if (args.positional().size() != 1) throw fmp::host::UsageError("the log file is missing");
    const auto min_ok = static_cast<std::uint64_t>(args.integer("min-ok", 1, 0, 1000000000L));
    const std::string& log = args.positional()[0];
    fmp::hil::CandumpSummary s;
    if (!fmp::hil::decode_candump(log, s, args.has("print") ? stdout : nullptr, units))
      throw fmp::host::InputError("cannot read " + log);
    fmp::hil::print_candump_summary(s, args.has("print") ? stderr : stdout);
    if (args.has("json")) {
      std::FILE* f = std::fopen(args.str("json").c_str(), "w");
      const bool written = f != nullptr && std::fprintf(f, "%s\n", fmp::hil::candump_summary_json(s).c_str()) > 0;
      if (f != nullptr && std::fclose(f) != 0) throw fmp::host::JobError("cannot write " + args.str("json"));
      if (!written) throw fmp::host::JobError("cannot write " + args.str("json"));
    }
    const bool pass = s.unparsed == 0 && s.ok[0] >= min_ok && s.ok[1] >= min_ok;
    std::fprintf(args.has("print") ? stderr : stdout, "candump: %s\n", pass ? "PASS" : "FAIL");
    if (s.unparsed > 0)
      throw fmp::host::InputError(log + ": " + std::to_string(s.unparsed) + " line(s) are not candump -L format");
    return pass ? fmp::host::kExitOk : fmp::host::kExitFailed;
  });
}
