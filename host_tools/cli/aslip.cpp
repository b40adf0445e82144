// aslip: the aSLIP simulator on the command line.
//   aslip step [--robot FILE] [--si] [--threads N]   CSV y,xd,alpha,dL on stdin -> one step per row
//   aslip trajectory [--robot FILE] [--si] --y Y --xd XD --alpha A --dL D [--hops K] [--dt DT]
//                    [--out F.csv] [--plot F.png]
#include <atomic>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cli/args.hpp"
#include "cli/robot_option.hpp"
#include "cli/tool.hpp"
#include "common/csv.hpp"
#include "sim/aslip.hpp"

using namespace fmp;

namespace {

const char* kUsage =
    "usage:\n"
    "  aslip step [--robot FILE] [--si] [--threads N]\n"
    "      reads CSV rows y,xd,alpha,dL (optional header) on stdin, writes\n"
    "      status,dx,y1,xd1,t_touchdown,t_stance,t_apex per row\n"
    "  aslip trajectory [--robot FILE] [--si] --y Y --xd XD --alpha A --dL D [--hops K] [--dt DT]\n"
    "                   [--out FILE.csv] [--plot FILE.png]\n"
    "      simulates K hops (default 1) with the same action, writes the dense trajectory;\n"
    "      exit 2 when a hop fails (the trajectory up to the failure is written)\n"
    "--robot FILE: the robot description (default: the paper's, robots/aslip-paper.json).\n"
    "Values are in the model's units (lengths / L0, speeds / sqrt(g L0), times / sqrt(L0 / g),\n"
    "forces / (m g)); with --si they are read and written in SI (m, m/s, s, N; angles in rad).\n";

int cmd_step(int argc, char** argv) {
  host::Args args(argc, argv, 2, {"threads", "robot"}, {"si"});
  const unsigned threads = static_cast<unsigned>(args.integer("threads", 0, 0, 256));
  const robot::Description description = host::robot_option(args);
  const robot::Model robot = robot::nondimensional(description);
  const robot::SiScales u = robot::SiScales::of(description, args.has("si"));
  std::atomic<long> outside{0};
  const int rc = host::run_csv_filter(
      std::cin, std::cout, std::cerr, "aslip step", {"y", "xd", "alpha", "dL"},
      "status,dx,y1,xd1,t_touchdown,t_stance,t_apex",
      [&](const std::vector<double>& r) {
        const double y = r[0] / u.length, xd = r[1] / u.speed, alpha = r[2], dL = r[3] / u.length;
        const auto s = sim::step(robot.params, y, xd, alpha, dL);
        if (!robot.contains(y, xd, alpha, dL)) outside.fetch_add(1, std::memory_order_relaxed);
        std::string line = sim::to_string(s.status);
        if (s.status != sim::StepStatus::valid) return line + ",,,,,,";
        for (double v : {s.dx * u.length, s.y1 * u.length, s.xd1 * u.speed, s.t_touchdown * u.time,
                         s.t_stance * u.time, s.t_apex * u.time})
          line += ',' + host::format_double(v);
        return line;
      },
      threads);
  if (outside.load() > 0)
    std::cerr << "aslip step: note: " << outside.load() << " row(s) outside the state-action box of "
              << description.name << " were simulated anyway\n";
  return rc;
}

void write_plot(const std::string& csv, const std::string& png, bool si) {
  const std::string script = png + ".gp";
  {
    std::ofstream g(script);
    g << "set terminal pngcairo size 1200,800 font ',10'\n"
      << "set output '" << png << "'\n"
      << "set datafile separator ','\n"
      << "set multiplot layout 2,1 title 'aSLIP hops'\n"
      << (si ? "set xlabel 'x [m]'; set ylabel 'y [m]'; set size ratio -1; set grid\n"
             : "set xlabel 'x [l0]'; set ylabel 'y [l0]'; set size ratio -1; set grid\n")
      << "set key outside right\n"
      // Leg segments at touchdown (event rows flagged 1) and liftoff (2).
      << "plot '" << csv << "' skip 1 using 4:5 with lines lw 2 title 'body', \\\n"
      << "     '' skip 1 using ($13==1?$4:1/0):5:($8-$4):($9-$5) with vectors nohead lw 2 lc rgb "
         "'#2a9d8f' title 'leg at touchdown', \\\n"
      << "     '' skip 1 using ($13==2?$4:1/0):5:($8-$4):($9-$5) with vectors nohead lw 2 lc rgb "
         "'#e76f51' title 'leg at liftoff', \\\n"
      << "     '' skip 1 using ($13==1?$8:1/0):9 with points pt 7 lc rgb 'black' title 'foothold'\n"
      << (si ? "set size noratio; set xlabel 't [s]'; set ylabel 'leg force [N]'\n"
             : "set size noratio; set xlabel 't [sqrt(l0/g)]'; set ylabel 'leg force [mg]'\n")
      << "plot '" << csv << "' skip 1 using 1:11 with lines lw 2 title 'leg force'\n"
      << "unset multiplot\n";
  }
  const std::string cmd = "gnuplot '" + script + "'";
  const int rc = std::system(cmd.c_str());
  std::remove(script.c_str());
  if (rc != 0) throw host::JobError("trajectory: gnuplot failed (is gnuplot installed?)");
}

int cmd_trajectory(int argc, char** argv) {
  host::Args args(argc, argv, 2, {"y", "xd", "alpha", "dL", "hops", "dt", "out", "plot", "robot"}, {"si"});
  const robot::Description description = host::robot_option(args);
  const robot::SiScales u = robot::SiScales::of(description, args.has("si"));
  double y = args.required_number("y") / u.length, xd = args.required_number("xd") / u.speed;
  const double alpha = args.required_number("alpha"), dL = args.required_number("dL") / u.length;
  const long hops = args.integer("hops", 1, 1, 1000);
  const double dt = args.number("dt", 0.01 * u.time) / u.time;
  if (!(dt > 0)) throw host::UsageError("--dt must be positive");
  std::string out = args.str("out");
  if (out.empty() && args.has("plot")) out = args.str("plot") + ".csv";
  std::ofstream file;
  if (!out.empty()) {
    file.open(out);
    if (!file) throw host::JobError("trajectory: cannot write " + out);
  }
  std::ostream& os = out.empty() ? std::cout : file;
  os << "t,phase,hop,x,y,xd,yd,foot_x,foot_y,leg_length,leg_force,status,event\n";
  const sim::Params params = robot::nondimensional(description).params;
  double x = 0, t = 0;
  int rc = 0;
  for (long hop = 0; hop < hops; ++hop) {
    std::vector<sim::TrajectoryPoint> pts;
    sim::TrajectoryRequest req{&pts, dt, x, t};
    const auto r = sim::step(params, y, xd, alpha, dL, req);
    sim::Phase prev = sim::Phase::flight_down;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto& p = pts[i];
      // event: 1 = touchdown (first stance row), 2 = liftoff (last stance row)
      int event = 0;
      const bool stance = p.phase == sim::Phase::compression || p.phase == sim::Phase::extension;
      if (stance && !(prev == sim::Phase::compression || prev == sim::Phase::extension)) event = 1;
      if (stance && (i + 1 == pts.size() || pts[i + 1].phase == sim::Phase::flight_up)) event = 2;
      prev = p.phase;
      os << host::format_double(p.t * u.time) << ',' << sim::to_string(p.phase) << ',' << hop << ','
         << host::format_double(p.x * u.length) << ',' << host::format_double(p.y * u.length) << ','
         << host::format_double(p.xd * u.speed) << ',' << host::format_double(p.yd * u.speed) << ','
         << host::format_double(p.foot_x * u.length) << ',' << host::format_double(p.foot_y * u.length) << ','
         << host::format_double(p.leg_length * u.length) << ',' << host::format_double(p.leg_force * u.force) << ','
         << sim::to_string(r.status) << ',' << event << '\n';
    }
    if (r.status != sim::StepStatus::valid) {
      std::cerr << "aslip trajectory: hop " << hop << " failed: " << sim::to_string(r.status) << '\n';
      rc = host::kExitFailed;
      break;
    }
    x += r.dx;
    t += r.t_touchdown + r.t_stance + r.t_apex;
    y = r.y1;
    xd = r.xd1;
  }
  os.flush();
  if (args.has("plot")) {
    file.close();
    write_plot(out, args.str("plot"), args.has("si"));
    std::cerr << "aslip trajectory: wrote " << out << " and " << args.str("plot") << '\n';
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  return host::run_tool("aslip", kUsage, argc, argv, [&] {
    if (argc < 2) throw host::UsageError("a command is needed: step or trajectory");
    const std::string cmd = argv[1];
    if (cmd == "step") return cmd_step(argc, argv);
    if (cmd == "trajectory") return cmd_trajectory(argc, argv);
    throw host::UsageError("unknown command '" + cmd + "' (step or trajectory)");
  });
}
