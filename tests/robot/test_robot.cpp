#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "fmp/footstep_planner.hpp"
#include "fmp/node.hpp"
#include "fmp/models/failure_margin.hpp"
#include "fmp/models/return_map.hpp"
#include "robot/description.hpp"
#include "sim/aslip.hpp"

using namespace fmp;
using nlohmann::json;

namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kPaperPath = std::string(FMP_SOURCE_DIR) + "/robots/aslip-paper.json";
const std::string kSmallPath = std::string(FMP_SOURCE_DIR) + "/robots/small-hopper.json";

// The paper's description with one edit applied; the parse error it gives.
template <class Edit>
std::string error_after(Edit edit) {
  json j = json::parse(read(kPaperPath));
  edit(j);
  try {
    robot::parse(j.dump(2), "edited.json");
  } catch (const robot::DescriptionError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("robot: the paper's description is the spec's model, in its units", "[robot]") {
  const robot::Description d = robot::load(kPaperPath);
  CHECK(d.name == "aslip-paper");
  const robot::Model m = robot::nondimensional(d);
  const sim::Params spec;  // the spec's parameters (docs/model.md)
  CHECK(m.params.stiffness == spec.stiffness);
  CHECK(m.params.damping_ratio == spec.damping_ratio);
  CHECK(m.params.friction == spec.friction);
  CHECK(m.params.stance_timeout == spec.stance_timeout);
  // The spec's box (docs/model.md §2), exactly.
  CHECK(m.y.lo == 0.8);
  CHECK(m.y.hi == 1.2);
  CHECK(m.xd.lo == -1.0);
  CHECK(m.xd.hi == 1.0);
  CHECK(m.alpha.lo == -0.6);
  CHECK(m.alpha.hi == 0.6);
  CHECK(m.dL.lo == -0.05);
  CHECK(m.dL.hi == 0.15);
  CHECK(m.goal_tolerance_y == 0.01);
  CHECK(m.goal_tolerance_xd == 0.02);
  CHECK(m.margin_weights == std::array<double, 4>{6.25, 0.25, 0.309, 2.5});
  // The firmware planner's box is the models', which is the description's.
  using Box = HopperBox<double>;
  CHECK(Box::y_min() == m.y.lo);
  CHECK(Box::y_max() == m.y.hi);
  CHECK(Box::xd_min() == m.xd.lo);
  CHECK(Box::xd_max() == m.xd.hi);
  CHECK(Box::alpha_min() == m.alpha.lo);
  CHECK(Box::alpha_max() == m.alpha.hi);
  CHECK(Box::dL_min() == m.dL.lo);
  CHECK(Box::dL_max() == m.dL.hi);
  CHECK(HopperBox<float>::y_min() == 0.8f);
}

TEST_CASE("robot: the compiled-in default is robots/aslip-paper.json", "[robot]") {
  CHECK(std::string(robot::builtin_text()) == read(kPaperPath));
  CHECK(robot::builtin().hash == robot::load(kPaperPath).hash);
  CHECK(robot::builtin().source == "built-in aslip-paper.json");
}

TEST_CASE("robot: the committed model headers were trained for the paper's robot", "[robot]") {
  const RobotData expect = robot::robot_data(robot::builtin());
  for (const RobotData& r : {models::ReturnMapModel::robot, models::FailureMarginModel::robot}) {
    CHECK(std::string(r.name) == "aslip-paper");
    CHECK(r.hash == expect.hash);
    CHECK(r.y.lo == expect.y.lo);
    CHECK(r.y.hi == expect.y.hi);
    CHECK(r.xd.lo == expect.xd.lo);
    CHECK(r.xd.hi == expect.xd.hi);
    CHECK(r.alpha.lo == expect.alpha.lo);
    CHECK(r.alpha.hi == expect.alpha.hi);
    CHECK(r.dL.lo == expect.dL.lo);
    CHECK(r.dL.hi == expect.dL.hi);
    CHECK(r.goal_tolerance_y == expect.goal_tolerance_y);
    CHECK(r.goal_tolerance_xd == expect.goal_tolerance_xd);
    CHECK(r.objective_y == expect.objective_y);
    CHECK(r.objective_xd == expect.objective_xd);
    for (int i = 0; i < 4; ++i) CHECK(r.margin_weights[i] == expect.margin_weights[i]);
  }
}

TEST_CASE("robot: SI values are nondimensionalised by L0, sqrt(g L0) and sqrt(L0 / g)", "[robot]") {
  const robot::Description d = robot::load(kSmallPath);
  const robot::Model m = robot::nondimensional(d);
  // Independent arithmetic: 0.5 m leg, 2 kg, g = 9.81, K = 1177.2 N/m.
  const double v = std::sqrt(9.81 * 0.5), t = std::sqrt(0.5 / 9.81);
  CHECK(m.params.stiffness == Approx(30.0).epsilon(1e-12));
  CHECK(m.params.damping_ratio == 0.2);
  CHECK(m.params.friction == 0.7);
  CHECK(m.params.stance_timeout == Approx(2.0 / t).epsilon(1e-12));
  CHECK(m.y.lo == Approx(0.84).epsilon(1e-12));
  CHECK(m.y.hi == Approx(1.2).epsilon(1e-12));
  CHECK(m.xd.hi == Approx(1.5 / v).epsilon(1e-12));
  CHECK(m.alpha.hi == 0.7);
  CHECK(m.dL.lo == Approx(-0.04).epsilon(1e-12));
  CHECK(m.dL.hi == Approx(0.14).epsilon(1e-12));
  CHECK(m.goal_tolerance_y == Approx(0.01).epsilon(1e-12));
  CHECK(m.goal_tolerance_xd == Approx(0.05 / v).epsilon(1e-12));
  CHECK(robot::height_si(d, m.y.hi) == Approx(0.6).epsilon(1e-12));
  CHECK(robot::speed_si(d, m.xd.lo) == Approx(-1.5).epsilon(1e-12));
  CHECK(robot::load(kPaperPath).hash != d.hash);
}

TEST_CASE("robot: the tools' SI scales are L0, sqrt(g L0), sqrt(L0 / g) and m g, or 1 without --si", "[robot]") {
  const robot::Description d = robot::load(kSmallPath);  // 0.5 m leg, 2 kg, g = 9.81
  const robot::SiScales si = robot::SiScales::of(d, true), model = robot::SiScales::of(d, false);
  CHECK(si.si);
  CHECK(si.length == 0.5);
  CHECK(si.speed == Approx(std::sqrt(9.81 * 0.5)).epsilon(1e-15));
  CHECK(si.time == Approx(std::sqrt(0.5 / 9.81)).epsilon(1e-15));
  CHECK(si.force == Approx(2 * 9.81).epsilon(1e-15));
  // A speed is a length per time: the scales agree with each other.
  CHECK(si.speed * si.time == Approx(si.length).epsilon(1e-15));
  CHECK(!model.si);
  CHECK(model.length == 1);
  CHECK(model.speed == 1);
  CHECK(model.time == 1);
  CHECK(model.force == 1);
}

TEST_CASE("robot: the hash ignores layout, key order and the comment, not values", "[robot]") {
  const std::string text = read(kPaperPath);
  const std::uint64_t h = robot::parse(text, "a").hash;
  json j = json::parse(text);
  CHECK(robot::parse(j.dump(), "compact").hash == h);
  j["comment"] = "another comment";
  CHECK(robot::parse(j.dump(4), "commented").hash == h);
  j["physical"]["friction_coefficient"] = 0.51;
  CHECK(robot::parse(j.dump(), "edited").hash != h);
}

TEST_CASE("robot: malformed descriptions are refused with the file, the field and why", "[robot]") {
  using Catch::Matchers::Contains;
  CHECK_THAT(error_after([](json& j) { j["physical"].erase("mass_kg"); }),
             Contains("edited.json: field 'physical.mass_kg': missing"));
  CHECK_THAT(error_after([](json& j) { j["physical"]["mass_kg"] = "heavy"; }),
             Contains("field 'physical.mass_kg': must be a number (got string)"));
  CHECK_THAT(error_after([](json& j) { j["physical"]["mass_kg"] = -1.0; }),
             Contains("field 'physical.mass_kg': must be > 0 (got -1)"));
  CHECK_THAT(error_after([](json& j) { j["physical"]["leg_stiffness_n_per_m"] = 0.0; }),
             Contains("field 'physical.leg_stiffness_n_per_m': must be > 0 (got 0)"));
  CHECK_THAT(error_after([](json& j) { j["physical"]["damping_ratio"] = 1.5; }),
             Contains("field 'physical.damping_ratio': must be in [0, 1)"));
  CHECK_THAT(error_after([](json& j) { j["state_box"]["apex_height_m"] = {1.2, 0.8}; }),
             Contains("field 'state_box.apex_height_m': is empty or inverted: [1.2, 0.80000000000000004]"));
  CHECK_THAT(error_after([](json& j) { j["state_box"]["forward_speed_m_per_s"] = {1.0, 1.0}; }),
             Contains("field 'state_box.forward_speed_m_per_s': is empty or inverted"));
  CHECK_THAT(error_after([](json& j) { j["state_box"]["forward_speed_m_per_s"] = {1.0}; }),
             Contains("field 'state_box.forward_speed_m_per_s': must be an interval [lo, hi] of two numbers"));
  CHECK_THAT(error_after([](json& j) { j["action_box"]["leg_angle_rad"] = {-0.7, 0.6}; }),
             Contains("field 'action_box.leg_angle_rad': must lie inside actuator_limits.leg_angle_rad"));
  CHECK_THAT(error_after([](json& j) { j["actuator_limits"]["leg_angle_rad"] = {-2.0, 0.6}; }),
             Contains("field 'actuator_limits.leg_angle_rad': must lie inside (-pi/2, pi/2)"));
  CHECK_THAT(error_after([](json& j) { j["state_box"]["apex_height_m"] = {0.5, 0.8}; }),
             Contains("field 'state_box.apex_height_m': its top (0.80000000000000004 m) is at or below the "
                      "lowest touchdown height"));
  CHECK_THAT(error_after([](json& j) { j["physcal"] = j["physical"]; }),
             Contains("field 'physcal': unknown field"));
  CHECK_THAT(error_after([](json& j) { j["margin_weights"]["leg_anlge"] = 1.0; }),
             Contains("field 'margin_weights.leg_anlge': unknown field"));
  CHECK_THAT(error_after([](json& j) { j["goal_tolerance"]["apex_height_m"] = 0.5; }),
             Contains("field 'goal_tolerance.apex_height_m': must be smaller than the state box's height range"));
  CHECK_THAT(error_after([](json& j) { j["name"] = "a b"; }), Contains("field 'name': must be 1-64 characters"));
  CHECK_THAT(error_after([](json& j) { j["version"] = 1.5; }), Contains("field 'version': must be a positive integer"));
  CHECK_THAT(error_after([](json& j) { j["physical"] = 3; }), Contains("field 'physical': must be a JSON object"));
  CHECK_THAT(error_after([](json& j) { j["stance_timeout_s"] = nullptr; }),
             Contains("field 'stance_timeout_s': must be a number (got null)"));
  // Bad JSON names the line.
  try {
    robot::parse("{\n  \"name\": \"x\",\n  oops\n}", "broken.json");
    FAIL("accepted");
  } catch (const robot::DescriptionError& e) {
    CHECK_THAT(std::string(e.what()), Contains("broken.json: not valid JSON"));
    CHECK_THAT(std::string(e.what()), Contains("line 3"));
  }
  // Found by fuzz_robot: a number that overflows a double was an uncaught nlohmann exception.
  try {
    robot::parse("{\"name\": 1e400}", "huge.json");
    FAIL("accepted");
  } catch (const robot::DescriptionError& e) {
    CHECK_THAT(std::string(e.what()), Contains("huge.json: not valid JSON: number overflow"));
  }
  // Each value in range, together not a number in model units: k = K L0 / (m g) overflows.
  CHECK_THAT(error_after([](json& j) {
               j["physical"]["mass_kg"] = 1e-300;
               j["physical"]["leg_stiffness_n_per_m"] = 1e300;
             }),
             Contains("field 'physical': the values do not scale to finite model units"));
  try {
    robot::load("/nonexistent/robot.json");
    FAIL("accepted");
  } catch (const robot::DescriptionError& e) {
    CHECK_THAT(std::string(e.what()), Contains("/nonexistent/robot.json: cannot be read"));
  }
  // Both committed descriptions are accepted.
  CHECK_NOTHROW(robot::load(kSmallPath));
}

namespace {
// Two model stand-ins (only their robot data matters to the checks below).
constexpr RobotData kRobotA = {"a", 1, {0.8, 1.2}, {-1, 1}, {-0.6, 0.6}, {-0.05, 0.15}, 0.01, 0.02, 6.25, 0.25,
                               {6.25, 0.25, 0.309, 2.5}};
constexpr RobotData kRobotB = {"b", 2, {0.8, 1.2}, {-1, 1}, {-0.6, 0.6}, {-0.05, 0.15}, 0.01, 0.02, 6.25, 0.25,
                               {6.25, 0.25, 0.309, 2.5}};
constexpr RobotData kTooTall = {"tall", 3, {0.8, 2.5}, {-1, 1}, {-0.6, 0.6}, {-0.05, 0.15}, 0.01, 0.02, 6.25, 0.25,
                                {6.25, 0.25, 0.309, 2.5}};
struct ModelA {
  static constexpr RobotData robot = kRobotA;
};
struct ModelB {
  static constexpr RobotData robot = kRobotB;
};
struct RuntimeRobotModel {  // robot data filled at run time, as the aggregation's networks
  static inline RobotData robot = kRobotA;
};
}  // namespace

TEST_CASE("robot: mismatched models and boxes the bus cannot carry are refused at compile time", "[robot]") {
  // FootstepPlanner static_asserts robots_may_match, PlannerNode robot_may_fit_protocol.
  static_assert(planner_detail::robots_may_match<ModelA, ModelA>());
  static_assert(!planner_detail::robots_may_match<ModelA, ModelB>());
  static_assert(planner_detail::robots_may_match<models::ReturnMapModel, models::FailureMarginModel>());
  // Run-time robot data cannot be judged by the compiler: setup() checks it.
  static_assert(!planner_detail::ConstantRobot<RuntimeRobotModel>::value);
  static_assert(planner_detail::robots_may_match<RuntimeRobotModel, ModelB>());
  static_assert(node_detail::robot_fits_protocol(models::FailureMarginModel::robot));
  static_assert(node_detail::robot_fits_protocol(kRobotA));
  static_assert(!node_detail::robot_fits_protocol(kTooTall));  // the Y signal ends at 2.0
  CHECK(same_robot(kRobotA, kRobotA));
  CHECK_FALSE(same_robot(kRobotA, kRobotB));
}
