#include "eval/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "common/csv.hpp"

namespace fmp::eval {

namespace {
std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
std::string pct3(const CellStats& s) {
  int t[3];
  percent_tenths(s.infeasible, s.invalid, s.valid, t);
  return tenths_text(t[0]) + " / " + tenths_text(t[1]) + " / " + tenths_text(t[2]);
}
std::string solver_title(SolverKind s) {
  return s == SolverKind::sqp ? "firmware SQP (double)" : "Ipopt 3.11 (limited-memory Hessian, MUMPS)";
}
std::ofstream open_out(const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  return f;
}
}  // namespace

std::string side_by_side_markdown(const EvalRun& run) {
  const int si = run.solver_slot(SolverKind::sqp), ii = run.solver_slot(SolverKind::ipopt);
  if (si < 0 || ii < 0) return "";
  const auto sq = run.stats(std::size_t(si)), ip = run.stats(std::size_t(ii));
  std::ostringstream os;
  os << "### SQP and Ipopt side by side (same tasks, same run)\n\n";
  os << "| cell | SQP infeasible / invalid / valid % | Ipopt infeasible / invalid / valid % "
        "| SQP median ms | Ipopt median ms | median-time ratio Ipopt/SQP | SQP mean ms | Ipopt mean ms |\n";
  os << "|---|---|---|---|---|---|---|---|\n";
  for (std::size_t c = 0; c < sq.size(); ++c) {
    os << "| " << cell_name(sq[c].cell) << " | " << pct3(sq[c]) << " | " << pct3(ip[c]) << " | "
       << fmt("%.3f", sq[c].median_ms) << " | " << fmt("%.3f", ip[c].median_ms) << " | "
       << fmt("%.1f", ip[c].median_ms / sq[c].median_ms) << "x | " << fmt("%.3f", sq[c].mean_ms) << " | "
       << fmt("%.3f", ip[c].mean_ms) << " |\n";
  }
  return os.str();
}

std::string closed_loop_markdown(const EvalRun& run) {
  const int si = run.solver_slot(SolverKind::sqp);
  if (si < 0 || !run.config.closed_loop) return "";
  std::ostringstream os;
  os << "### Closed loop, shrinking horizon (firmware SQP, double)\n\n"
     << "Each task executed in the true simulator: plan N - k hops from the true apex at hop k, execute the "
        "first action, replan. The goal is due at hop N (up to "
     << kClosedLoopExtraHops << " more hops at horizon 1 if missed); reached = within |dy| <= "
     << run.config.robot.goal_tolerance_y << ", |dxd| <= " << run.config.robot.goal_tolerance_xd
     << "; gave up = declared infeasible with no action left to execute (margin cells: the first plan only); "
        "fell = a hop failed in the "
        "simulator. A replan that fails under way does what the planner node does: it executes the next action "
        "of the last plan that solved if that action's learned margin at the true apex is at least "
     << (std::isnan(run.config.fallback_epsilon) ? run.config.epsilon : run.config.fallback_epsilon)
     << " (the node's fallback_epsilon) and "
        "its predicted apex stays in the box, else the node's max-margin action (margin cells; the no-margin "
        "cells take the last plan's action unchecked). Hops of each kind are counted.\n\n";
  os << "| cell | reached % | fell % | gave up % | missed % | open-loop valid % | previous-plan hops | max-margin hops |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const CellStats& st : run.stats(std::size_t(si))) {
    const double n = st.loop_run > 0 ? st.loop_run : 1;
    const double tasks = st.tasks > 0 ? st.tasks : 1;
    os << "| " << cell_name(st.cell) << " | " << fmt("%.1f", 100.0 * st.loop_reached / n) << " | "
       << fmt("%.1f", 100.0 * st.loop_fell / n) << " | " << fmt("%.1f", 100.0 * st.loop_gave_up / n) << " | "
       << fmt("%.1f", 100.0 * st.loop_missed / n) << " | " << fmt("%.1f", 100.0 * st.valid / tasks) << " | "
       << st.loop_previous_plan_hops << " | " << st.loop_max_margin_hops << " |\n";
  }
  return os.str();
}

