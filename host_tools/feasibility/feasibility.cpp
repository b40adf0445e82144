#include "feasibility/feasibility.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "fmp/models/failure_margin.hpp"
#include "planning/planning.hpp"

namespace fmp::feasibility {

namespace {

std::uint64_t splitmix(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double unit(std::uint64_t& state) { return double(splitmix(state) >> 11) * 0x1.0p-53; }

// The random seeds of a task derive from its values and horizon only.
std::uint64_t task_key(double y0, double xd0, double yg, double xdg, int horizon) {
  std::uint64_t key = 0x6A09E667F3BCC909ull ^ std::uint64_t(horizon);
  for (double v : {y0, xd0, yg, xdg}) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    key ^= bits;
    key = splitmix(key);
  }
  return key;
}

// Actions as v in [0, 1]: from v to the robot's action box and back (clamped: rounding must not
// step outside it).
struct ActionScale {
  Range alpha, dL;
  explicit ActionScale(const robot::Model& r) : alpha(r.alpha), dL(r.dL) {}
  double to_alpha(double v) const { return std::clamp(alpha.lo + (alpha.hi - alpha.lo) * v, alpha.lo, alpha.hi); }
  double to_dl(double v) const { return std::clamp(dL.lo + (dL.hi - dL.lo) * v, dL.lo, dL.hi); }
  double from_alpha(double a) const { return std::clamp((a - alpha.lo) / (alpha.hi - alpha.lo), 0.0, 1.0); }
  double from_dl(double d) const { return std::clamp((d - dL.lo) / (dL.hi - dL.lo), 0.0, 1.0); }
};

// One task's search: actions as v in [0, 1]^(2N), (alpha_0, dL_0, alpha_1, ...) scaled to the box.
struct Search {
  const Settings& s;
  double y0, xd0, yg, xdg;
  int N;
  ActionScale scale;
  long steps = 0;

  void actions(const Eigen::VectorXd& v, std::vector<double>& alpha, std::vector<double>& dL) const {
    alpha.resize(std::size_t(N));
    dL.resize(std::size_t(N));
    for (int n = 0; n < N; ++n) {
      alpha[std::size_t(n)] = scale.to_alpha(v(2 * n));
      dL[std::size_t(n)] = scale.to_dl(v(2 * n + 1));
    }
  }
  // Goal error in units of the tolerance (|r_i| <= 1: within it); false if the rollout fails.
  bool residual(const Eigen::VectorXd& v, Eigen::Vector2d& r, double* y = nullptr, double* xd = nullptr) {
    std::vector<double> alpha, dL;
    actions(v, alpha, dL);
    double yN = 0, xdN = 0;
    if (!rollout(s.robot, y0, xd0, alpha, dL, yN, xdN, &steps)) return false;
    r << (yN - yg) / s.robot.goal_tolerance_y, (xdN - xdg) / s.robot.goal_tolerance_xd;
    if (y) *y = yN;
    if (xd) *xd = xdN;
    return true;
  }

  // Levenberg-Marquardt from v; true (and v the witness) when the goal error is within tolerance.
  bool refine(Eigen::VectorXd& v) {
    Eigen::Vector2d r;
    if (!residual(v, r)) return false;
    const int n = 2 * N;
    const double h = 1e-6;
    double lambda = 1e-2;
    for (int it = 0; it < s.lm_iterations; ++it) {
      if (r.cwiseAbs().maxCoeff() <= 1.0) return true;
      Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2, n);
      for (int j = 0; j < n; ++j) {
        // Forward difference, backward at the upper bound or where forward leaves the valid set.
        for (double step : {v(j) + h <= 1.0 ? h : -h, v(j) + h <= 1.0 ? -h : h}) {
          Eigen::VectorXd vp = v;
          vp(j) += step;
          Eigen::Vector2d rp;
          if (vp(j) >= 0.0 && vp(j) <= 1.0 && residual(vp, rp)) {
            J.col(j) = (rp - r) / step;
            break;
          }
        }
      }
      const Eigen::MatrixXd JtJ = J.transpose() * J;
      const Eigen::VectorXd g = J.transpose() * r;
      bool accepted = false;
      for (int attempt = 0; attempt < 8 && !accepted; ++attempt) {
        const Eigen::MatrixXd A = JtJ + lambda * Eigen::MatrixXd::Identity(n, n);
        const Eigen::VectorXd d = A.ldlt().solve(-g);
        const Eigen::VectorXd trial = (v + d).cwiseMax(0.0).cwiseMin(1.0);
        Eigen::Vector2d rt;
        if (residual(trial, rt) && rt.squaredNorm() < r.squaredNorm()) {
          v = trial;
          r = rt;
          lambda = std::max(lambda / 3.0, 1e-9);
          accepted = true;
        } else {
          lambda *= 4.0;
        }
      }
      if (!accepted) break;
    }
    return r.cwiseAbs().maxCoeff() <= 1.0;
  }
};

}  // namespace

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::feasible: return "feasible";
    case Verdict::below_touchdown_height: return "below_touchdown_height";
    case Verdict::no_valid_first_action: return "no_valid_first_action";
    case Verdict::not_found: return "not_found";
  }
  return "unknown";
}

