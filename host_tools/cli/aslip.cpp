// aslip: the aSLIP simulator on the command line.
//   aslip step [--threads N]        CSV y,xd,alpha,dL on stdin -> one step per row on stdout
//   aslip trajectory --y Y --xd XD --alpha A --dL D [--hops K] [--dt DT] [--out F.csv] [--plot F.png]
#include <atomic>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cli/args.hpp"
#include "cli/tool.hpp"
#include "common/csv.hpp"
#include "sim/aslip.hpp"

using namespace fmp;

namespace {

const char* kUsage =
    "usage:\n"
    "  aslip step [--threads N]\n"
    "      reads CSV rows y,xd,alpha,dL (optional header) on stdin, writes\n"
    "      status,dx,y1,xd1,t_touchdown,t_stance,t_apex per row\n"
    "  aslip trajectory --y Y --xd XD --alpha A --dL D [--hops K] [--dt DT]\n"
    "                   [--out FILE.csv] [--plot FILE.png]\n"
    "      simulates K hops (default 1) with the same action, writes the dense trajectory;\n"
    "      exit 2 when a hop fails (the trajectory up to the failure is written)\n";

int cmd_step(int argc, char** argv) {
  host::Args args(argc, argv, 2, {"threads"});
  const unsigned threads = static_cast<unsigned>(args.integer("threads", 0, 0, 256));
  const sim::Params params;
  std::atomic<long> outside{0};
  const int rc = host::run_csv_filter(
      std::cin, std::cout, std::cerr, "aslip step", {"y", "xd", "alpha", "dL"},
      "status,dx,y1,xd1,t_touchdown,t_stance,t_apex",
      [&](const std::vector<double>& r) {
        const auto s = sim::step(params, r[0], r[1], r[2], r[3]);
        if (s.outside_box) outside.fetch_add(1, std::memory_order_relaxed);
        std::string line = sim::to_string(s.status);
        if (s.status != sim::StepStatus::valid) return line + ",,,,,,";
        for (double v : {s.dx, s.y1, s.xd1, s.t_touchdown, s.t_stance, s.t_apex})
          line += ',' + host::format_double(v);
        return line;
      },
      threads);
  if (outside.load() > 0)
    std::cerr << "aslip step: note: " << outside.load()
              << " row(s) outside the state-action box were simulated anyway\n";
  return rc;
}

void write_plot(const std::string& csv, const std::string& png) {
  const std::string script = png + ".gp";
  {
    std::ofstream g(script);
    g << "set terminal pngcairo size 1200,800 font ',10'\n"
      << "set output '" << png << "'\n"
      << "set datafile separator ','\n"
      << "set multiplot layout 2,1 title 'aSLIP hops'\n"
      << "set xlabel 'x [l0]'; set ylabel 'y [l0]'; set size ratio -1; set grid\n"
      << "set key outside right\n"
      // Leg segments at touchdown (event rows flagged 1) and liftoff (2).
      << "plot '" << csv << "' skip 1 using 4:5 with lines lw 2 title 'body', \\\n"
      << "     '' skip 1 using ($13==1?$4:1/0):5:($8-$4):($9-$5) with vectors nohead lw 2 lc rgb "
         "'#2a9d8f' title 'leg at touchdown', \\\n"
      << "     '' skip 1 using ($13==2?$4:1/0):5:($8-$4):($9-$5) with vectors nohead lw 2 lc rgb "
         "'#e76f51' title 'leg at liftoff', \\\n"
      << "     '' skip 1 using ($13==1?$8:1/0):9 with points pt 7 lc rgb 'black' title 'foothold'\n"
      << "set size noratio; set xlabel 't [sqrt(l0/g)]'; set ylabel 'leg force [mg]'\n"
      << "plot '" << csv << "' skip 1 using 1:11 with lines lw 2 title 'leg force'\n"
      << "unset multiplot\n";
  }
  const std::string cmd = "gnuplot '" + script + "'";
  const int rc = std::system(cmd.c_str());
  std::remove(script.c_str());
  if (rc != 0) throw host::JobError("trajectory: gnuplot failed (is gnuplot installed?)");
}

int cmd_trajectory(int argc, char** argv) {
  host::Args args(argc, argv, 2, {"y", "xd", "alpha", "dL", "hops", "dt", "out", "plot"});
  double y = args.required_number("y"), xd = args.required_number("xd");
  const double alpha = args.required_number("alpha"), dL = args.required_number("dL");
  const long hops = args.integer("hops", 1, 1, 1000);
  const double dt = args.number("dt", 0.01);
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
  const sim::Params params;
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
      os << host::format_double(p.t) << ',' << sim::to_string(p.phase) << ',' << hop << ','
         << host::format_double(p.x) << ',' << host::format_double(p.y) << ','
         << host::format_double(p.xd) << ',' << host::format_double(p.yd) << ','
         << host::format_double(p.foot_x) << ',' << host::format_double(p.foot_y) << ','
         << host::format_double(p.leg_length) << ',' << host::format_double(p.leg_force) << ','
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
    write_plot(out, args.str("plot"));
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
