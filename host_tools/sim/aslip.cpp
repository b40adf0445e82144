// Implements docs/model.md §1-4. See aslip.hpp for the contract.
#include "sim/aslip.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace fmp::sim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kLiftoffSpeedTolerance = 1e-12;

// Stance state relative to the fixed foot: r = body - foot, v = body velocity.
struct State {
  double rx, ry, vx, vy;
};

State axpy(const State& a, double s, const State& d) {
  return {a.rx + s * d.rx, a.ry + s * d.ry, a.vx + s * d.vx, a.vy + s * d.vy};
}

// The stance dynamics with the actuator's current law. Spec §3.2:
//   F = k (1 + u - l) - b (l' - u'),   r'' = F r / l - (0, 1).
struct Stance {
  double k, b, mu;
  double dL;
  ActuatorProfile profile;
  double ramp_time;
  bool extending = false;  // after maximum compression
  double t_switch = 0.0;   // time of maximum compression (stance-local)

  double u(double t) const {
    if (!extending) return 0.0;
    if (profile == ActuatorProfile::step) return dL;
    const double s = (t - t_switch) / ramp_time;
    return dL * std::clamp(s, 0.0, 1.0);
  }
  double u_rate(double t) const {
    if (!extending || profile == ActuatorProfile::step) return 0.0;
    return (t - t_switch) < ramp_time ? dL / ramp_time : 0.0;
  }
  double force(double t, const State& z, double* ldot_out = nullptr) const {
    const double l = std::sqrt(z.rx * z.rx + z.ry * z.ry);
    const double ldot = (z.rx * z.vx + z.ry * z.vy) / l;
    if (ldot_out) *ldot_out = ldot;
    return k * (1.0 + u(t) - l) - b * (ldot - u_rate(t));
  }
  State deriv(double t, const State& z) const {
    const double l = std::sqrt(z.rx * z.rx + z.ry * z.ry);
    const double inv_l = 1.0 / l;
    const double ldot = (z.rx * z.vx + z.ry * z.vy) * inv_l;
    const double F = k * (1.0 + u(t) - l) - b * (ldot - u_rate(t));
    const double s = F * inv_l;
    return {z.vx, z.vy, s * z.rx, s * z.ry - 1.0};
  }
};

// Events, each g(t, z) > 0 while nothing happens; the event fires when g falls to <= 0.
enum Event : int {
  kMaxCompression = 0,  // g = -(r . v): l' rises through 0 (compression only)
  kLiftoff,             // g = F (extension only)
  kGround,              // g = r_y (before slip: at r = 0 exactly, |r_x| > mu r_y is false)
  kSlipForward,         // g = mu r_y - r_x
  kSlipBackward,        // g = mu r_y + r_x
  kTimeout,             // g = t_end - t
  kRampEnd,             // g = t_ramp_end - t (ramp profile only; a breakpoint, not an outcome)
  kEventCount
};

struct EventSet {
  const Stance& s;
  double t_end;
  double t_ramp_end;

  bool active(int e) const {
    switch (e) {
      case kMaxCompression: return !s.extending;
      case kLiftoff: return s.extending;
      case kRampEnd: return s.extending && s.profile == ActuatorProfile::ramp;
      default: return true;
    }
  }
  double g(int e, double t, const State& z) const {
    switch (e) {
      case kMaxCompression: return -(z.rx * z.vx + z.ry * z.vy);
      case kLiftoff: return s.force(t, z);
      case kSlipForward: return s.mu * z.ry - z.rx;
      case kSlipBackward: return s.mu * z.ry + z.rx;
      case kGround: return z.ry;
      case kTimeout: return t_end - t;
      case kRampEnd: return t_ramp_end - t;
      default: return 1.0;
    }
  }
  // dg/dt along the flow (for the Newton polish of an event time).
  double g_rate(int e, double t, const State& z) const {
    const State d = s.deriv(t, z);
    switch (e) {
      case kMaxCompression: return -(z.vx * z.vx + z.vy * z.vy + z.rx * d.vx + z.ry * d.vy);
      case kLiftoff: {
        const double l = std::sqrt(z.rx * z.rx + z.ry * z.ry);
        const double ldot = (z.rx * z.vx + z.ry * z.vy) / l;
        const double lddot = (z.vx * z.vx + z.vy * z.vy + z.rx * d.vx + z.ry * d.vy) / l - ldot * ldot / l;
        return s.k * (s.u_rate(t) - ldot) - s.b * lddot;
      }
      case kSlipForward: return s.mu * z.vy - z.vx;
      case kSlipBackward: return s.mu * z.vy + z.vx;
      case kGround: return z.vy;
      default: return -1.0;
    }
  }
  bool is_time_event(int e) const { return e == kTimeout || e == kRampEnd; }
};

