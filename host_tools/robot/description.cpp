#include "robot/description.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace fmp::robot {
namespace {

using nlohmann::json;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// Reads fields of one JSON object and refuses what it did not read.
class Reader {
 public:
  Reader(const std::string& source, const json& obj, std::string path)
      : source_(source), obj_(obj), path_(std::move(path)) {
    if (!obj_.is_object()) fail(path_.empty() ? "the description" : "", "must be a JSON object");
  }
  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    const std::string f = field.empty() ? path_ : qualified(field);
    throw DescriptionError(source_ + ": " + (f.empty() ? why : "field '" + f + "': " + why));
  }
  std::string qualified(const std::string& field) const { return path_.empty() ? field : path_ + "." + field; }

  const json& get(const std::string& field) {
    seen_.insert(field);
    auto it = obj_.find(field);
    if (it == obj_.end()) fail(field, "missing");
    return *it;
  }
  Reader object(const std::string& field) { return Reader(source_, get(field), qualified(field)); }
  double number(const std::string& field) {
    const json& v = get(field);
    if (!v.is_number()) fail(field, std::string("must be a number (got ") + v.type_name() + ")");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(field, "must be finite");
    return d;
  }
  double positive(const std::string& field) {
    const double d = number(field);
    if (!(d > 0)) fail(field, "must be > 0 (got " + num(d) + ")");
    return d;
  }
  Interval interval(const std::string& field) {
    const json& v = get(field);
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
      fail(field, "must be an interval [lo, hi] of two numbers");
    Interval r{v[0].get<double>(), v[1].get<double>()};
    if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) fail(field, "must be finite");
    if (!(r.lo < r.hi)) fail(field, "is empty or inverted: [" + num(r.lo) + ", " + num(r.hi) + "]");
    return r;
  }
  std::string string(const std::string& field) {
    const json& v = get(field);
    if (!v.is_string()) fail(field, std::string("must be a string (got ") + v.type_name() + ")");
    return v.get<std::string>();
  }
  bool has(const std::string& field) const { return obj_.contains(field); }
  void optional(const std::string& field) { seen_.insert(field); }
  // Every field of the object was read: an unknown one is most likely a misspelt one.
  void done() const {
    for (auto it = obj_.begin(); it != obj_.end(); ++it)
      if (!seen_.count(it.key())) fail(it.key(), "unknown field");
  }

 private:
  const std::string& source_;
  const json& obj_;
  std::string path_;
  std::set<std::string> seen_;
};

std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

bool valid_name(const std::string& n) {
  if (n.empty() || n.size() > 64) return false;
  for (char c : n)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_'))
      return false;
  return true;
}

}  // namespace

double Description::speed_scale() const { return std::sqrt(gravity * leg_rest_length); }
double Description::time_scale() const { return std::sqrt(leg_rest_length / gravity); }

SiScales SiScales::of(const Description& d, bool si) {
  SiScales u;
  if (!si) return u;
  u.si = true;
  u.length = d.length_scale();
  u.speed = d.speed_scale();
  u.time = d.time_scale();
  u.force = d.mass * d.gravity;
  return u;
}