std::string ground_truth_markdown(const EvalRun& run) {
  const int si = run.solver_slot(SolverKind::sqp);
  if (si < 0 || !run.config.ground_truth) return "";
  std::ostringstream os;
  os << "### Against the ground truth (firmware SQP, double)\n\n"
     << "Truly feasible: the simulator-only search (`feasibility`, host_tools/feasibility) found an N-step "
        "sequence valid at every step that ends within |dy| <= "
     << run.config.robot.goal_tolerance_y << ", |dxd| <= " << run.config.robot.goal_tolerance_xd
     << ". The lost feasible tasks by cause: declared infeasible because the learned margin rules out the "
        "witness (margin), because the learned return map does not take the witness to the goal (return map), "
        "or although the models admit it (local); or a plan that fails in the simulator (invalid). "
        "\"Valid, no witness\" counts valid plans on tasks the search did not decide feasible (its misses, or "
        "valid plans that end outside the tolerance). The search took "
     << fmt("%.1f", run.truth_seconds) << " s.\n\n";
  os << "| cell | truly feasible % | valid / feasible % | closed-loop reached / feasible % | lost: margin | "
        "return map | local | invalid | valid, no witness |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const CellStats& st : run.stats(std::size_t(si))) {
    const double f = st.truly_feasible > 0 ? st.truly_feasible : 1;
    os << "| " << cell_name(st.cell) << " | " << fmt("%.1f", 100.0 * st.truly_feasible / std::max(1, st.truth_run))
       << " | " << fmt("%.1f", 100.0 * st.valid_and_feasible / f) << " | "
       << (st.loop_run > 0 ? fmt("%.1f", 100.0 * st.reached_and_feasible / f) : std::string("-")) << " | "
       << st.lost_margin << " | " << st.lost_return_map << " | " << st.lost_local << " | " << st.lost_invalid << " | "
       << st.valid_not_found << " |\n";
  }
  return os.str();
}

std::string tables_markdown(const EvalRun& run) {
  std::ostringstream os;
  const Cell first = run.config.cells.empty() ? Cell{} : run.config.cells.front();
  os << "# Table I: footstep planning on " << run.tasks.size() << " random tasks (seed " << run.config.seed
     << ", epsilon " << run.config.epsilon;
  if (first.goal_tolerance_y > 0)
    os << ", goal box +-" << first.goal_tolerance_y << ", +-" << first.goal_tolerance_xd
       << " after an exact-goal infeasibility";
  // The paper's columns are its own robot's: say so for any other.
  if (run.config.robot.name != "aslip-paper")
    os << ", robot " << run.config.robot.name << "; the paper's columns are the paper robot's";
  os << ")\n\n";
  os << "Tasks: s_0 and s_goal uniform in the state box (spec §7). Outcomes judged by the true simulator: "
        "declared infeasible = solver status is not success; invalid = success but a planned pair (s_n, a_n) "
        "fails in the simulator; valid = otherwise. Solve times are wall-clock on this machine ("
     << run.config.threads << " worker threads, shared machine), wall time of the whole run "
     << fmt("%.1f", run.wall_seconds) << " s.\n\n";
  for (std::size_t s = 0; s < run.config.solvers.size(); ++s)
    os << table1_markdown(run.stats(s), solver_title(run.config.solvers[s])) << "\n";
  os << side_by_side_markdown(run);
  const std::string loop = closed_loop_markdown(run);
  if (!loop.empty()) os << "\n" << loop;
  const std::string truth = ground_truth_markdown(run);
  if (!truth.empty()) os << "\n" << truth;
  return os.str();
}

std::string timing_text(const EvalRun& run) {
  std::ostringstream os;
  for (std::size_t s = 0; s < run.config.solvers.size(); ++s) {
    os << to_string(run.config.solvers[s]) << ": solve time per cell (ms)\n";
    char buf[256];
    std::snprintf(buf, sizeof buf, "  %-22s %7s %7s %7s  %9s %9s %9s\n", "cell", "infeas", "invalid", "valid",
                  "mean", "median", "p99");
    os << buf;
    for (const CellStats& st : run.stats(s)) {
      int t[3];
      percent_tenths(st.infeasible, st.invalid, st.valid, t);
      std::snprintf(buf, sizeof buf, "  %-22s %6s%% %6s%% %6s%%  %9.3f %9.3f %9.3f\n", cell_name(st.cell).c_str(),
                    tenths_text(t[0]).c_str(), tenths_text(t[1]).c_str(), tenths_text(t[2]).c_str(), st.mean_ms,
                    st.median_ms, st.p99_ms);
      os << buf;
    }
  }
  return os.str();
}