std::string validate(const Settings& s) {
  if (s.random_seeds < 0) return "random_seeds must be >= 0";
  if (s.lm_iterations < 1) return "lm_iterations must be >= 1";
  if (s.first_step_grid_alpha < 2 || s.first_step_grid_dl < 2) return "the first-step grid needs >= 2 points per axis";
  if (!(s.robot.goal_tolerance_y > 0) || !(s.robot.goal_tolerance_xd > 0)) return "the goal tolerances must be positive";
  if (!(s.robot.alpha.lo < s.robot.alpha.hi) || !(s.robot.dL.lo < s.robot.dL.hi) || !(s.robot.y.lo < s.robot.y.hi) ||
      !(s.robot.xd.lo < s.robot.xd.hi))
    return "the robot's box is empty";
  const char* sim = s.robot.params.validate();
  if (sim != nullptr && *sim != '\0') return std::string("sim: ") + sim;
  // The planner's seeds come from the models compiled in: they must be this robot's.
  if (s.planner_seeds && s.robot.hash != models::FailureMarginModel::robot.hash)
    return "planner seeds need models trained for " + s.robot.name + ", but this build's are for " +
           models::FailureMarginModel::robot.name;
  return "";
}

bool rollout(const robot::Model& robot, double y0, double xd0, const std::vector<double>& alpha,
             const std::vector<double>& dL, double& y, double& xd, long* steps) {
  y = y0;
  xd = xd0;
  const std::size_t N = alpha.size();
  for (std::size_t n = 0; n < N; ++n) {
    if (!robot.contains(y, xd, alpha[n], dL[n])) return false;  // the planner's box: states and actions
    const sim::StepResult r = sim::step(robot.params, y, xd, alpha[n], dL[n]);
    if (steps) ++*steps;
    if (r.status != sim::StepStatus::valid) return false;
    y = r.y1;
    xd = r.xd1;
    if (n + 1 < N && !robot.contains_state(y, xd)) return false;
  }
  return true;
}

