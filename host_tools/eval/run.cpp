#include "eval/run.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include <stdexcept>
#include <string>

#include "common/csv.hpp"

namespace fmp::eval {

Result solve_and_judge(const Task& t, const Cell& c, SolverKind s, double epsilon, const IpoptOptions& ipopt,
                       const robot::Model& robot, bool closed_loop, double fallback_epsilon) {
  const PlannerSettings<double> settings = cell_settings(c, epsilon);
  Result r;
  if (s == SolverKind::sqp) {
    r.plan = host::plan_task<double>(c.horizon, settings, t.y0, t.xd0, t.yg, t.xdg);
    r.solver_status = to_string(r.plan.status);
    r.solve_us = double(r.plan.solve_us);
  } else {
    IpoptPlan p = ipopt_plan(c.horizon, settings, t.y0, t.xd0, t.yg, t.xdg, ipopt);
    r.plan = std::move(p.plan);
    r.solver_status = p.ipopt_status;
    r.solve_us = p.solve_us;
  }
  r.judgement = judge(r.plan, r.plan.status == Status::solved, t.yg, t.xdg, robot);
  if (closed_loop && s == SolverKind::sqp) r.loop = run_closed_loop(t, c, epsilon, robot, fallback_epsilon);
  return r;
}

int EvalRun::solver_slot(SolverKind s) const {
  for (std::size_t i = 0; i < config.solvers.size(); ++i)
    if (config.solvers[i] == s) return int(i);
  return -1;
}

int EvalRun::cell_slot(const Cell& c) const {
  for (std::size_t i = 0; i < config.cells.size(); ++i) {
    const Cell& d = config.cells[i];
    if (d.horizon == c.horizon && d.objective == c.objective && d.margin == c.margin) return int(i);
  }
  return -1;
}

std::vector<CellStats> EvalRun::stats(std::size_t solver) const {
  std::vector<CellStats> out;
  for (std::size_t c = 0; c < config.cells.size(); ++c) {
    std::vector<const Result*> rs;
    std::vector<const feasibility::Result*> ts;
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      rs.push_back(&at(t, c, solver));
      ts.push_back(truth_of(t, config.cells[c].horizon));
    }
    out.push_back(summarize(config.cells[c], config.solvers[solver], rs, ts));
  }
  return out;
}

