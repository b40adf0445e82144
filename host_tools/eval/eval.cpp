#include "eval/eval.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "common/csv.hpp"
#include "fmp/mlp.hpp"
#include "fmp/models/failure_margin.hpp"
#include "fmp/models/return_map.hpp"
#include "fmp/node.hpp"

namespace fmp::eval {

namespace {
std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
// Uniform in [0, 1) with 53 random bits (no implementation-defined std distributions).
double unit(std::uint64_t& state) { return double(splitmix64(state) >> 11) * 0x1.0p-53; }
double uniform(std::uint64_t& state, double lo, double hi) { return lo + (hi - lo) * unit(state); }
}  // namespace

Task draw_task(std::uint64_t seed, int id, const robot::Model& robot) {
  // The stream's start is a hash of (seed, id). A start that is linear in id with splitmix's own
  // increment would make task id + 2 begin where task id ends (its y0, xd0 = task id's goal).
  std::uint64_t mixer = seed ^ 0x8CB92BA72F3D8DD7ull;
  const std::uint64_t seed_key = splitmix64(mixer);
  std::uint64_t id_state = seed_key + std::uint64_t(id) * 0xD1B54A32D192ED03ull;
  std::uint64_t st = splitmix64(id_state);
  Task t;
  t.id = id;
  t.y0 = uniform(st, robot.y.lo, robot.y.hi);
  t.xd0 = uniform(st, robot.xd.lo, robot.xd.hi);
  t.yg = uniform(st, robot.y.lo, robot.y.hi);
  t.xdg = uniform(st, robot.xd.lo, robot.xd.hi);
  return t;
}

std::vector<Task> draw_tasks(std::size_t count, std::uint64_t seed, const robot::Model& robot) {
  std::vector<Task> v(count);
  for (std::size_t i = 0; i < count; ++i) v[i] = draw_task(seed, int(i), robot);
  return v;
}

const char* to_string(SolverKind s) { return s == SolverKind::sqp ? "sqp" : "ipopt"; }

std::vector<Cell> table1_cells() {
  std::vector<Cell> cells;
  for (int n : {3, 4})
    for (PlannerObjective o : {PlannerObjective::state, PlannerObjective::none})
      for (bool m : {true, false}) cells.push_back({n, o, m});
  return cells;
}

std::string cell_name(const Cell& c) {
  return "N" + std::to_string(c.horizon) + (c.objective == PlannerObjective::state ? "/state" : "/none") +
         (c.margin ? "/margin" : "/no-margin");
}

std::string cell_row_name(const Cell& c) {
  return std::to_string(c.horizon) + " steps, " +
         (c.objective == PlannerObjective::state ? "state objective" : "no objective");
}

PlannerSettings<double> cell_settings(const Cell& c, double epsilon) {
  PlannerSettings<double> s;
  s.margin_constraints = c.margin;
  s.epsilon = epsilon;
  s.objective = c.objective;
  s.goal_tolerance_y = c.goal_tolerance_y;
  s.goal_tolerance_xd = c.goal_tolerance_xd;
  return s;
}

PaperEntry paper_entry(const Cell& c) {
  const bool st = c.objective == PlannerObjective::state;
  if (c.horizon == 3) {
    if (st) return c.margin ? PaperEntry{25.4, 27.6, 47.0, 0.29} : PaperEntry{1.1, 56.5, 42.4, 0.18};
    return c.margin ? PaperEntry{29.0, 13.0, 57.6, 0.14} : PaperEntry{0.5, 60.0, 39.5, 0.072};
  }
  if (st) return c.margin ? PaperEntry{29.4, 27.8, 42.8, 1.29} : PaperEntry{10.5, 51.9, 37.6, 0.98};
  return c.margin ? PaperEntry{22.6, 11.9, 65.5, 0.16} : PaperEntry{0.4, 56.1, 43.5, 0.079};
}

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::infeasible: return "infeasible";
    case Outcome::invalid: return "invalid";
    case Outcome::valid: return "valid";
  }
  return "unknown";
}

