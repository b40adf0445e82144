// The DBC file and the C++ layout must not drift: parse firmware/can/fmp_hopper.dbc with a
// small parser and compare every message and signal against fmp::can::kMessages.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "fmp/can/can.hpp"

using namespace fmp::can;

namespace {
struct DbcSignal {
  std::string name;
  int start = -1, length = -1;
  char byte_order = '?';  // '1' Intel, '0' Motorola
  char sign = '?';        // '+' unsigned, '-' signed
  double factor = 0, offset = 0, min = 0, max = 0;
  std::string unit;
};
struct DbcMessage {
  std::uint32_t id = 0;
  std::string name, sender;
  int dlc = -1;
  std::vector<DbcSignal> signals;
  long data_id = -1;
  std::map<std::string, std::map<long, std::string>> values;  // VAL_ tables per signal
};

std::map<std::uint32_t, DbcMessage> parse_dbc(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::map<std::uint32_t, DbcMessage> msgs;
  const std::regex bo(R"(^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)\s*$)");
  const std::regex sg(
      R"(^\s+SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)\s*\[([^|]+)\|([^\]]+)\]\s*"([^"]*)\"\s*(.*)$)");
  const std::regex ba(R"(^BA_\s+"E2E_DataID"\s+BO_\s+(\d+)\s+(\d+)\s*;)");
  const std::regex val(R"(^VAL_\s+(\d+)\s+(\w+)\s+(.*);\s*$)");
  std::string line;
  DbcMessage* cur = nullptr;
  std::smatch m;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (std::regex_match(line, m, bo)) {
      const auto id = static_cast<std::uint32_t>(std::stoul(m[1]));
      REQUIRE(msgs.count(id) == 0);
      DbcMessage& dm = msgs[id];
      dm.id = id;
      dm.name = m[2];
      dm.dlc = std::stoi(m[3]);
      dm.sender = m[4];
      cur = &dm;
    } else if (std::regex_match(line, m, sg)) {
      REQUIRE(cur != nullptr);
      DbcSignal s;
      s.name = m[1];
      s.start = std::stoi(m[2]);
      s.length = std::stoi(m[3]);
      s.byte_order = m[4].str()[0];
      s.sign = m[5].str()[0];
      s.factor = std::stod(m[6]);
      s.offset = std::stod(m[7]);
      s.min = std::stod(m[8]);
      s.max = std::stod(m[9]);
      s.unit = m[10];
      cur->signals.push_back(s);
    } else if (std::regex_search(line, m, ba)) {
      const auto id = static_cast<std::uint32_t>(std::stoul(m[1]));
      REQUIRE(msgs.count(id) == 1);
      msgs[id].data_id = std::stol(m[2]);
    } else if (std::regex_match(line, m, val)) {
      const auto id = static_cast<std::uint32_t>(std::stoul(m[1]));
      REQUIRE(msgs.count(id) == 1);
      auto& table = msgs[id].values[m[2]];
      const std::string body = m[3];
      const std::regex pair(R"((-?\d+)\s+"([^"]*)\")");
      for (auto it = std::sregex_iterator(body.begin(), body.end(), pair); it != std::sregex_iterator(); ++it)
        table[std::stol((*it)[1])] = (*it)[2];
    } else if (line.rfind("BO_ ", 0) == 0 || line.rfind(" SG_ ", 0) == 0) {
      FAIL("unparsed DBC line: " << line);
    } else if (line.empty()) {
      cur = nullptr;
    }
  }
  return msgs;
}

bool same(double a, double b) { return std::fabs(a - b) <= 1e-12 * std::fmax(1.0, std::fabs(b)); }

const std::string kDbc = std::string(FMP_SOURCE_DIR) + "/firmware/can/fmp_hopper.dbc";
}  // namespace

TEST_CASE("DBC describes exactly the C++ messages", "[can][dbc]") {
  const auto dbc = parse_dbc(kDbc);
  CHECK(dbc.size() == kMessageCount);
  for (const MessageSpec& spec : kMessages) {
    INFO("message " << spec.name);
    REQUIRE(dbc.count(spec.id) == 1);
    const DbcMessage& dm = dbc.at(spec.id);
    CHECK(dm.name == spec.name);
    CHECK(dm.dlc == 8);
    CHECK(dm.sender == spec.sender);
    CHECK(dm.data_id == spec.data_id);
    CHECK(spec.id <= kStandardIdMask);
  }
}

TEST_CASE("every DBC signal matches the C++ layout bit for bit", "[can][dbc]") {
  const auto dbc = parse_dbc(kDbc);
  for (const MessageSpec& spec : kMessages) {
    REQUIRE(dbc.count(spec.id) == 1);
    const DbcMessage& dm = dbc.at(spec.id);
    REQUIRE(dm.signals.size() == spec.signal_count);
    for (std::size_t i = 0; i < spec.signal_count; ++i) {
      const SignalSpec& s = spec.signals[i];
      const DbcSignal& d = dm.signals[i];
      INFO(spec.name << "." << s.name);
      CHECK(d.name == s.name);
      CHECK(d.start == s.start_bit);
      CHECK(d.length == s.length);
      CHECK(d.byte_order == '1');  // Intel, as signal.hpp packs
      CHECK(d.sign == (s.is_signed ? '-' : '+'));
      CHECK(same(d.factor, s.factor));
      CHECK(same(d.offset, s.offset));
      CHECK(same(d.min, s.min));
      CHECK(same(d.max, s.max));
      CHECK(d.unit == s.unit);
      // Enumerated signals: the value table covers exactly the declared range.
      auto vt = dm.values.find(s.name);
      if (vt != dm.values.end()) {
        CHECK(static_cast<double>(vt->second.begin()->first) == s.min);
        CHECK(static_cast<double>(vt->second.rbegin()->first) == s.max);
        CHECK(static_cast<double>(vt->second.size()) == s.max - s.min + 1);
      }
    }
  }
}

TEST_CASE("DBC value tables use the firmware's names", "[can][dbc]") {
  const auto dbc = parse_dbc(kDbc);
  const auto& status = dbc.at(kPlannerStatusId).values.at("Status");
  for (int v = 0; v <= 8; ++v) CHECK(status.at(v) == fmp::to_string(static_cast<fmp::Status>(v)));
  CHECK(dbc.at(kPlannedActionId).values.at("Source").size() == 4);
  CHECK(dbc.at(kApexStateId).values.at("Mode").at(1) == "reset_after_fall");
}

TEST_CASE("a DBC-driven generic decoder reads what encode wrote", "[can][dbc]") {
  // Decode purely from the parsed DBC (as candump + cantools would) and compare.
  const auto dbc = parse_dbc(kDbc);
  auto dbc_value = [&](const Frame& f, const std::string& sig) {
    const DbcMessage& dm = dbc.at(f.id);
    for (const DbcSignal& d : dm.signals) {
      if (d.name != sig) continue;
      std::uint64_t word = 0;
      for (int i = 0; i < 8; ++i) word |= std::uint64_t{f.data[i]} << (8 * i);
      std::uint64_t raw = (word >> d.start) & ((1ull << d.length) - 1);
      std::int64_t v = static_cast<std::int64_t>(raw);
      if (d.sign == '-' && (raw >> (d.length - 1)) & 1) v -= std::int64_t{1} << d.length;
      return static_cast<double>(v) * d.factor + d.offset;
    }
    FAIL("no signal " << sig);
    return 0.0;
  };
  const Frame a = encode(PlannedAction{true, ActionSource::previous_plan, 321, -0.4321, 0.1234}, 9);
  CHECK(dbc_value(a, "Alpha") == Approx(-0.4321).margin(2.5e-5));
  CHECK(dbc_value(a, "DeltaL") == Approx(0.1234).margin(5e-6));
  CHECK(dbc_value(a, "ApexSeq") == 321);
  CHECK(dbc_value(a, "Counter") == 9);
  CHECK(dbc_value(a, "Fallback") == 1);
  CHECK(dbc_value(a, "Source") == 1);
  const Frame s = encode(ApexState{ApexMode::stopped, 65535, 1.9999, -3.5}, 15);
  CHECK(dbc_value(s, "Y") == Approx(1.9999).margin(5e-5));
  CHECK(dbc_value(s, "Xd") == Approx(-3.5).margin(6.25e-5));
  CHECK(dbc_value(s, "Mode") == 2);
  CHECK(dbc_value(s, "CRC") == s.data[0]);
}