#include "sim/dop853_tableau.inc"

State scaled_sum(const State& z, double h, const double* coef, const State* K, int n) {
  State y = z;
  for (int j = 0; j < n; ++j) {
    const double a = h * coef[j];
    if (a != 0.0) y = axpy(y, a, K[j]);
  }
  return y;
}

// Dormand-Prince 8(5,3) (DOP853) with its 7th-order continuous extension. An 8th-order
// method takes ~6x fewer steps than a 5th-order one at the accuracy the spec asks for
// (event times to 1e-9), and each step's cost is dominated by the stage evaluations.
struct Dop853 {
  struct StepOut {
    State z1, k_new;  // solution at t + h and f(t + h, z1)
    double err;       // scaled error estimate; <= 1 accepts the step
    double t, h;
    State K[16];      // stages; 13..15 only after prepare_dense
    bool dense_ready;
    State F[7];       // dense-output coefficients
  };
  static void step(const Stance& f, double t, const State& z, const State& k1, double h,
                   double rtol, double atol, StepOut& o) {
    o.K[0] = k1;
    for (int s = 1; s < 12; ++s) o.K[s] = f.deriv(t + kC[s] * h, scaled_sum(z, h, kA[s], o.K, s));
    o.z1 = scaled_sum(z, h, kA[12], o.K, 12);
    o.K[12] = o.k_new = f.deriv(t + h, o.z1);
    State e5{0, 0, 0, 0}, e3{0, 0, 0, 0};
    for (int j = 0; j < 13; ++j) {
      e5 = axpy(e5, kE5[j], o.K[j]);
      e3 = axpy(e3, kE3[j], o.K[j]);
    }
    auto sq = [&](double a, double a0, double a1) {
      const double v = a / (atol + rtol * std::max(std::fabs(a0), std::fabs(a1)));
      return v * v;
    };
    const State& z1 = o.z1;
    const double n5 = sq(e5.rx, z.rx, z1.rx) + sq(e5.ry, z.ry, z1.ry) + sq(e5.vx, z.vx, z1.vx) +
                      sq(e5.vy, z.vy, z1.vy);
    const double n3 = sq(e3.rx, z.rx, z1.rx) + sq(e3.ry, z.ry, z1.ry) + sq(e3.vx, z.vx, z1.vx) +
                      sq(e3.vy, z.vy, z1.vy);
    const double denom = n5 + 0.01 * n3;
    o.err = denom > 0.0 ? std::fabs(h) * n5 / std::sqrt(denom * 4.0) : 0.0;
    o.t = t;
    o.h = h;
    o.dense_ready = false;
  }
  // Three extra stages and the interpolant; only steps with an event or trajectory samples
  // need them.
  static void prepare_dense(const Stance& f, const State& z, StepOut& o) {
    if (o.dense_ready) return;
    o.dense_ready = true;
    const double h = o.h;
    for (int s = 13; s < 16; ++s) o.K[s] = f.deriv(o.t + kC[s] * h, scaled_sum(z, h, kA[s], o.K, s));
    const State d = axpy(o.z1, -1.0, z);
    o.F[0] = d;
    o.F[1] = axpy(axpy(State{0, 0, 0, 0}, h, o.K[0]), -1.0, d);
    o.F[2] = axpy(axpy(axpy(State{0, 0, 0, 0}, 2.0, d), -h, o.K[12]), -h, o.K[0]);
    for (int i = 0; i < 4; ++i) o.F[3 + i] = scaled_sum(State{0, 0, 0, 0}, h, kD[i], o.K, 16);
  }
  static State interpolate(const Stance& f, const State& z0, StepOut& o, double x) {
    prepare_dense(f, z0, o);
    State y{0, 0, 0, 0};
    for (int i = 0; i < 7; ++i) {
      y = axpy(y, 1.0, o.F[6 - i]);
      const double m = (i % 2 == 0) ? x : 1.0 - x;
      y = {y.rx * m, y.ry * m, y.vx * m, y.vy * m};
    }
    return axpy(y, 1.0, z0);
  }
};

