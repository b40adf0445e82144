// plan: footstep plans for tasks y0,xd0,yg,xdg (CSV on stdin, optional header), one row each.
//   plan [--horizon N] [--objective state|none] [--margin on|off] [--epsilon E]
//        [--precision double|float] [--max-iter K] [--hessian exact|bfgs] [--threads T]
#include <iostream>

#include "cli/args.hpp"
#include "common/csv.hpp"
#include "planning/planning.hpp"

using namespace fmp;

template <typename Scalar>
int run(const host::Args& args, int horizon, unsigned threads) {
  PlannerSettings<Scalar> s;
  const std::string obj = args.str("objective", "state"), margin = args.str("margin", "on");
  if (obj != "state" && obj != "none") throw std::runtime_error("--objective must be 'state' or 'none'");
  if (margin != "on" && margin != "off") throw std::runtime_error("--margin must be 'on' or 'off'");
  s.objective = obj == "state" ? PlannerObjective::state : PlannerObjective::none;
  s.margin_constraints = margin == "on";
  s.epsilon = Scalar(args.number("epsilon", double(s.epsilon)));
  s.sqp.max_iter = static_cast<int>(args.integer("max-iter", s.sqp.max_iter, 1, 100000));
  const std::string hess = args.str("hessian", s.sqp.hessian == SqpHessian::exact ? "exact" : "bfgs");
  if (hess != "exact" && hess != "bfgs") throw std::runtime_error("--hessian must be 'exact' or 'bfgs'");
  s.sqp.hessian = hess == "exact" ? SqpHessian::exact : SqpHessian::bfgs;
  if (validate(s) != Status::solved) throw std::runtime_error("invalid settings (is --epsilon within [-1, 1]?)");
  return host::run_csv_filter(std::cin, std::cout, std::cerr, "plan", {"y0", "xd0", "yg", "xdg"},
                              host::plan_csv_header(horizon),
                              [&](const std::vector<double>& r) {
                                return host::plan_csv_row(host::plan_task<Scalar>(horizon, s, r[0], r[1], r[2], r[3]));
                              },
                              threads);
}

int main(int argc, char** argv) {
  try {
    host::Args args(argc, argv, 1, {"horizon", "objective", "margin", "epsilon", "precision", "max-iter", "hessian", "threads"},
                    {"help"});
    if (args.has("help")) {
      std::cout << "usage: plan [--horizon 1..6] [--objective state|none] [--margin on|off] [--epsilon E]\n"
                   "            [--precision double|float] [--max-iter K] [--hessian exact|bfgs] [--threads T]\n"
                   "            < tasks.csv\n";
      return 0;
    }
    const int horizon = static_cast<int>(args.integer("horizon", 4, 1, host::kMaxHorizon));
    const unsigned threads = static_cast<unsigned>(args.integer("threads", 0, 0, 256));
    const std::string prec = args.str("precision", "double");
    if (prec == "double") return run<double>(args, horizon, threads);
    if (prec == "float") return run<float>(args, horizon, threads);
    throw std::runtime_error("--precision must be 'double' or 'float'");
  } catch (const std::exception& e) {
    std::cerr << "plan: " << e.what() << '\n';
    return 64;
  }
}