Description parse(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    // nlohmann's message names the line and column of the first bad byte (a parse_error), or
    // the number that does not fit a double (an out_of_range).
    std::string what = e.what();
    const auto p = what.find("] ");
    throw DescriptionError(source + ": not valid JSON: " + (p == std::string::npos ? what : what.substr(p + 2)));
  }
  Description d;
  d.source = source;
  Reader top(source, j, "");
  d.name = top.string("name");
  if (!valid_name(d.name)) top.fail("name", "must be 1-64 characters of A-Z, a-z, 0-9, '-', '_'");
  {
    const json& v = top.get("version");
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 1000000)
      top.fail("version", "must be a positive integer");
    d.version = v.get<int>();
  }
  if (top.has("comment")) d.comment = top.string("comment");
  top.optional("comment");

  Reader phys = top.object("physical");
  d.mass = phys.positive("mass_kg");
  d.leg_rest_length = phys.positive("leg_rest_length_m");
  d.gravity = phys.positive("gravity_m_per_s2");
  d.leg_stiffness = phys.positive("leg_stiffness_n_per_m");
  d.damping_ratio = phys.number("damping_ratio");
  if (!(d.damping_ratio >= 0 && d.damping_ratio < 1))
    phys.fail("damping_ratio", "must be in [0, 1) (an underdamped leg; got " + num(d.damping_ratio) + ")");
  d.friction = phys.positive("friction_coefficient");
  phys.done();

  Reader act = top.object("actuator_limits");
  d.leg_angle_limits = act.interval("leg_angle_rad");
  if (!(d.leg_angle_limits.lo > -M_PI / 2 && d.leg_angle_limits.hi < M_PI / 2))
    act.fail("leg_angle_rad", "must lie inside (-pi/2, pi/2): the leg points down at touchdown");
  d.leg_extension_limits = act.interval("leg_extension_m");
  if (!(d.leg_extension_limits.lo > -d.leg_rest_length))
    act.fail("leg_extension_m", "its lower end must be > -leg_rest_length_m (the leg keeps a positive length)");
  act.done();

  Reader state = top.object("state_box");
  d.apex_height = state.interval("apex_height_m");
  if (!(d.apex_height.lo > 0)) state.fail("apex_height_m", "must be above the ground (lower end > 0)");
  d.forward_speed = state.interval("forward_speed_m_per_s");
  state.done();

  Reader action = top.object("action_box");
  d.leg_angle = action.interval("leg_angle_rad");
  if (d.leg_angle.lo < d.leg_angle_limits.lo || d.leg_angle.hi > d.leg_angle_limits.hi)
    action.fail("leg_angle_rad", "must lie inside actuator_limits.leg_angle_rad");
  d.leg_extension = action.interval("leg_extension_m");
  if (d.leg_extension.lo < d.leg_extension_limits.lo || d.leg_extension.hi > d.leg_extension_limits.hi)
    action.fail("leg_extension_m", "must lie inside actuator_limits.leg_extension_m");
  action.done();

  d.stance_timeout = top.positive("stance_timeout_s");

  Reader tol = top.object("goal_tolerance");
  d.goal_tolerance_height = tol.positive("apex_height_m");
  if (d.goal_tolerance_height >= d.apex_height.hi - d.apex_height.lo)
    tol.fail("apex_height_m", "must be smaller than the state box's height range");
  d.goal_tolerance_speed = tol.positive("forward_speed_m_per_s");
  if (d.goal_tolerance_speed >= d.forward_speed.hi - d.forward_speed.lo)
    tol.fail("forward_speed_m_per_s", "must be smaller than the state box's speed range");
  tol.done();

  Reader obj = top.object("objective_weights");
  d.objective_height = obj.positive("apex_height");
  d.objective_speed = obj.positive("forward_speed");
  obj.done();

  Reader mw = top.object("margin_weights");
  d.margin_weights = {mw.positive("apex_height"), mw.positive("forward_speed"), mw.positive("leg_angle"),
                      mw.positive("leg_extension")};
  mw.done();
  top.done();

  // A step touches down when the foot, held at angle alpha with the rest length, reaches the
  // ground: only apexes above L0 cos(alpha) can. The widest angle of the box gives the lowest
  // touchdown height.
  const double widest = std::max(std::fabs(d.leg_angle.lo), std::fabs(d.leg_angle.hi));
  const double lowest_touchdown = d.leg_rest_length * std::cos(widest);
  if (!(d.apex_height.hi > lowest_touchdown))
    throw DescriptionError(source + ": field 'state_box.apex_height_m': its top (" + num(d.apex_height.hi) +
                           " m) is at or below the lowest touchdown height L0 cos(alpha) = " +
                           num(lowest_touchdown) + " m: no step from the box can touch down");

  // Values each within range can still combine into model units that are not numbers (a
  // stiffness of 1e300 N/m over a 1e-300 kg mass): refuse them here, not in the simulator.
  {
    const Model m = nondimensional(d);
    const double scaled[] = {m.params.stiffness, m.params.stance_timeout, m.y.lo, m.y.hi, m.xd.lo, m.xd.hi,
                             m.dL.lo, m.dL.hi, m.goal_tolerance_y, m.goal_tolerance_xd};
    for (double v : scaled)
      if (!std::isfinite(v))
        throw DescriptionError(source + ": field 'physical': the values do not scale to finite model units "
                                        "(k = K L0 / (m g), lengths / L0, speeds / sqrt(g L0), times / sqrt(L0 / g))");
    if (!(m.params.stiffness > 0) || !(m.params.stance_timeout > 0) || !(m.y.lo < m.y.hi) || !(m.xd.lo < m.xd.hi) ||
        !(m.dL.lo < m.dL.hi) || !(m.goal_tolerance_y > 0) || !(m.goal_tolerance_xd > 0))
      throw DescriptionError(source + ": field 'physical': the values underflow in model units (a box or a "
                                      "stiffness that scales to zero width)");
  }

  // The canonical text: sorted keys, no whitespace, the comment left out.
  json canonical = j;
  canonical.erase("comment");
  d.hash = fnv1a64(canonical.dump());
  return d;
}