double goal_norm(double dy, double dxd, const robot::Model& robot) {
  return std::sqrt(robot.objective_y * dy * dy + robot.objective_xd * dxd * dxd);
}

bool within_goal_tolerance(double y, double xd, double yg, double xdg, const robot::Model& robot) {
  return std::abs(y - yg) <= robot.goal_tolerance_y && std::abs(xd - xdg) <= robot.goal_tolerance_xd;
}

const char* to_string(LoopOutcome o) {
  switch (o) {
    case LoopOutcome::not_run: return "";
    case LoopOutcome::reached: return "reached";
    case LoopOutcome::missed: return "missed";
    case LoopOutcome::fell: return "fell";
    case LoopOutcome::gave_up: return "gave_up";
  }
  return "unknown";
}

ClosedLoop run_closed_loop(const Task& t, const Cell& c, double epsilon, const robot::Model& robot,
                           double fallback_epsilon) {
  const sim::Params& params = robot.params;
  const PlannerSettings<double> settings = cell_settings(c, epsilon);
  // The node's own margin, box and max-margin search (its public helpers; no setup needed).
  using Node = PlannerNode<double, 4>;
  static thread_local Node node;
  const double check_epsilon = std::isnan(fallback_epsilon) ? settings.epsilon : fallback_epsilon;
  ClosedLoop loop;
  double y = t.y0, xd = t.xd0;
  host::PlanRecord last;  // the last plan that solved
  int last_hop = -1;      // the hop it was made at
  for (int k = 0; k < c.horizon + kClosedLoopExtraHops; ++k) {
    const bool due = k >= c.horizon;  // the goal was due at hop N: extra hops
    if (due && within_goal_tolerance(y, xd, t.yg, t.xdg, robot)) break;
    const int left = due ? 1 : c.horizon - k;
    const host::PlanRecord plan = host::plan_task<double>(left, settings, y, xd, t.yg, t.xdg);
    double alpha = 0, dL = 0;
    if (plan.status == Status::solved) {
      alpha = plan.alpha[0];
      dL = plan.dL[0];
      last = plan;
      last_hop = k;
    } else if (c.margin && k > 0) {
      // Under way, as the planner node does: the next action of the last plan that solved if
      // it is still safe at the true apex, else the action of greatest margin.
      const Eigen::Vector2d s(y, xd);
      bool previous = false;
      if (last_hop >= 0 && k - last_hop < last.horizon) {
        const Eigen::Vector2d a(last.alpha[std::size_t(k - last_hop)], last.dL[std::size_t(k - last_hop)]);
        const double m = node.margin(s, a);
        previous = std::isfinite(m) && m >= check_epsilon && node.next_state_in_box(s, a);
        if (previous) {
          alpha = a(0);
          dL = a(1);
          ++loop.previous_plan_hops;
        }
      }
      if (!previous) {
        using Box = Node::Box;
        const Eigen::Vector2d a = node.max_margin_action(
            {std::clamp(y, Box::y_min(), Box::y_max()), std::clamp(xd, Box::xd_min(), Box::xd_max())});
        alpha = a(0);
        dL = a(1);
        ++loop.max_margin_hops;
      }
    } else if (!c.margin && last_hop >= 0 && k - last_hop < last.horizon) {
      // No margin, nothing to check an action with: the next action of the last plan that solved.
      alpha = last.alpha[std::size_t(k - last_hop)];
      dL = last.dL[std::size_t(k - last_hop)];
      ++loop.previous_plan_hops;
    } else {
      loop.outcome = due ? LoopOutcome::missed : LoopOutcome::gave_up;
      break;
    }
    const sim::StepResult r = sim::step(params, y, xd, alpha, dL);
    ++loop.hops;
    loop.alpha.push_back(alpha);
    loop.dL.push_back(dL);
    if (r.status != sim::StepStatus::valid) {
      loop.outcome = LoopOutcome::fell;
      loop.fall_status = r.status;
      break;
    }
    y = r.y1;
    xd = r.xd1;
  }
  loop.y = y;
  loop.xd = xd;
  if (loop.outcome == LoopOutcome::not_run)
    loop.outcome = within_goal_tolerance(y, xd, t.yg, t.xdg, robot) ? LoopOutcome::reached : LoopOutcome::missed;
  return loop;
}

