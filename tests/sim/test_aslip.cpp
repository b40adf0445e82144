// The simulator against every reference value and property of spec §5.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <random>
#include <thread>

#include "sim/aslip.hpp"
#include "../support/spec_box.hpp"

using namespace fmp::sim;

namespace {
// A tiny deterministic uniform generator (std::uniform_real_distribution is not portable).
struct Uniform {
  std::mt19937_64 rng;
  explicit Uniform(std::uint64_t seed) : rng(seed) {}
  double operator()(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  }
};
struct Pair {
  double y, xd, alpha, dL;
};
// The spec's box, the one its reference shares are drawn from.
using Box = fmp::test::SpecBox;
Pair random_pair(Uniform& u) {
  return {u(Box::y_min, Box::y_max), u(Box::xd_min, Box::xd_max), u(Box::alpha_min, Box::alpha_max),
          u(Box::dL_min, Box::dL_max)};
}
StepResult run(const Pair& s, const Params& p = {}) { return step(p, s.y, s.xd, s.alpha, s.dL); }

// Newton on (alpha, dL) so that the next apex equals the current one.
std::array<double, 2> fixed_point(double y, double xd, double alpha, double dL) {
  Params p;
  for (int it = 0; it < 30; ++it) {
    auto r = step(p, y, xd, alpha, dL);
    REQUIRE(r.status == StepStatus::valid);
    const double f0 = r.y1 - y, f1 = r.xd1 - xd;
    if (std::hypot(f0, f1) < 1e-12) break;
    const double h = 1e-6;
    auto ra = step(p, y, xd, alpha + h, dL), rl = step(p, y, xd, alpha, dL + h);
    const double j00 = (ra.y1 - r.y1) / h, j10 = (ra.xd1 - r.xd1) / h;
    const double j01 = (rl.y1 - r.y1) / h, j11 = (rl.xd1 - r.xd1) / h;
    const double det = j00 * j11 - j01 * j10;
    alpha -= (j11 * f0 - j01 * f1) / det;
    dL -= (-j10 * f0 + j00 * f1) / det;
  }
  return {alpha, dL};
}
}  // namespace

TEST_CASE("reference single steps of spec §5", "[sim]") {
  struct Ref {
    Pair in;
    StepStatus status;
    double dx, y1, xd1;
  };
  const Ref refs[] = {
      {{1.1, 0.5, 0.15, 0.05}, StepStatus::valid, 0.889034, 1.091178, 0.573366},
      {{1.0, 0.5, 0.2, 0.05}, StepStatus::valid, 0.668293, 1.045537, 0.519432},
      {{1.1, 0.0, 0.0, 0.05}, StepStatus::valid, 0.0, 1.143885, 0.0},
  };
  for (const auto& r : refs) {
    const auto out = run(r.in);
    CAPTURE(r.in.y, r.in.xd, r.in.alpha, r.in.dL);
    REQUIRE(out.status == r.status);
    CHECK(out.dx == Approx(r.dx).margin(5e-7));
    CHECK(out.y1 == Approx(r.y1).margin(5e-7));
    CHECK(out.xd1 == Approx(r.xd1).margin(5e-7));
  }
  CHECK(run({1.2, 1.0, -0.3, 0.0}).status == StepStatus::slip);
  for (double dL : {-0.05, 0.0, 0.15}) CHECK(run({0.95, 0.0, 0.0, dL}).status == StepStatus::no_touchdown);
}

TEST_CASE("fixed points of spec §5", "[sim]") {
  SECTION("running at (1.05, 0.5)") {
    const auto a = fixed_point(1.05, 0.5, 0.19, 0.03);
    CHECK(a[0] == Approx(0.1890).margin(5e-4));
    CHECK(a[1] == Approx(0.0335).margin(5e-4));
    const auto r = step(Params{}, 1.05, 0.5, a[0], a[1]);
    CHECK(r.dx == Approx(0.7441).margin(5e-4));
    CHECK(r.t_stance == Approx(0.836).margin(5e-4));
  }
  SECTION("hopping in place at (1.10, 0)") {
    const auto a = fixed_point(1.10, 0.0, 0.01, 0.03);
    CHECK(std::fabs(a[0]) < 1e-9);
    CHECK(a[1] == Approx(0.0341).margin(5e-4));
  }
}

TEST_CASE("lossless leg conserves energy (b = 0, dL = 0)", "[sim]") {
  Params p;
  p.damping_ratio = 0.0;
  Uniform u(11);
  int checked = 0;
  for (int i = 0; i < 400; ++i) {
    Pair s = random_pair(u);
    s.dL = 0.0;
    const auto r = run(s, p);
    if (r.status != StepStatus::valid) continue;
    ++checked;
    CHECK(std::fabs((r.y1 + 0.5 * r.xd1 * r.xd1) - (s.y + 0.5 * s.xd * s.xd)) <= 1e-9);
  }
  CHECK(checked > 40);
}