void write_tasks_csv(const EvalRun& run, const std::string& path) {
  std::ofstream f = open_out(path);
  f << "task,y0,xd0,yg,xdg,cell,horizon,objective,margin,solver,status,solver_status,outcome,pair_fail_step,"
       "pair_fail_status,replay,replay_fail_step,replay_fail_status,replay_y,replay_xd,goal_error,iterations,"
       "solve_us,min_margin,max_violation,objective_value,loop_outcome,loop_hops,loop_previous_plan_hops,loop_max_margin_hops,loop_fall_status,loop_y,loop_xd,truth,loss\n";
  for (std::size_t t = 0; t < run.tasks.size(); ++t) {
    const Task& k = run.tasks[t];
    for (std::size_t c = 0; c < run.config.cells.size(); ++c) {
      const Cell& cell = run.config.cells[c];
      for (std::size_t s = 0; s < run.config.solvers.size(); ++s) {
        const Result& r = run.at(t, c, s);
        const Judgement& j = r.judgement;
        f << k.id << ',' << host::format_double(k.y0) << ',' << host::format_double(k.xd0) << ','
          << host::format_double(k.yg) << ',' << host::format_double(k.xdg) << ',' << cell_name(cell) << ','
          << cell.horizon << ',' << (cell.objective == PlannerObjective::state ? "state" : "none") << ','
          << (cell.margin ? "on" : "off") << ',' << to_string(run.config.solvers[s]) << ','
          << fmp::to_string(r.plan.status) << ',' << r.solver_status << ',' << to_string(j.outcome) << ','
          << j.pair_fail_step << ',' << (j.pair_fail_step < 0 ? "" : sim::to_string(j.pair_fail_status)) << ','
          << (j.replay_ok ? "ok" : "fails") << ',' << j.replay_fail_step << ','
          << (j.replay_ok ? "" : sim::to_string(j.replay_fail_status)) << ','
          << (j.replay_ok ? fmt("%.9g", j.replay_y) : "") << ',' << (j.replay_ok ? fmt("%.9g", j.replay_xd) : "")
          << ',' << (std::isfinite(j.goal_error) ? fmt("%.9g", j.goal_error) : "") << ',' << r.plan.iterations
          << ',' << fmt("%.1f", r.solve_us) << ',' << fmt("%.9g", r.plan.min_margin) << ','
          << fmt("%.3g", r.plan.max_violation) << ',' << fmt("%.9g", r.plan.objective) << ',';
        const bool ran = r.loop.outcome != LoopOutcome::not_run;
        f << to_string(r.loop.outcome) << ',' << (ran ? std::to_string(r.loop.hops) : "") << ','
          << (ran ? std::to_string(r.loop.previous_plan_hops) : "") << ','
          << (ran ? std::to_string(r.loop.max_margin_hops) : "") << ','
          << (r.loop.outcome == LoopOutcome::fell ? sim::to_string(r.loop.fall_status) : "") << ','
          << (ran ? fmt("%.9g", r.loop.y) : "") << ',' << (ran ? fmt("%.9g", r.loop.xd) : "") << ',';
        const feasibility::Result* truth = run.truth_of(t, cell.horizon);
        f << (truth ? feasibility::to_string(truth->verdict) : "") << ',' << to_string(r.loss) << '\n';
      }
    }
  }
}