bool finite(double v) { return std::isfinite(v); }

// Step-size factor err^(-1/8) for the 8th-order method: three square roots, cheaper than pow.
double step_factor(double err) { return 1.0 / std::sqrt(std::sqrt(std::sqrt(err))); }

// Appends trajectory points; a no-op without a request.
struct Recorder {
  const TrajectoryRequest& req;
  double next_t;  // next uniform sample time (absolute)
  void add(double t, double x, double y, double xd, double yd, double fx, double fy, double F,
           Phase ph) {
    if (!req.out) return;
    const double l = std::hypot(x - fx, y - fy);
    req.out->push_back({t, x, y, xd, yd, fx, fy, l, F, ph});
  }
  bool wants(double t) const { return req.out && t >= next_t; }
};

}  // namespace

double Params::damping() const { return 2.0 * damping_ratio * std::sqrt(stiffness); }

const char* Params::validate() const {
  if (!(stiffness > 0) || !finite(stiffness)) return "stiffness must be a positive finite number";
  if (!(damping_ratio >= 0) || !finite(damping_ratio)) return "damping_ratio must be >= 0 and finite";
  if (!(friction >= 0) || !finite(friction)) return "friction must be >= 0 and finite";
  if (actuator == ActuatorProfile::ramp && (!(ramp_time > 0) || !finite(ramp_time)))
    return "ramp_time must be positive with the ramp actuator profile";
  if (!(stance_timeout > 0) || !finite(stance_timeout)) return "stance_timeout must be positive";
  if (!(rel_tol > 0) || !(abs_tol > 0) || !finite(rel_tol) || !finite(abs_tol))
    return "rel_tol and abs_tol must be positive";
  if (max_integrator_steps < 10) return "max_integrator_steps must be at least 10";
  return "";
}

const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::valid: return "valid";
    case StepStatus::no_touchdown: return "no_touchdown";
    case StepStatus::unloaded_at_touchdown: return "unloaded_at_touchdown";
    case StepStatus::slip: return "slip";
    case StepStatus::body_hits_ground: return "body_hits_ground";
    case StepStatus::stance_timeout: return "stance_timeout";
    case StepStatus::no_apex: return "no_apex";
    case StepStatus::bad_input: return "bad_input";
  }
  return "unknown";
}

bool parse_status(const char* name, StepStatus& out) {
  for (int i = 0; i < kStepStatusCount; ++i) {
    const auto s = static_cast<StepStatus>(i);
    if (std::strcmp(name, to_string(s)) == 0) {
      out = s;
      return true;
    }
  }
  return false;
}

const char* to_string(Phase p) {
  switch (p) {
    case Phase::flight_down: return "flight_down";
    case Phase::compression: return "compression";
    case Phase::extension: return "extension";
    case Phase::flight_up: return "flight_up";
  }
  return "unknown";
}