TEST_CASE("mirror symmetry: (y, -xd, -alpha, dL) mirrors the step", "[sim]") {
  Uniform u(12);
  for (int i = 0; i < 500; ++i) {
    const Pair s = random_pair(u);
    const auto a = run(s), b = run({s.y, -s.xd, -s.alpha, s.dL});
    REQUIRE(a.status == b.status);
    if (a.status != StepStatus::valid) continue;
    CHECK(b.dx == Approx(-a.dx).margin(1e-12));
    CHECK(b.y1 == Approx(a.y1).margin(1e-12));
    CHECK(b.xd1 == Approx(-a.xd1).margin(1e-12));
  }
}

TEST_CASE("accuracy: tenfold tighter tolerance moves apex < 1e-8, events within 1e-9", "[sim]") {
  Params p, tight, reference;
  tight.rel_tol = p.rel_tol / 10, tight.abs_tol = p.abs_tol / 10;
  reference.rel_tol = 1e-13, reference.abs_tol = 1e-14;
  Uniform u(13);
  int checked = 0;
  for (int i = 0; i < 600; ++i) {
    const Pair s = random_pair(u);
    const auto a = run(s, p);
    if (a.status != StepStatus::valid) continue;
    ++checked;
    const auto b = run(s, tight), r = run(s, reference);
    REQUIRE(b.status == StepStatus::valid);
    CHECK(std::fabs(a.dx - b.dx) < 1e-8);
    CHECK(std::fabs(a.y1 - b.y1) < 1e-8);
    CHECK(std::fabs(a.xd1 - b.xd1) < 1e-8);
    CHECK(std::fabs(a.t_stance - r.t_stance) < 1e-9);
    CHECK(std::fabs(a.t_max_compression - r.t_max_compression) < 1e-9);
    CHECK(std::fabs(a.t_apex - r.t_apex) < 1e-9);
  }
  CHECK(checked > 60);
}

TEST_CASE("each failure status is reached by a constructed case", "[sim]") {
  Params p;
  CHECK(run({0.95, 0.0, 0.0, 0.0}).status == StepStatus::no_touchdown);
  // Moving backwards fast onto a forward leg: the leg lengthens at touchdown.
  CHECK(run({0.91, -0.5, 0.45, 0.0}).status == StepStatus::unloaded_at_touchdown);
  // Outside the friction cone at touchdown (|alpha| > atan 0.5), and later in stance.
  const auto slip0 = run({1.2, 0.0, 0.5, 0.0});
  CHECK(slip0.status == StepStatus::slip);
  CHECK(slip0.t_stance == 0.0);
  const auto slip1 = run({1.2, 1.0, -0.3, 0.0});
  CHECK(slip1.status == StepStatus::slip);
  CHECK(slip1.t_stance > 0.0);
  {  // A soft, frictionless-to-slip vertical drop from high up compresses the leg to nothing.
    Params soft;
    soft.stiffness = 1.0;
    soft.damping_ratio = 0.0;
    CHECK(run({10.0, 0.0, 0.0, 0.0}, soft).status == StepStatus::body_hits_ground);
  }
  {  // Heavily overdamped: the leg creeps towards its loaded length and never rebounds.
    Params sticky;
    sticky.damping_ratio = 50.0;
    const auto r = run({1.1, 0.0, 0.0, 0.0}, sticky);
    CHECK(r.status == StepStatus::stance_timeout);
    CHECK(r.t_stance == Approx(10.0).margin(1e-12));
  }
  // A hard retraction at maximum compression of a vertical hop: liftoff at zero speed.
  CHECK(run({1.1, 0.0, 0.0, -0.3}).status == StepStatus::no_apex);
  CHECK(run({std::nan(""), 0.0, 0.0, 0.0}).status == StepStatus::bad_input);
  Params bad;
  bad.stiffness = -1;
  CHECK(std::string(bad.validate()).find("stiffness") != std::string::npos);
  CHECK(run({1.1, 0.0, 0.0, 0.0}, bad).status == StepStatus::bad_input);
}

TEST_CASE("inputs outside the box are simulated", "[sim]") {
  CHECK(run({1.3, 0.0, 0.0, 0.05}).status == StepStatus::valid);
}