void write_summary_json(const EvalRun& run, const std::string& path) {
  using nlohmann::json;
  json j;
  j["tasks"] = run.tasks.size();
  j["seed"] = run.config.seed;
  j["epsilon"] = run.config.epsilon;
  j["fallback_epsilon"] = std::isnan(run.config.fallback_epsilon) ? run.config.epsilon : run.config.fallback_epsilon;
  // GoalMode::box planners (the SQP's cells): [dy, dxd]; [0, 0] is the exact goal.
  const Cell first = run.config.cells.empty() ? Cell{} : run.config.cells.front();
  j["goal_tolerance"] = {first.goal_tolerance_y, first.goal_tolerance_xd};
  j["threads"] = run.config.threads;
  j["wall_seconds"] = run.wall_seconds;
  j["robot"] = {{"name", run.config.robot.name}, {"hash", "fnv1a64:" + robot::hash_hex(run.config.robot.hash)}};
  j["goal_error"] = "H-norm sqrt(" + fmt("%g", run.config.robot.objective_y) + " dy^2 + " +
                    fmt("%g", run.config.robot.objective_xd) + " dxd^2) of the open-loop replay's s_N - goal";
  j["formulation"] = "scaled variables u in [-1,1] (FootstepNlp::evaluate), both solvers";
  json cells = json::array();
  for (std::size_t s = 0; s < run.config.solvers.size(); ++s)
    for (const CellStats& st : run.stats(s)) {
      int t[3];
      percent_tenths(st.infeasible, st.invalid, st.valid, t);
      const PaperEntry p = paper_entry(st.cell);
      json c;
      c["solver"] = to_string(st.solver);
      c["cell"] = cell_name(st.cell);
      c["horizon"] = st.cell.horizon;
      c["objective"] = st.cell.objective == PlannerObjective::state ? "state" : "none";
      c["margin"] = st.cell.margin;
      c["tasks"] = st.tasks;
      c["infeasible"] = st.infeasible;
      c["invalid"] = st.invalid;
      c["valid"] = st.valid;
      c["infeasible_pct"] = t[0] / 10.0;
      c["invalid_pct"] = t[1] / 10.0;
      c["valid_pct"] = t[2] / 10.0;
      c["valid_but_replay_fails"] = st.valid_replay_failed;
      c["iteration_limit"] = st.iteration_limit;
      c["solve_ms"] = {{"mean", st.mean_ms}, {"median", st.median_ms}, {"p99", st.p99_ms}};
      c["median_iterations"] = st.median_iterations;
      c["median_goal_error"] = std::isfinite(st.median_goal_error) ? json(st.median_goal_error) : json(nullptr);
      if (st.loop_run > 0)
        c["closed_loop"] = {{"tasks", st.loop_run},    {"reached", st.loop_reached}, {"missed", st.loop_missed},
                            {"fell", st.loop_fell},    {"gave_up", st.loop_gave_up},
                            {"previous_plan_hops", st.loop_previous_plan_hops},
                            {"max_margin_hops", st.loop_max_margin_hops},
                            {"reached_pct", 100.0 * st.loop_reached / st.loop_run}};
      if (st.truth_run > 0)
        c["ground_truth"] = {{"tasks", st.truth_run},
                             {"truly_feasible", st.truly_feasible},
                             {"valid_and_feasible", st.valid_and_feasible},
                             {"valid_over_feasible_pct", st.truly_feasible > 0 ? 100.0 * st.valid_and_feasible / st.truly_feasible : 0.0},
                             {"reached_and_feasible", st.reached_and_feasible},
                             {"lost", {{"margin", st.lost_margin}, {"return_map", st.lost_return_map},
                                       {"local", st.lost_local}, {"invalid", st.lost_invalid}}},
                             {"valid_without_witness", st.valid_not_found}};
      c["paper"] = {{"infeasible_pct", p.infeasible}, {"invalid_pct", p.invalid}, {"valid_pct", p.valid},
                    {"mean_s", p.mean_s}};
      cells.push_back(c);
    }
  j["cells"] = cells;
  const int si = run.solver_slot(SolverKind::sqp), ii = run.solver_slot(SolverKind::ipopt);
  if (si >= 0 && ii >= 0) {
    json ratios = json::object();
    const auto sq = run.stats(std::size_t(si)), ip = run.stats(std::size_t(ii));
    for (std::size_t c = 0; c < sq.size(); ++c) ratios[cell_name(sq[c].cell)] = ip[c].median_ms / sq[c].median_ms;
    j["median_time_ratio_ipopt_over_sqp"] = ratios;
  }
  std::ofstream f = open_out(path);
  f << j.dump(2) << '\n';
}