Result decide(double y0, double xd0, double yg, double xdg, int horizon, const Settings& settings) {
  Result out;
  if (horizon < 1 || horizon > host::kMaxHorizon) throw std::invalid_argument("horizon must be 1..6");
  const std::string bad = validate(settings);
  if (!bad.empty()) throw std::invalid_argument("feasibility settings: " + bad);
  Search S{settings, y0, xd0, yg, xdg, horizon, ActionScale(settings.robot)};
  const robot::Model& robot = settings.robot;
  const ActionScale& scale = S.scale;

  // Certificates about the first step. The foot must be above the ground at the apex for the
  // widest leg angle (the lowest touchdown height).
  if (y0 <= std::cos(std::max(std::fabs(robot.alpha.lo), std::fabs(robot.alpha.hi)))) {
    out.verdict = Verdict::below_touchdown_height;
    return out;
  }
  // Valid first actions (as v in [0, 1]^2) on the grid, and where it finds none on one five
  // times finer: at low apexes the valid actions are thin slivers that the coarse grid misses.
  std::vector<Eigen::Vector2d> first;
  for (int refine = 1; refine <= 5 && first.empty(); refine += 4) {
    const int na = (settings.first_step_grid_alpha - 1) * refine + 1;
    const int nl = (settings.first_step_grid_dl - 1) * refine + 1;
    for (int i = 0; i < na; ++i)
      for (int j = 0; j < nl; ++j) {
        const double va = double(i) / (na - 1), vl = double(j) / (nl - 1);
        double y = 0, xd = 0;
        if (rollout(robot, y0, xd0, {scale.to_alpha(va)}, {scale.to_dl(vl)}, y, xd, &S.steps) &&
            (horizon == 1 || robot.contains_state(y, xd)))
          first.emplace_back(va, vl);
      }
  }
  if (first.empty()) {
    out.verdict = Verdict::no_valid_first_action;
    out.simulator_steps = S.steps;
    return out;
  }

  // Seeds: the learned planner's plans (solved or not: their actions may still be close).
  std::vector<Eigen::VectorXd> seeds;
  if (settings.planner_seeds) {
    for (bool margin : {true, false})
      for (PlannerObjective objective : {PlannerObjective::none, PlannerObjective::state}) {
        PlannerSettings<double> ps;
        ps.margin_constraints = margin;
        ps.objective = objective;
        const host::PlanRecord p = host::plan_task<double>(horizon, ps, y0, xd0, yg, xdg);
        if (int(p.alpha.size()) != horizon) continue;
        Eigen::VectorXd v(2 * horizon);
        for (int n = 0; n < horizon; ++n) {
          v(2 * n) = scale.from_alpha(p.alpha[std::size_t(n)]);
          v(2 * n + 1) = scale.from_dl(p.dL[std::size_t(n)]);
        }
        if (!v.allFinite()) continue;
        seeds.push_back(v);
      }
  }
  auto try_seed = [&](const Eigen::VectorXd& seed, bool planner) {
    ++out.seeds_tried;
    Eigen::VectorXd v = seed;
    if (!S.refine(v)) return false;
    Eigen::Vector2d r;
    S.residual(v, r, &out.y, &out.xd);
    S.actions(v, out.alpha, out.dL);
    out.verdict = Verdict::feasible;
    out.found_by_seed = out.seeds_tried - 1;
    out.found_by_planner = planner;
    return true;
  };
  for (const Eigen::VectorXd& seed : seeds)
    if (try_seed(seed, true)) {
      out.simulator_steps = S.steps;
      return out;
    }

  // Random seeds, drawn only when the planner's did not lead to a witness: a random valid prefix
  // of 1..N-1 steps (its first action from the grid's valid ones; every other prefix greedy:
  // each step the candidate whose apex is nearest the goal), then the learned planner from the
  // prefix's end to the goal (margins on and off in turn), or random steps where it gives none.
  std::uint64_t rng = task_key(y0, xd0, yg, xdg, horizon);
  auto random_step = [&](double y, double xd, int n, bool greedy, Eigen::VectorXd& v, double& ny, double& nxd) {
    double best = 1e300;
    bool found = false;
    for (int tries = 0, valid = 0; tries < 40 && valid < (greedy ? 8 : 1); ++tries) {
      const double va = unit(rng), vl = unit(rng);
      double ty = 0, txd = 0;
      if (!rollout(robot, y, xd, {scale.to_alpha(va)}, {scale.to_dl(vl)}, ty, txd, &S.steps) ||
          (n + 1 < horizon && !robot.contains_state(ty, txd)))
        continue;
      ++valid;
      const double e = std::pow((ty - yg) / robot.goal_tolerance_y, 2) + std::pow((txd - xdg) / robot.goal_tolerance_xd, 2);
      if (!found || e < best) {
        best = e;
        v(2 * n) = va;
        v(2 * n + 1) = vl;
        ny = ty;
        nxd = txd;
        found = true;
      }
    }
    return found;
  };
  for (int k = 0; k < settings.random_seeds; ++k) {
    const bool greedy = (k % 2) == 1;
    const int prefix = horizon == 1 ? horizon : 1 + (k / 2) % (horizon - 1);
    Eigen::VectorXd v(2 * horizon);
    const Eigen::Vector2d& a0 = first[std::size_t(unit(rng) * double(first.size())) % first.size()];
    v(0) = a0(0);
    v(1) = a0(1);
    double y = 0, xd = 0;
    bool alive = rollout(robot, y0, xd0, {scale.to_alpha(v(0))}, {scale.to_dl(v(1))}, y, xd, &S.steps) &&
                 (horizon == 1 || robot.contains_state(y, xd));
    for (int n = 1; n < prefix && alive; ++n) alive = random_step(y, xd, n, greedy, v, y, xd);
    if (alive && prefix < horizon && settings.planner_seeds) {
      PlannerSettings<double> ps;
      ps.margin_constraints = (k / 2) % 2 == 0;
      ps.objective = PlannerObjective::none;
      const host::PlanRecord p = host::plan_task<double>(horizon - prefix, ps, y, xd, yg, xdg);
      const bool usable = int(p.alpha.size()) == horizon - prefix;
      // The plan's actions while they stay valid in the simulator; random valid steps after.
      bool planned = usable;
      for (int n = prefix; n < horizon && alive; ++n) {
        if (planned) {
          const double pa = p.alpha[std::size_t(n - prefix)], pl = p.dL[std::size_t(n - prefix)];
          const double va = std::isfinite(pa) ? scale.from_alpha(pa) : 0.5;
          const double vl = std::isfinite(pl) ? scale.from_dl(pl) : 0.5;
          double ny = 0, nxd = 0;
          planned = rollout(robot, y, xd, {scale.to_alpha(va)}, {scale.to_dl(vl)}, ny, nxd, &S.steps) &&
                    (n + 1 == horizon || robot.contains_state(ny, nxd));
          if (planned) {
            v(2 * n) = va;
            v(2 * n + 1) = vl;
            y = ny;
            xd = nxd;
            continue;
          }
        }
        alive = random_step(y, xd, n, greedy, v, y, xd);
      }
    } else {
      for (int n = prefix; n < horizon && alive; ++n) alive = random_step(y, xd, n, greedy, v, y, xd);
    }
    if (alive && try_seed(v, false)) break;
  }
  out.simulator_steps = S.steps;
  return out;
}

}  // namespace fmp::feasibility