Description load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DescriptionError(path + ": cannot be read");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw DescriptionError(path + ": read error");
  return parse(ss.str(), path);
}

const Description& builtin() {
  static const Description d = parse(builtin_text(), std::string("built-in ") + builtin_file());
  return d;
}

Model nondimensional(const Description& d) {
  const double L = d.length_scale(), V = d.speed_scale(), T = d.time_scale();
  Model m;
  m.name = d.name;
  m.hash = d.hash;
  m.params.stiffness = d.leg_stiffness * L / (d.mass * d.gravity);
  m.params.damping_ratio = d.damping_ratio;
  m.params.friction = d.friction;
  m.params.stance_timeout = d.stance_timeout / T;
  m.y = {d.apex_height.lo / L, d.apex_height.hi / L};
  m.xd = {d.forward_speed.lo / V, d.forward_speed.hi / V};
  m.alpha = {d.leg_angle.lo, d.leg_angle.hi};
  m.dL = {d.leg_extension.lo / L, d.leg_extension.hi / L};
  m.goal_tolerance_y = d.goal_tolerance_height / L;
  m.goal_tolerance_xd = d.goal_tolerance_speed / V;
  m.objective_y = d.objective_height;
  m.objective_xd = d.objective_speed;
  m.margin_weights = d.margin_weights;
  return m;
}

const Model& builtin_model() {
  static const Model m = nondimensional(builtin());
  return m;
}

double height_si(const Description& d, double y) { return y * d.length_scale(); }
double speed_si(const Description& d, double xd) { return xd * d.speed_scale(); }

RobotData robot_data(const Description& d) {
  const Model m = nondimensional(d);
  RobotData r{};
  r.name = d.name.c_str();
  r.hash = d.hash;
  r.y = m.y;
  r.xd = m.xd;
  r.alpha = m.alpha;
  r.dL = m.dL;
  r.goal_tolerance_y = m.goal_tolerance_y;
  r.goal_tolerance_xd = m.goal_tolerance_xd;
  r.objective_y = m.objective_y;
  r.objective_xd = m.objective_xd;
  for (int i = 0; i < 4; ++i) r.margin_weights[i] = m.margin_weights[static_cast<std::size_t>(i)];
  return r;
}

std::string hash_hex(std::uint64_t hash) {
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(hash));
  return b;
}

std::string identify(const Description& d) { return d.name + " (fnv1a64:" + hash_hex(d.hash) + ")"; }

}  // namespace fmp::robot