int find_fig5_task(const EvalRun& run, std::size_t solver, int horizon, int& margin_cell, int& plain_cell) {
  for (PlannerObjective o : {PlannerObjective::state, PlannerObjective::none}) {
    const int mc = run.cell_slot({horizon, o, true}), pc = run.cell_slot({horizon, o, false});
    if (mc < 0 || pc < 0) continue;
    int best = -1;
    double best_score = -1;
    for (std::size_t t = 0; t < run.tasks.size(); ++t) {
      const Judgement& jm = run.at(t, std::size_t(mc), solver).judgement;
      const Judgement& jp = run.at(t, std::size_t(pc), solver).judgement;
      if (jm.outcome != Outcome::valid || !jm.replay_ok || jp.outcome != Outcome::invalid) continue;
      // Hard: a large change of state asked; prefer no-margin plans whose replay fails too.
      const Task& k = run.tasks[t];
      const double score = goal_norm(k.yg - k.y0, k.xdg - k.xd0, run.config.robot) + (jp.replay_ok ? 0.0 : 10.0);
      if (score > best_score) {
        best_score = score;
        best = int(t);
      }
    }
    if (best >= 0) {
      margin_cell = mc;
      plain_cell = pc;
      return best;
    }
  }
  return -1;
}

namespace {
struct ReplayTrace {
  std::vector<sim::TrajectoryPoint> points;
  std::vector<double> feet;  // simulated footholds
  int fail_step = -1;
  sim::StepStatus fail = sim::StepStatus::valid;
  double fail_x = 0, fail_y = 0, fail_foot_x = 0, fail_foot_y = 0;
};

ReplayTrace replay_trace(const host::PlanRecord& p, const sim::Params& params) {
  ReplayTrace tr;
  double x = 0, t = 0, y = p.y[0], xd = p.xd[0];
  for (int n = 0; n < p.horizon; ++n) {
    std::vector<sim::TrajectoryPoint> pts;
    const sim::StepResult r = sim::step(params, y, xd, p.alpha[n], p.dL[n], sim::TrajectoryRequest{&pts, 0.01, x, t});
    tr.points.insert(tr.points.end(), pts.begin(), pts.end());
    if (r.status != sim::StepStatus::valid) {
      tr.fail_step = n;
      tr.fail = r.status;
      tr.fail_x = pts.empty() ? x : pts.back().x;
      tr.fail_y = pts.empty() ? y : pts.back().y;
      tr.fail_foot_x = pts.empty() ? x : pts.back().foot_x;
      tr.fail_foot_y = pts.empty() ? y : pts.back().foot_y;
      if (std::isfinite(r.foot_x) && r.status != sim::StepStatus::no_touchdown) tr.feet.push_back(x + r.foot_x);
      break;
    }
    tr.feet.push_back(x + r.foot_x);
    x += r.dx;
    t += r.t_touchdown + r.t_stance + r.t_apex;
    y = r.y1;
    xd = r.xd1;
  }
  return tr;
}

void write_trace(const ReplayTrace& tr, const host::PlanRecord& p, const std::string& stem) {
  {
    std::ofstream f = open_out(stem + "_path.dat");
    f << "# t x y foot_x foot_y phase\n";
    for (const auto& q : tr.points)
      f << q.t << ' ' << q.x << ' ' << q.y << ' ' << q.foot_x << ' ' << q.foot_y << ' ' << int(q.phase) << '\n';
  }
  {
    std::ofstream f = open_out(stem + "_feet.dat");
    f << "# simulated foothold x, 0\n";
    for (double x : tr.feet) f << x << " 0\n";
  }
  {
    std::ofstream f = open_out(stem + "_planned_feet.dat");
    f << "# planned foothold x (from the learned model), 0\n";
    for (double x : p.footsteps) f << x << " 0\n";
  }
  {
    std::ofstream f = open_out(stem + "_fail.dat");
    f << "# failure point x y, leg vector to the foot dx dy\n";
    if (tr.fail_step >= 0)
      f << tr.fail_x << ' ' << tr.fail_y << ' ' << tr.fail_foot_x - tr.fail_x << ' ' << tr.fail_foot_y - tr.fail_y << '\n';
  }
}

std::string describe(const char* name, const Result& r, const ReplayTrace& tr) {
  std::string s = std::string(name) + ": " + to_string(r.judgement.outcome);
  if (r.judgement.pair_fail_step >= 0)
    s += ", planned pair " + std::to_string(r.judgement.pair_fail_step + 1) + " " +
         sim::to_string(r.judgement.pair_fail_status);
  if (tr.fail_step >= 0)
    s += ", replay fails at step " + std::to_string(tr.fail_step + 1) + " (" + sim::to_string(tr.fail) + ")";
  else
    s += ", replay completes";
  return s;
}
}  // namespace