namespace {

// Binary (de)serialisation of a Result, for the worker processes.
struct Writer {
  std::FILE* f;
  bool ok = true;
  void raw(const void* p, std::size_t n) { ok = ok && std::fwrite(p, 1, n, f) == n; }
  template <class T>
  void put(const T& v) { raw(&v, sizeof v); }
  void vec(const std::vector<double>& v) {
    put(std::uint32_t(v.size()));
    if (!v.empty()) raw(v.data(), v.size() * sizeof(double));
  }
  void str(const std::string& s) {
    put(std::uint32_t(s.size()));
    raw(s.data(), s.size());
  }
};
struct Reader {
  std::FILE* f;
  bool ok = true;
  void raw(void* p, std::size_t n) { ok = ok && std::fread(p, 1, n, f) == n; }
  template <class T>
  void get(T& v) { raw(&v, sizeof v); }
  void vec(std::vector<double>& v) {
    std::uint32_t n = 0;
    get(n);
    if (!ok || n > 64) { ok = false; return; }
    v.resize(n);
    if (n) raw(v.data(), n * sizeof(double));
  }
  void str(std::string& s) {
    std::uint32_t n = 0;
    get(n);
    if (!ok || n > 256) { ok = false; return; }
    s.resize(n);
    if (n) raw(&s[0], n);
  }
};

void write_result(Writer& w, const Result& r) {
  const host::PlanRecord& p = r.plan;
  w.put(p.status);
  w.put(p.horizon);
  w.vec(p.y); w.vec(p.xd); w.vec(p.alpha); w.vec(p.dL); w.vec(p.margins); w.vec(p.footsteps);
  w.put(p.min_margin); w.put(p.max_violation); w.put(p.objective); w.put(p.iterations); w.put(p.solve_us);
  w.str(r.solver_status);
  const Judgement& j = r.judgement;
  w.put(j.outcome); w.put(j.pair_fail_step); w.put(j.pair_fail_status); w.put(j.replay_ok);
  w.put(j.replay_fail_step); w.put(j.replay_fail_status); w.put(j.replay_y); w.put(j.replay_xd);
  w.put(j.goal_error);
  w.put(r.solve_us);
  w.put(r.loop.outcome); w.put(r.loop.hops); w.put(r.loop.previous_plan_hops); w.put(r.loop.max_margin_hops); w.put(r.loop.fall_status); w.put(r.loop.y); w.put(r.loop.xd);
  w.vec(r.loop.alpha); w.vec(r.loop.dL);
}

void read_result(Reader& rd, Result& r) {
  host::PlanRecord& p = r.plan;
  rd.get(p.status);
  rd.get(p.horizon);
  rd.vec(p.y); rd.vec(p.xd); rd.vec(p.alpha); rd.vec(p.dL); rd.vec(p.margins); rd.vec(p.footsteps);
  rd.get(p.min_margin); rd.get(p.max_violation); rd.get(p.objective); rd.get(p.iterations); rd.get(p.solve_us);
  rd.str(r.solver_status);
  Judgement& j = r.judgement;
  rd.get(j.outcome); rd.get(j.pair_fail_step); rd.get(j.pair_fail_status); rd.get(j.replay_ok);
  rd.get(j.replay_fail_step); rd.get(j.replay_fail_status); rd.get(j.replay_y); rd.get(j.replay_xd);
  rd.get(j.goal_error);
  rd.get(r.solve_us);
  rd.get(r.loop.outcome); rd.get(r.loop.hops); rd.get(r.loop.previous_plan_hops); rd.get(r.loop.max_margin_hops); rd.get(r.loop.fall_status); rd.get(r.loop.y); rd.get(r.loop.xd);
  rd.vec(r.loop.alpha); rd.vec(r.loop.dL);
}

void solve_task(EvalRun& run, const EvalConfig& config, const std::vector<Task>& tasks, std::size_t t) {
  for (std::size_t c = 0; c < config.cells.size(); ++c)
    for (std::size_t s = 0; s < config.solvers.size(); ++s)
      run.results[run.index(t, c, s)] =
          solve_and_judge(tasks[t], config.cells[c], config.solvers[s], config.epsilon, config.ipopt, config.robot,
                          config.closed_loop, config.fallback_epsilon);
}

// Ipopt 3.11's MUMPS is not thread-safe, so with Ipopt the workers are processes: worker k
// solves tasks k, k + K, ... (all cells and solvers, single-threaded) and hands its results
// back through a temporary file. Returns false if the processes could not be used.
bool run_in_processes(EvalRun& run, const EvalConfig& config, const std::vector<Task>& tasks, unsigned workers) {
  std::vector<std::FILE*> files(workers, nullptr);
  std::vector<pid_t> pids(workers, -1);
  for (unsigned k = 0; k < workers; ++k) {
    files[k] = std::tmpfile();
    if (!files[k]) return false;
  }
  std::fflush(nullptr);
  for (unsigned k = 0; k < workers; ++k) {
    const pid_t pid = fork();
    if (pid < 0) {
      for (unsigned j = 0; j < k; ++j) waitpid(pids[j], nullptr, 0);
      return false;
    }
    if (pid == 0) {  // worker
      Writer w{files[k]};
      std::size_t done = 0;
      for (std::size_t t = k; t < tasks.size(); t += workers) {
        solve_task(run, config, tasks, t);
        for (std::size_t c = 0; c < config.cells.size(); ++c)
          for (std::size_t s = 0; s < config.solvers.size(); ++s) write_result(w, run.at(t, c, s));
        ++done;
        if (k == 0 && config.progress) config.progress(std::min(tasks.size(), done * workers));
      }
      std::fflush(files[k]);
      std::fflush(nullptr);
      _exit(w.ok ? 0 : 3);
    }
    pids[k] = pid;
  }
  bool ok = true;
  for (unsigned k = 0; k < workers; ++k) {
    int status = 0;
    if (waitpid(pids[k], &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) ok = false;
  }
  if (!ok) throw std::runtime_error("an evaluation worker process failed");
  for (unsigned k = 0; k < workers; ++k) {
    std::rewind(files[k]);
    Reader rd{files[k]};
    for (std::size_t t = k; t < tasks.size(); t += workers)
      for (std::size_t c = 0; c < config.cells.size(); ++c)
        for (std::size_t s = 0; s < config.solvers.size(); ++s) read_result(rd, run.results[run.index(t, c, s)]);
    std::fclose(files[k]);
    if (!rd.ok) throw std::runtime_error("could not read an evaluation worker's results");
  }
  return true;
}

// The ground truth of every task for every horizon of the cells (threads: the search uses the
// SQP planner only, which is thread-safe), then the cause of every feasible task that was lost.
void decide_ground_truth(EvalRun& run, const EvalConfig& config) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t stride = std::size_t(host::kMaxHorizon + 1);
  run.truth.assign(run.tasks.size() * stride, feasibility::Result{});
  run.truth_done.assign(run.tasks.size() * stride, false);
  std::vector<int> horizons;
  for (const Cell& c : config.cells)
    if (std::find(horizons.begin(), horizons.end(), c.horizon) == horizons.end()) horizons.push_back(c.horizon);
  for (int h : horizons)
    for (std::size_t t = 0; t < run.tasks.size(); ++t) run.truth_done[t * stride + std::size_t(h)] = true;
  feasibility::Settings settings = config.feasibility;
  settings.robot = config.robot;
  parallel_tasks(run.tasks.size() * horizons.size(), config.threads, [&](std::size_t k) {
    const std::size_t t = k / horizons.size();
    const int h = horizons[k % horizons.size()];
    const Task& task = run.tasks[t];
    run.truth[t * stride + std::size_t(h)] =
        feasibility::decide(task.y0, task.xd0, task.yg, task.xdg, h, settings);
  });
  for (std::size_t t = 0; t < run.tasks.size(); ++t)
    for (std::size_t c = 0; c < config.cells.size(); ++c)
      for (std::size_t s = 0; s < config.solvers.size(); ++s) {
        Result& r = run.results[run.index(t, c, s)];
        const Task& task = run.tasks[t];
        r.loss = classify_loss(r.judgement, *run.truth_of(t, config.cells[c].horizon), config.cells[c],
                               config.epsilon, task.y0, task.xd0, task.yg, task.xdg, config.robot);
      }
  run.truth_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

EvalRun run_evaluation(const EvalConfig& config) {
  return run_evaluation(config, draw_tasks(config.tasks, config.seed, config.robot));
}

EvalRun run_evaluation(const EvalConfig& config, const std::vector<Task>& tasks) {
  // The planners are compiled with this build's models: judging them by another robot's
  // simulator would measure nothing.
  if (config.robot.hash != models::FailureMarginModel::robot.hash)
    throw std::runtime_error("the robot " + config.robot.name + " is not the one this build's models were trained for (" +
                             models::FailureMarginModel::robot.name + ")");
  for (SolverKind s : config.solvers)
    if (s == SolverKind::ipopt && !ipopt_available())
      throw std::runtime_error("the Ipopt solver is not available in this build");
  for (SolverKind s : config.solvers)
    for (const Cell& c : config.cells)
      if (s == SolverKind::ipopt && (c.goal_tolerance_y > 0 || c.goal_tolerance_xd > 0))
        throw std::runtime_error("the Ipopt reference plans to exact goals only (cell " + cell_name(c) +
                                 " has a goal tolerance)");
  EvalRun run;
  run.config = config;
  run.config.tasks = tasks.size();
  run.tasks = tasks;
  run.results.resize(tasks.size() * config.cells.size() * config.solvers.size());
  std::mutex progress_mutex;
  std::size_t done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  // One task per work item: all its cells and solvers, interleaved (cell by cell, every solver),
  // so the machine's load affects the solvers alike.
  bool with_ipopt = false;
  for (SolverKind s : config.solvers) with_ipopt = with_ipopt || s == SolverKind::ipopt;
  unsigned workers = host::resolve_threads(config.threads);
  if (workers > tasks.size()) workers = unsigned(tasks.size());
  if (with_ipopt && workers > 1) {
    if (!run_in_processes(run, config, tasks, workers)) workers = 1;  // no fork: one thread
  }
  if (!with_ipopt || workers <= 1)
    parallel_tasks(tasks.size(), with_ipopt ? 1 : config.threads, [&](std::size_t t) {
      solve_task(run, config, tasks, t);
      if (config.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        config.progress(++done);
      }
    });
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (config.ground_truth) decide_ground_truth(run, config);
  return run;
}

}  // namespace fmp::eval
