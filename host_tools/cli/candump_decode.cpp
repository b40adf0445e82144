// candump_decode: decodes a `candump -L` log with the protocol's firmware decoder
// (firmware/include/fmp/can, checked against firmware/can/fmp_hopper.dbc by tests/can).
//   candump_decode LOG [--print] [--json FILE] [--min-ok N]
// --print writes every protocol frame decoded (signal names as in the DBC). Exit 0 when the
// log parsed, has no unparsable line, and ApexState and PlannedAction each decoded >= N
// times (default 1); 1 otherwise; 2 on usage errors.
#include <cstdio>
#include <iostream>

#include "cli/args.hpp"
#include "hil/candump.hpp"

int main(int argc, char** argv) {
  try {
    fmp::host::Args args(argc, argv, 1, {"json", "min-ok"}, {"print", "help"});
    if (args.has("help") || args.positional().size() != 1) {
      std::cerr << "usage: candump_decode LOG [--print] [--json FILE] [--min-ok N]\n";
      return 2;
    }
    fmp::hil::CandumpSummary s;
    if (!fmp::hil::decode_candump(args.positional()[0], s, args.has("print") ? stdout : nullptr)) {
      std::cerr << "candump_decode: cannot read " << args.positional()[0] << '\n';
      return 2;
    }
    fmp::hil::print_candump_summary(s, args.has("print") ? stderr : stdout);
    if (args.has("json")) {
      std::FILE* f = std::fopen(args.str("json").c_str(), "w");
      if (f) {
        std::fprintf(f, "%s\n", fmp::hil::candump_summary_json(s).c_str());
        std::fclose(f);
      }
    }
    const auto min_ok = static_cast<std::uint64_t>(args.integer("min-ok", 1, 0, 1000000000L));
    const bool pass = s.unparsed == 0 && s.ok[0] >= min_ok && s.ok[1] >= min_ok;
    std::fprintf(args.has("print") ? stderr : stdout, "candump: %s\n", pass ? "PASS" : "FAIL");
    return pass ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "candump_decode: " << e.what() << '\n';
    return 2;
  }
}
