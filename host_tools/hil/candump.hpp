// Decoding a `candump -L` log with the protocol's firmware decoder (the layout tests/can
// checks against firmware/can/fmp_hopper.dbc signal by signal).
//   line format: "(1700000000.123456) vcan0 100#0011223344556677"
// With `candump -d`, candump reports the frames its socket dropped in lines
//   "DROPCOUNT: dropped 3 CAN frames on 'vcan0' socket (total drops 7)"
// which are counted (candump_dropped = the last total), not treated as unparsable.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>

#include "fmp/can/can.hpp"
#include "robot/description.hpp"

namespace fmp::hil {

struct CandumpSummary {
  std::uint64_t lines = 0, unparsed = 0, foreign = 0;
  std::uint64_t candump_dropped = 0;  // frames candump itself lost (`candump -d` DROPCOUNT lines)
  double t_first = 0, t_last = 0;
  std::uint64_t ok[can::kMessageCount] = {};
  std::uint64_t rejected[can::kMessageCount][5] = {};  // by DecodeStatus
  double seconds() const { return t_last - t_first; }
  double frames_per_s() const { return seconds() > 0 ? double(lines) / seconds() : 0.0; }
  // Classical CAN at 500 kbit/s carries ~4000 8-byte frames/s (~125 bit/frame with stuffing);
  // on vcan the "load" is the frame rate relative to that.
  double load_percent_500k() const { return 100.0 * frames_per_s() / 4000.0; }
  std::uint64_t rejected_total(std::size_t m) const {
    std::uint64_t n = 0;
    for (int i = 1; i < 5; ++i) n += rejected[m][i];
    return n;
  }
};

// Parses one candump -L line into a frame; false if it is not one.
bool parse_candump_line(const char* line, double& ts, can::Frame& f);
// Decodes a whole log. `print` (optional) gets one decoded line per protocol frame.
// The bus carries model units (l0, sqrt(g l0)); `units` with si prints them in m and m/s.
bool decode_candump(const std::string& path, CandumpSummary& s, std::FILE* print = nullptr,
                    const robot::SiScales& units = {});
// Human summary and JSON.
void print_candump_summary(const CandumpSummary& s, std::FILE* out);
std::string candump_summary_json(const CandumpSummary& s);

}  // namespace fmp::hil