TEST_CASE("a uniform box sample has the spec's failure shares", "[sim]") {
  Uniform u(14);
  const int n = 20000;
  std::array<int, kStepStatusCount> count{};
  for (int i = 0; i < n; ++i) ++count[static_cast<int>(run(random_pair(u)).status)];
  auto share = [&](StepStatus s) { return count[static_cast<int>(s)] / double(n); };
  // 5 binomial standard deviations around the spec's approximate shares.
  CHECK(share(StepStatus::valid) == Approx(0.177).margin(0.014));
  CHECK(share(StepStatus::slip) == Approx(0.44).margin(0.018));
  CHECK(share(StepStatus::no_touchdown) == Approx(0.35).margin(0.018));
  CHECK(share(StepStatus::unloaded_at_touchdown) == Approx(0.03).margin(0.007));
  CHECK(share(StepStatus::no_apex) == Approx(0.004).margin(0.003));
  CHECK(count[static_cast<int>(StepStatus::bad_input)] == 0);
}

TEST_CASE("no valid action exists below y = cos(atan(mu))", "[sim]") {
  Uniform u(15);
  const double y_limit = std::cos(std::atan(0.5));
  for (int i = 0; i < 3000; ++i) {
    Pair s = random_pair(u);
    s.y = u(Box::y_min, y_limit - 1e-9);
    CHECK(run(s).status != StepStatus::valid);
  }
}

TEST_CASE("dense trajectory is consistent with the step", "[sim]") {
  std::vector<TrajectoryPoint> pts;
  TrajectoryRequest req;
  req.out = &pts;
  req.sample_dt = 0.005;
  req.x0 = 2.0;
  req.t0 = 1.0;
  const auto r = step(Params{}, 1.1, 0.5, 0.15, 0.05, req);
  REQUIRE(r.status == StepStatus::valid);
  REQUIRE(pts.size() > 100);
  int phase = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    CHECK(pts[i].t >= pts[i - 1].t);
    CHECK(static_cast<int>(pts[i].phase) >= phase);
    phase = static_cast<int>(pts[i].phase);
    if (pts[i].phase == Phase::compression || pts[i].phase == Phase::extension) {
      CHECK(pts[i].foot_x == Approx(2.0 + r.foot_x).margin(1e-12));
      CHECK(pts[i].leg_force >= -1e-9);
    }
  }
  CHECK(phase == static_cast<int>(Phase::flight_up));
  const auto& last = pts.back();
  CHECK(last.t == Approx(1.0 + r.t_touchdown + r.t_stance + r.t_apex).margin(1e-12));
  CHECK(last.x == Approx(2.0 + r.dx).margin(1e-12));
  CHECK(last.y == Approx(r.y1).margin(1e-12));
  // The trajectory request does not change the answer.
  const auto plain = step(Params{}, 1.1, 0.5, 0.15, 0.05);
  CHECK(plain.dx == Approx(r.dx).margin(1e-13));
  CHECK(plain.y1 == r.y1);
}

TEST_CASE("the simulator is deterministic across threads", "[sim]") {
  Uniform u(16);
  std::vector<Pair> pairs(2000);
  for (auto& s : pairs) s = random_pair(u);
  std::vector<StepResult> a(pairs.size()), b(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) a[i] = run(pairs[i]);
  std::thread t1([&] { for (std::size_t i = 0; i < pairs.size(); i += 2) b[i] = run(pairs[i]); });
  std::thread t2([&] { for (std::size_t i = 1; i < pairs.size(); i += 2) b[i] = run(pairs[i]); });
  t1.join();
  t2.join();
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    REQUIRE(a[i].status == b[i].status);
    if (a[i].status == StepStatus::valid) REQUIRE((a[i].dx == b[i].dx && a[i].y1 == b[i].y1));
  }
}

TEST_CASE("the ramp actuator profile is available and reduces to the step for dL = 0", "[sim]") {
  Params ramp;
  ramp.actuator = ActuatorProfile::ramp;
  ramp.ramp_time = 0.2;
  const auto a = step(ramp, 1.1, 0.5, 0.15, 0.0), b = step(Params{}, 1.1, 0.5, 0.15, 0.0);
  REQUIRE(a.status == StepStatus::valid);
  CHECK(a.y1 == Approx(b.y1).margin(1e-12));
  const auto c = step(ramp, 1.1, 0.5, 0.15, 0.05), d = step(Params{}, 1.1, 0.5, 0.15, 0.05);
  REQUIRE(c.status == StepStatus::valid);
  // A slower extension injects its energy later: a different, lower apex than the step.
  CHECK(c.y1 < d.y1);
  ramp.ramp_time = 0.0;
  CHECK(step(ramp, 1.1, 0.5, 0.15, 0.05).status == StepStatus::bad_input);
}