Judgement judge(const host::PlanRecord& plan, bool solved, double yg, double xdg, const robot::Model& robot) {
  const sim::Params& params = robot.params;
  Judgement j;
  const int N = plan.horizon;
  const bool shaped = N >= 1 && int(plan.y.size()) == N + 1 && int(plan.xd.size()) == N + 1 &&
                      int(plan.alpha.size()) == N && int(plan.dL.size()) == N;
  if (!shaped) {
    j.outcome = Outcome::infeasible;
    j.pair_fail_step = 0;
    j.pair_fail_status = sim::StepStatus::bad_input;
    j.replay_fail_step = 0;
    j.replay_fail_status = sim::StepStatus::bad_input;
    return j;
  }
  // Every planned pair (s_n, a_n), n = 0..N-1, in the true simulator.
  for (int n = 0; n < N; ++n) {
    const sim::StepResult r = sim::step(params, plan.y[n], plan.xd[n], plan.alpha[n], plan.dL[n]);
    if (r.status != sim::StepStatus::valid) {
      j.pair_fail_step = n;
      j.pair_fail_status = r.status;
      break;
    }
  }
  // Open-loop replay from s_0.
  double y = plan.y[0], xd = plan.xd[0];
  j.replay_ok = true;
  for (int n = 0; n < N; ++n) {
    const sim::StepResult r = sim::step(params, y, xd, plan.alpha[n], plan.dL[n]);
    if (r.status != sim::StepStatus::valid) {
      j.replay_ok = false;
      j.replay_fail_step = n;
      j.replay_fail_status = r.status;
      break;
    }
    y = r.y1;
    xd = r.xd1;
  }
  if (j.replay_ok) {
    j.replay_y = y;
    j.replay_xd = xd;
  }
  if (!solved)
    j.outcome = Outcome::infeasible;
  else
    j.outcome = j.pair_fail_step < 0 ? Outcome::valid : Outcome::invalid;
  if (j.outcome == Outcome::valid && j.replay_ok) j.goal_error = goal_norm(y - yg, xd - xdg, robot);
  return j;
}

