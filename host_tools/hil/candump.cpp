#include "hil/candump.hpp"

#include <cstdlib>
#include <cstring>

namespace fmp::hil {

using namespace fmp::can;

bool parse_candump_line(const char* line, double& ts, Frame& f) {
  char ifn[32], body[160];
  if (std::sscanf(line, "(%lf) %31s %159s", &ts, ifn, body) != 3) return false;
  char* hash = std::strchr(body, '#');
  if (!hash) return false;
  *hash = 0;
  f = Frame{};
  const std::size_t idlen = std::strlen(body);
  if (idlen == 0 || idlen > 8) return false;
  f.extended = idlen > 3;
  char* end = nullptr;
  f.id = static_cast<std::uint32_t>(std::strtoul(body, &end, 16));
  if (*end != 0) return false;
  const char* hex = hash + 1;
  if (*hex == '#') return false;  // CAN FD: not ours
  if (*hex == 'R') {
    f.remote = true;
    return true;
  }
  std::size_t n = std::strlen(hex);
  if (n % 2 != 0 || n > 16) return false;
  f.dlc = static_cast<std::uint8_t>(n / 2);
  for (std::uint8_t i = 0; i < f.dlc; ++i) {
    char b[3] = {hex[2 * i], hex[2 * i + 1], 0};
    f.data[i] = static_cast<std::uint8_t>(std::strtoul(b, &end, 16));
    if (*end != 0) return false;
  }
  return true;
}

namespace {
template <class Msg>
DecodeStatus dec(const Frame& f, Msg& m, std::uint8_t& c) {
  return decode(f, m, c);
}
}  // namespace

bool decode_candump(const std::string& path, CandumpSummary& s, std::FILE* print, const robot::SiScales& u) {
  const char* lu = u.si ? " m" : "";
  const char* su = u.si ? " m/s" : "";
  std::FILE* in = std::fopen(path.c_str(), "r");
  if (!in) return false;
  char line[512];
  while (std::fgets(line, sizeof line, in)) {
    double ts = 0;
    Frame f;
    if (!parse_candump_line(line, ts, f)) {
      unsigned long long total = 0;
      const char* drop = std::strstr(line, "(total drops ");
      if (std::strncmp(line, "DROPCOUNT:", 10) == 0 && drop && std::sscanf(drop, "(total drops %llu)", &total) == 1)
        s.candump_dropped = total;
      else
        ++s.unparsed;
      continue;
    }
    if (s.lines++ == 0) s.t_first = ts;
    s.t_last = ts;
    const MessageSpec* m = find_message(f);
    if (!m) {
      ++s.foreign;
      continue;
    }
    const std::size_t idx = static_cast<std::size_t>(m - kMessages);
    std::uint8_t c = 0;
    DecodeStatus st = DecodeStatus::wrong_id;
    char text[200] = "";
    switch (f.id) {
      case kApexStateId: {
        ApexState x;
        if ((st = dec(f, x, c)) == DecodeStatus::ok)
          std::snprintf(text, sizeof text, "Mode=%u ApexSeq=%u Y=%.4f%s Xd=%.6f%s", unsigned(x.mode), x.apex_seq,
                        x.y * u.length, lu, x.xd * u.speed, su);
        break;
      }
      case kPlannedActionId: {
        PlannedAction x;
        if ((st = dec(f, x, c)) == DecodeStatus::ok)
          std::snprintf(text, sizeof text, "Fallback=%d Source=%u ApexSeq=%u Alpha=%.5f DeltaL=%.5f%s", x.fallback ? 1 : 0,
                        unsigned(x.source), x.apex_seq, x.alpha, x.delta_l * u.length, lu);
        break;
      }
      case kGoalCommandId: {
        GoalCommand x;
        if ((st = dec(f, x, c)) == DecodeStatus::ok)
          std::snprintf(text, sizeof text, "Horizon=%u GoalId=%u YGoal=%.4f%s XdGoal=%.6f%s", unsigned(x.horizon),
                        x.goal_id, x.y_goal * u.length, lu, x.xd_goal * u.speed, su);
        break;
      }
      case kPlannerStatusId: {
        PlannerStatus x;
        if ((st = dec(f, x, c)) == DecodeStatus::ok)
          std::snprintf(text, sizeof text, "Status=%s ApexSeqLo=%u Iterations=%u SolveTime=%u MinMargin=%.4f Fallback=%d",
                        to_string(x.status), unsigned(x.apex_seq_lo), unsigned(x.iterations), unsigned(x.solve_time_us),
                        x.min_margin, x.fallback ? 1 : 0);
        break;
      }
      case kPlannerHeartbeatId: {
        PlannerHeartbeat x;
        if ((st = dec(f, x, c)) == DecodeStatus::ok)
          std::snprintf(text, sizeof text, "State=%u Uptime=%u RxErrors=%u", unsigned(x.state), x.uptime_ms, unsigned(x.rx_errors));
        break;
      }
      case kPlantHeartbeatId: {
        PlantHeartbeat x;
        if ((st = dec(f, x, c)) == DecodeStatus::ok)
          std::snprintf(text, sizeof text, "State=%u Uptime=%u RxErrors=%u", unsigned(x.state), x.uptime_ms, unsigned(x.rx_errors));
        break;
      }
      default: break;
    }
    if (st == DecodeStatus::ok) ++s.ok[idx];
    else ++s.rejected[idx][static_cast<int>(st)];
    if (print) {
      if (st == DecodeStatus::ok) std::fprintf(print, "%.6f %s Counter=%u %s\n", ts, m->name, unsigned(c), text);
      else std::fprintf(print, "%.6f %s REJECTED %s\n", ts, m->name, to_string(st));
    }
  }
  std::fclose(in);
  return true;
}

void print_candump_summary(const CandumpSummary& s, std::FILE* out) {
  std::fprintf(out,
               "candump: %llu frames over %.2f s = %.0f frames/s (%.0f %% of a 500 kbit/s classical CAN bus, "
               "~4000 frames/s), foreign %llu, unparsed %llu\n",
               (unsigned long long)s.lines, s.seconds(), s.frames_per_s(), s.load_percent_500k(),
               (unsigned long long)s.foreign, (unsigned long long)s.unparsed);
  if (s.candump_dropped) std::fprintf(out, "candump: candump itself dropped %llu frames\n", (unsigned long long)s.candump_dropped);
  for (std::size_t i = 0; i < kMessageCount; ++i)
    std::fprintf(out, "candump: %-16s ok %llu rejected %llu (wrong_length %llu crc %llu range %llu)\n", kMessages[i].name,
                 (unsigned long long)s.ok[i], (unsigned long long)s.rejected_total(i),
                 (unsigned long long)s.rejected[i][2], (unsigned long long)s.rejected[i][3],
                 (unsigned long long)s.rejected[i][4]);
}

std::string candump_summary_json(const CandumpSummary& s) {
  char buf[256];
  std::string j = "{";
  std::snprintf(buf, sizeof buf, "\"frames\": %llu, \"seconds\": %.3f, \"frames_per_s\": %.1f, \"load_percent_500k\": %.1f, "
                "\"foreign\": %llu, \"unparsed\": %llu, \"candump_dropped\": %llu, \"messages\": {",
                (unsigned long long)s.lines, s.seconds(), s.frames_per_s(), s.load_percent_500k(),
                (unsigned long long)s.foreign, (unsigned long long)s.unparsed, (unsigned long long)s.candump_dropped);
  j += buf;
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    std::snprintf(buf, sizeof buf,
                  "%s\"%s\": {\"ok\": %llu, \"rejected\": %llu, \"wrong_length\": %llu, \"crc\": %llu, \"out_of_range\": %llu}",
                  i ? ", " : "", kMessages[i].name, (unsigned long long)s.ok[i], (unsigned long long)s.rejected_total(i),
                  (unsigned long long)s.rejected[i][2], (unsigned long long)s.rejected[i][3],
                  (unsigned long long)s.rejected[i][4]);
    j += buf;
  }
  return j + "}}";
}

}  // namespace fmp::hil
