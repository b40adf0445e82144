// Fuzzes the robot description reader (host_tools/robot/description.hpp): any bytes either are
// refused with a DescriptionError naming the source, or give a description whose model units
// are usable: finite, non-empty boxes, simulator parameters the simulator accepts, and a hash
// that the same text gives again. Any other exception escapes and is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "fuzz_support.hpp"
#include "robot/description.hpp"

using namespace fmp;

namespace {
bool finite_range(const Range& r) { return std::isfinite(r.lo) && std::isfinite(r.hi) && r.lo < r.hi; }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  robot::Description d;
  try {
    d = robot::parse(text, "fuzz.json");
  } catch (const robot::DescriptionError& e) {
    FMP_FUZZ_CHECK(std::strncmp(e.what(), "fuzz.json: ", 11) == 0);
    return 0;
  }
  const robot::Model m = robot::nondimensional(d);
  FMP_FUZZ_CHECK(m.params.validate()[0] == '\0');
  FMP_FUZZ_CHECK(finite_range(m.y) && finite_range(m.xd) && finite_range(m.alpha) && finite_range(m.dL));
  FMP_FUZZ_CHECK(m.y.lo > 0 && m.alpha.lo > -1.5708 && m.alpha.hi < 1.5708);
  FMP_FUZZ_CHECK(m.goal_tolerance_y > 0 && m.goal_tolerance_xd > 0 && std::isfinite(m.goal_tolerance_y) &&
                 std::isfinite(m.goal_tolerance_xd));
  for (double w : m.margin_weights) FMP_FUZZ_CHECK(w > 0 && std::isfinite(w));
  FMP_FUZZ_CHECK(robot::parse(text, "again.json").hash == d.hash);
  const RobotData r = robot::robot_data(d);
  FMP_FUZZ_CHECK(r.hash == d.hash && std::string(r.name) == d.name);
  return 0;
}