void parallel_tasks(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& fn) {
  threads = host::resolve_threads(threads);
  if (threads > n) threads = unsigned(n);
  if (threads <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) fn(i);
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const std::size_t lo = std::size_t(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double f = pos - double(lo);
  return v[lo] * (1 - f) + v[hi] * f;
}

const char* to_string(LossCause c) {
  switch (c) {
    case LossCause::none: return "";
    case LossCause::margin: return "margin";
    case LossCause::return_map: return "return_map";
    case LossCause::local: return "local";
    case LossCause::invalid: return "invalid";
  }
  return "unknown";
}

LossCause classify_loss(const Judgement& j, const feasibility::Result& truth, const Cell& c, double epsilon,
                        double y0, double xd0, double yg, double xdg, const robot::Model& robot) {
  const sim::Params& params = robot.params;
  if (truth.verdict != feasibility::Verdict::feasible || j.outcome == Outcome::valid) return LossCause::none;
  if (j.outcome == Outcome::invalid) return LossCause::invalid;
  const Mlp<double, models::FailureMarginModel> margin;
  const Mlp<double, models::ReturnMapModel> return_map;
  const std::size_t N = truth.alpha.size();
  // The margin at the witness's true states.
  if (c.margin) {
    double y = y0, xd = xd0;
    for (std::size_t n = 0; n < N; ++n) {
      Eigen::Vector4d x(y, xd, truth.alpha[n], truth.dL[n]);
      Eigen::Matrix<double, 1, 1> m;
      if (margin.evaluate(x, m) != Status::solved || m(0) < epsilon) return LossCause::margin;
      const sim::StepResult r = sim::step(params, y, xd, truth.alpha[n], truth.dL[n]);
      y = r.y1;
      xd = r.xd1;
    }
  }
  // The learned return map rolled out with the witness's actions.
  double y = y0, xd = xd0;
  for (std::size_t n = 0; n < N; ++n) {
    Eigen::Vector4d x(y, xd, truth.alpha[n], truth.dL[n]);
    Eigen::Vector3d p;
    if (return_map.evaluate(x, p) != Status::solved) return LossCause::return_map;
    y = p(1);
    xd = p(2);
  }
  if (!within_goal_tolerance(y, xd, yg, xdg, robot)) return LossCause::return_map;
  return LossCause::local;
}

CellStats summarize(const Cell& c, SolverKind s, const std::vector<const Result*>& results,
                    const std::vector<const feasibility::Result*>& truth) {
  CellStats st;
  st.cell = c;
  st.solver = s;
  std::vector<double> ms, iters, gerr;
  for (const Result* r : results) {
    ++st.tasks;
    switch (r->judgement.outcome) {
      case Outcome::infeasible: ++st.infeasible; break;
      case Outcome::invalid: ++st.invalid; break;
      case Outcome::valid: ++st.valid; break;
    }
    if (r->judgement.outcome == Outcome::valid && !r->judgement.replay_ok) ++st.valid_replay_failed;
    if (r->plan.status == Status::iteration_limit) ++st.iteration_limit;
    ms.push_back(r->solve_us * 1e-3);
    iters.push_back(double(r->plan.iterations));
    if (std::isfinite(r->judgement.goal_error)) gerr.push_back(r->judgement.goal_error);
    switch (r->loop.outcome) {
      case LoopOutcome::not_run: break;
      case LoopOutcome::reached: ++st.loop_reached; break;
      case LoopOutcome::missed: ++st.loop_missed; break;
      case LoopOutcome::fell: ++st.loop_fell; break;
      case LoopOutcome::gave_up: ++st.loop_gave_up; break;
    }
    if (r->loop.outcome != LoopOutcome::not_run) ++st.loop_run;
    st.loop_previous_plan_hops += r->loop.previous_plan_hops;
    st.loop_max_margin_hops += r->loop.max_margin_hops;
    const std::size_t i = std::size_t(st.tasks - 1);
    if (i < truth.size() && truth[i] != nullptr) {
      ++st.truth_run;
      const bool feasible = truth[i]->verdict == feasibility::Verdict::feasible;
      const bool valid = r->judgement.outcome == Outcome::valid;
      st.truly_feasible += feasible;
      st.valid_and_feasible += feasible && valid;
      st.reached_and_feasible += feasible && r->loop.outcome == LoopOutcome::reached;
      st.valid_not_found += valid && !feasible;
      switch (r->loss) {
        case LossCause::margin: ++st.lost_margin; break;
        case LossCause::return_map: ++st.lost_return_map; break;
        case LossCause::local: ++st.lost_local; break;
        case LossCause::invalid: ++st.lost_invalid; break;
        case LossCause::none: break;
      }
    }
  }
  double sum = 0;
  for (double m : ms) sum += m;
  st.mean_ms = ms.empty() ? 0 : sum / double(ms.size());
  st.median_ms = quantile(ms, 0.5);
  st.p99_ms = quantile(ms, 0.99);
  st.median_iterations = quantile(iters, 0.5);
  st.median_goal_error = quantile(gerr, 0.5);
  return st;
}

void percent_tenths(int a, int b, int c, int out[3]) {
  const int in[3] = {a, b, c};
  const long total = long(a) + b + c;
  if (total <= 0) {
    out[0] = out[1] = out[2] = 0;
    return;
  }
  long rem[3];
  int sum = 0;
  for (int i = 0; i < 3; ++i) {
    const long num = long(in[i]) * 1000;
    out[i] = int(num / total);
    rem[i] = num % total;
    sum += out[i];
  }
  while (sum < 1000) {  // hand the missing tenths to the largest remainders (first on ties)
    int best = 0;
    for (int i = 1; i < 3; ++i)
      if (rem[i] > rem[best]) best = i;
    ++out[best];
    rem[best] = -1;
    ++sum;
  }
}

std::string tenths_text(int tenths) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%d.%d", tenths / 10, tenths % 10);
  return buf;
}