std::string write_fig5(const EvalRun& run, std::size_t solver, int task, int margin_cell, int plain_cell,
                       const std::string& dir, bool run_gnuplot) {
  if (task < 0 || std::size_t(task) >= run.tasks.size()) return "no task";
  const Result& rm = run.at(std::size_t(task), std::size_t(margin_cell), solver);
  const Result& rp = run.at(std::size_t(task), std::size_t(plain_cell), solver);
  const ReplayTrace tm = replay_trace(rm.plan, run.config.robot.params), tp = replay_trace(rp.plan, run.config.robot.params);
  try {
    write_trace(tm, rm.plan, dir + "/fig5_margin");
    write_trace(tp, rp.plan, dir + "/fig5_no_margin");
  } catch (const std::exception& e) {
    return e.what();
  }
  double xmin = 0, xmax = 0;
  for (const ReplayTrace* tr : {&tm, &tp}) {
    for (const auto& q : tr->points) {
      xmin = std::min({xmin, q.x, q.foot_x});
      xmax = std::max({xmax, q.x, q.foot_x});
    }
  }
  const Task& k = run.tasks[std::size_t(task)];
  const Cell& cell = run.config.cells[std::size_t(margin_cell)];
  char task_text[256];
  std::snprintf(task_text, sizeof task_text, "task %d: (y, xd) = (%.3f, %.3f) -> (%.3f, %.3f), N = %d, %s, %s", k.id,
                k.y0, k.xd0, k.yg, k.xdg, cell.horizon,
                cell.objective == PlannerObjective::state ? "state objective" : "no objective",
                to_string(run.config.solvers[solver]));
  const std::string script = dir + "/fig5.gp";
  {
    std::ofstream f(script);
    if (!f) return "cannot write " + script;
    f << "set terminal pngcairo size 1100,800 font ',10' noenhanced\n"
      << "set output '" << dir << "/fig5.png'\n"
      << "set multiplot layout 2,1 title \"" << task_text << "\\nboth plans replayed open loop in the true simulator\"\n"
      << "set xlabel 'x'\nset ylabel 'y'\nset grid\nset key outside right\nset yrange [-0.05:1.35]\n"
      << "set xrange [" << xmin - 0.1 << ":" << xmax + 0.1 << "]\n";
    auto panel = [&](const char* name, const std::string& stem, const Result& r, const ReplayTrace& tr) {
      f << "set title \"" << describe(name, r, tr) << "\"\n";
      f << "plot 0 with lines lc rgb 'black' notitle, "
        << "'" << stem << "_path.dat' using 2:3 with lines lw 2 lc rgb '#1f77b4' title 'body path', "
        << "'" << stem << "_path.dat' using ($6==1||$6==2 ? $4 : 1/0):5 with points pt 7 ps 0.3 lc rgb '#999999' notitle, "
        << "'" << stem << "_feet.dat' using 1:2 with points pt 9 ps 2 lc rgb '#2ca02c' title 'simulated footholds', "
        << "'" << stem << "_planned_feet.dat' using 1:2 with points pt 6 ps 2 lc rgb '#ff7f0e' title 'planned footholds'";
      if (tr.fail_step >= 0)
        f << ", '" << stem << "_fail.dat' using 1:2:3:4 with vectors nohead lw 2 lc rgb 'red' title 'leg at failure'"
          << ", '" << stem << "_fail.dat' using 1:2 with points pt 2 ps 4 lw 3 lc rgb 'red' title 'failure: "
          << sim::to_string(tr.fail) << " (step " << tr.fail_step + 1 << ")'";
      f << "\n";
    };
    panel("with failure margin", dir + "/fig5_margin", rm, tm);
    panel("without failure margin", dir + "/fig5_no_margin", rp, tp);
    f << "unset multiplot\n";
  }
  if (!run_gnuplot) return "";
  const std::string cmd = "gnuplot '" + script + "'";
  if (std::system(cmd.c_str()) != 0) return "gnuplot failed (is gnuplot installed?)";
  return "";
}

}  // namespace fmp::eval