StepResult step(const Params& p, double y, double xd, double alpha, double dL,
                const TrajectoryRequest& traj) {
  StepResult res;
  res.dx = res.y1 = res.xd1 = kNaN;
  res.t_touchdown = res.t_stance = res.t_apex = res.t_max_compression = res.foot_x = kNaN;
  if (!finite(y) || !finite(xd) || !finite(alpha) || !finite(dL) || p.validate()[0] != '\0') {
    res.status = StepStatus::bad_input;
    return res;
  }
  Recorder rec{traj, traj.t0};
  const double x0 = traj.x0, t0 = traj.t0;
  const double sa = std::sin(alpha), ca = std::cos(alpha);

  // 1. Flight to touchdown (closed form).
  if (y <= ca) {
    res.status = StepStatus::no_touchdown;
    rec.add(t0, x0, y, xd, 0.0, x0 + sa, y - ca, 0.0, Phase::flight_down);
    return res;
  }
  const double t_td = std::sqrt(2.0 * (y - ca));
  res.t_touchdown = t_td;
  const double x_td = x0 + xd * t_td;
  const double foot = x_td + sa;
  res.foot_x = foot - x0;
  if (rec.req.out) {
    for (double t = 0.0; t < t_td; t += rec.req.sample_dt) {
      const double yy = y - 0.5 * t * t;
      rec.add(t0 + t, x0 + xd * t, yy, xd, -t, x0 + xd * t + sa, yy - ca, 0.0, Phase::flight_down);
    }
    rec.next_t = t0 + t_td;
  }
  State z{-sa, ca, xd, -t_td};

  Stance f{p.stiffness, p.damping(), p.friction, dL, p.actuator, p.ramp_time};
  EventSet ev{f, p.stance_timeout, std::numeric_limits<double>::infinity()};
  auto record_stance = [&](double ts, const State& s) {
    rec.add(t0 + t_td + ts, foot + s.rx, s.ry, s.vx, s.vy, foot, 0.0, f.force(ts, s),
            f.extending ? Phase::extension : Phase::compression);
  };

  // Touchdown checks, in the spec's order.
  if (z.rx * z.vx + z.ry * z.vy >= 0.0) {
    res.status = StepStatus::unloaded_at_touchdown;
    record_stance(0.0, z);
    return res;
  }
  record_stance(0.0, z);
  for (int e : {kSlipForward, kSlipBackward}) {
    if (ev.g(e, 0.0, z) < 0.0) {
      res.status = StepStatus::slip;
      res.t_stance = 0.0;
      return res;
    }
  }
  if (z.ry <= 0.0) {
    res.status = StepStatus::body_hits_ground;
    res.t_stance = 0.0;
    return res;
  }

  // 2-3. Stance: integrate, stopping exactly at each event.
  double t = 0.0;
  State k1 = f.deriv(t, z);
  double h = 0.05;
  Dop853::StepOut o;
  int steps = 0, attempts = 0;
  StepStatus outcome = StepStatus::valid;
  bool lifted = false;
  rec.next_t = t0 + t_td + rec.req.sample_dt;
  while (!lifted) {
    if (++attempts > p.max_integrator_steps) {
      outcome = StepStatus::stance_timeout;  // cannot progress: report as a stance that never ends
      break;
    }
    const double t_limit = std::min(ev.t_end, ev.t_ramp_end);
    if (t + h > t_limit) h = t_limit - t;
    Dop853::step(f, t, z, k1, h, p.rel_tol, p.abs_tol, o);
    if (!(o.err <= 1.0)) {  // reject (also catches NaN)
      const double fac = std::isfinite(o.err) ? std::max(0.2, 0.9 * step_factor(o.err)) : 0.2;
      h *= fac;
      continue;
    }
    ++steps;
    // Earliest event in (t, t + h].
    int first = -1;
    double th_first = 2.0;
    for (int e = 0; e < kEventCount; ++e) {
      if (!ev.active(e)) continue;
      if (ev.g(e, t + h, o.z1) > 0.0) continue;
      double th;
      if (ev.is_time_event(e)) {
        th = 1.0;
      } else {
        // Illinois false position on the dense output.
        double a = 0.0, b = 1.0, ga = ev.g(e, t, z), gb = ev.g(e, t + h, o.z1);
        int side = 0;
        for (int it = 0; it < 60 && (b - a) > 1e-15; ++it) {
          const double c = (a * gb - b * ga) / (gb - ga);
          const double gc = ev.g(e, t + c * h, Dop853::interpolate(f, z, o, c));
          if (gc > 0.0) {
            a = c, ga = gc;
            if (side == -1) gb *= 0.5;
            side = -1;
          } else {
            b = c, gb = gc;
            if (side == 1) ga *= 0.5;
            side = 1;
          }
        }
        th = b;
      }
      if (th < th_first) th_first = th, first = e;
    }
    if (first < 0) {
      if (rec.wants(t0 + t_td + t + h)) {
        while (rec.next_t < t0 + t_td + t + h) {
          const double c = (rec.next_t - (t0 + t_td + t)) / h;
          record_stance(rec.next_t - t0 - t_td, Dop853::interpolate(f, z, o, c));
          rec.next_t += rec.req.sample_dt;
        }
      }
      t += h;
      z = o.z1;
      k1 = o.k_new;
      h *= std::min(10.0, 0.9 * step_factor(std::max(o.err, 1e-16)));
      continue;
    }
    // Polish the event time: an exact step to it, then Newton on g along the flow.
    double h_ev = th_first * h;
    State z_ev = o.z1;
    Dop853::StepOut oe;
    for (int it = 0; it < 3; ++it) {
      if (h_ev != h || it > 0) {
        Dop853::step(f, t, z, k1, h_ev, p.rel_tol, p.abs_tol, oe);
        z_ev = oe.z1;
      }
      if (ev.is_time_event(first)) break;
      const double g = ev.g(first, t + h_ev, z_ev);
      const double gd = ev.g_rate(first, t + h_ev, z_ev);
      if (!(std::fabs(gd) > 1e-300)) break;
      const double dt = -g / gd;
      if (std::fabs(dt) < 1e-15 || std::fabs(dt) > 0.5 * h) break;
      h_ev = std::max(0.0, h_ev + dt);
    }
    if (rec.req.out) {
      while (rec.next_t < t0 + t_td + t + h_ev) {
        const double c = (rec.next_t - (t0 + t_td + t)) / h;
        record_stance(rec.next_t - t0 - t_td, Dop853::interpolate(f, z, o, c));
        rec.next_t += rec.req.sample_dt;
      }
    }
    t += h_ev;
    z = z_ev;
    record_stance(t, z);
    switch (first) {
      case kMaxCompression:
        res.t_max_compression = t;
        f.extending = true;
        f.t_switch = t;
        if (p.actuator == ActuatorProfile::ramp) ev.t_ramp_end = t + p.ramp_time;
        if (f.force(t, z) <= 0.0) {
          lifted = true;  // retraction: the ground cannot pull
        } else {
          k1 = f.deriv(t, z);
        }
        break;
      case kLiftoff: lifted = true; break;
      case kSlipForward:
      case kSlipBackward: outcome = StepStatus::slip; break;
      case kGround: outcome = StepStatus::body_hits_ground; break;
      case kTimeout: outcome = StepStatus::stance_timeout; break;
      case kRampEnd:
        ev.t_ramp_end = std::numeric_limits<double>::infinity();
        k1 = f.deriv(t, z);
        break;
      default: break;
    }
    if (outcome != StepStatus::valid) break;
  }
  res.integrator_steps = steps;
  res.t_stance = t;
  if (outcome != StepStatus::valid) {
    res.status = outcome;
    return res;
  }

  // 4. Flight from liftoff to apex (closed form).
  const double x_lo = foot + z.rx, y_lo = z.ry;
  // A liftoff speed within the event accuracy of zero (e.g. a retraction at maximum
  // compression of a vertical hop, where it is exactly 0) has no apex.
  if (z.vy <= kLiftoffSpeedTolerance) {
    res.status = StepStatus::no_apex;
    return res;
  }
  const double t_up = z.vy;
  res.t_apex = t_up;
  res.status = StepStatus::valid;
  res.dx = x_lo + z.vx * t_up - x0;
  res.y1 = y_lo + 0.5 * z.vy * z.vy;
  res.xd1 = z.vx;
  if (rec.req.out) {
    for (double tt = rec.req.sample_dt; tt < t_up; tt += rec.req.sample_dt) {
      const double bx = x_lo + z.vx * tt, by = y_lo + z.vy * tt - 0.5 * tt * tt;
      rec.add(t0 + t_td + t + tt, bx, by, z.vx, z.vy - tt, bx, by - 1.0, 0.0,
              Phase::flight_up);  // leg drawn vertical in flight
    }
    rec.add(t0 + t_td + t + t_up, x0 + res.dx, res.y1, z.vx, 0.0, x0 + res.dx, res.y1 - 1.0, 0.0,
            Phase::flight_up);
  }
  return res;
}

}  // namespace fmp::sim