namespace {
std::string seconds_text(double ms) {
  char buf[32];
  if (ms >= 100)
    std::snprintf(buf, sizeof buf, "%.2f", ms * 1e-3);
  else
    std::snprintf(buf, sizeof buf, "%.4f", ms * 1e-3);
  return buf;
}
std::string paper_pct(double v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}
std::string paper_s(double v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
}  // namespace

std::string table1_markdown(const std::vector<CellStats>& stats, const std::string& title) {
  auto find = [&](int n, PlannerObjective o, bool m) -> const CellStats* {
    for (const auto& s : stats)
      if (s.cell.horizon == n && s.cell.objective == o && s.cell.margin == m) return &s;
    return nullptr;
  };
  std::ostringstream os;
  os << "### " << title << "\n\n";
  os << "Each entry: declared infeasible / invalid solution / valid solution (%), mean solve time (s); "
        "the paper's numbers in brackets.\n\n";
  os << "| horizon, objective | margin: infeasible / invalid / valid % | mean s | paper (margin) "
        "| no margin: infeasible / invalid / valid % | mean s | paper (no margin) |\n";
  os << "|---|---|---|---|---|---|---|\n";
  for (int n : {3, 4})
    for (PlannerObjective o : {PlannerObjective::state, PlannerObjective::none}) {
      os << "| " << cell_row_name({n, o, true}) << " ";
      for (bool m : {true, false}) {
        const CellStats* s = find(n, o, m);
        const PaperEntry p = paper_entry({n, o, m});
        if (s && s->tasks > 0) {
          int t[3];
          percent_tenths(s->infeasible, s->invalid, s->valid, t);
          os << "| " << tenths_text(t[0]) << " / " << tenths_text(t[1]) << " / " << tenths_text(t[2]) << " | "
             << seconds_text(s->mean_ms) << " ";
        } else {
          os << "| - | - ";
        }
        os << "| [" << paper_pct(p.infeasible) << " / " << paper_pct(p.invalid) << " / " << paper_pct(p.valid)
           << ", " << paper_s(p.mean_s) << " s] ";
      }
      os << "|\n";
    }
  // Details beyond the paper's columns.
  os << "\nDetails per cell (times in ms; replay = open-loop replay of a_0..a_{N-1} from s_0 in the "
        "simulator; goal error = H-norm of replayed s_N - goal over valid plans whose replay succeeds):\n\n";
  os << "| cell | tasks | infeasible | of which iteration limit | invalid | valid | valid but replay fails "
        "| mean ms | median ms | p99 ms | median iterations | median goal error |\n";
  os << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (int n : {3, 4})
    for (PlannerObjective o : {PlannerObjective::state, PlannerObjective::none})
      for (bool m : {true, false}) {
        const CellStats* s = find(n, o, m);
        if (!s) continue;
        char buf[512];
        std::snprintf(buf, sizeof buf, "| %s | %d | %d | %d | %d | %d | %d | %.3f | %.3f | %.3f | %.0f | %.4f |\n",
                      cell_name(s->cell).c_str(), s->tasks, s->infeasible, s->iteration_limit, s->invalid, s->valid,
                      s->valid_replay_failed, s->mean_ms, s->median_ms, s->p99_ms, s->median_iterations,
                      s->median_goal_error);
        os << buf;
      }
  return os.str();
}

}  // namespace fmp::eval
