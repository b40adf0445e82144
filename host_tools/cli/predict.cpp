// predict: the committed learned models on the command line, through the firmware's inference.
//   predict [--precision double|float] [--threads N]
// CSV rows y,xd,alpha,dL on stdin (optional header) -> dx,y1,xd1,margin per row: the return map
// P (next apex relative to this one) and the failure margin M, as the planner evaluates them.
#include <iostream>

#include "cli/args.hpp"
#include "cli/tool.hpp"
#include "common/csv.hpp"
#include "fmp/mlp.hpp"
#include "fmp/models/failure_margin.hpp"
#include "fmp/models/return_map.hpp"

using namespace fmp;

namespace {

const char* kUsage =
    "usage: predict [--precision double|float] [--threads N] < rows.csv\n"
    "Reads CSV rows y,xd,alpha,dL (optional header) and writes dx,y1,xd1,margin per row: the\n"
    "committed return map P and failure margin M, evaluated by the firmware's inference.\n";

template <typename Scalar>
int run(unsigned threads) {
  const Mlp<Scalar, models::ReturnMapModel> return_map;
  const Mlp<Scalar, models::FailureMarginModel> margin;
  return host::run_csv_filter(
      std::cin, std::cout, std::cerr, "predict", {"y", "xd", "alpha", "dL"}, "dx,y1,xd1,margin",
      [&](const std::vector<double>& r) {
        Eigen::Matrix<Scalar, 4, 1> x;
        for (int i = 0; i < 4; ++i) x(i) = Scalar(r[std::size_t(i)]);
        Eigen::Matrix<Scalar, 3, 1> p;
        Eigen::Matrix<Scalar, 1, 1> m;
        // The CSV reader passes finite rows only; a network can still overflow far outside the
        // box, and then the row says so rather than printing a number.
        if (return_map.evaluate(x, p) != Status::solved || margin.evaluate(x, m) != Status::solved)
          return std::string("nan,nan,nan,nan");
        return host::format_double(double(p(0))) + ',' + host::format_double(double(p(1))) + ',' +
               host::format_double(double(p(2))) + ',' + host::format_double(double(m(0)));
      },
      threads);
}

}  // namespace

int main(int argc, char** argv) {
  return host::run_tool("predict", kUsage, argc, argv, [&] {
    const host::Args args(argc, argv, 1, {"precision", "threads"});
    const unsigned threads = static_cast<unsigned>(args.integer("threads", 0, 0, 256));
    const std::string precision = args.str("precision", "double");
    if (precision == "double") return run<double>(threads);
    if (precision == "float") return run<float>(threads);
    throw host::UsageError("--precision must be 'double' or 'float'");
  });
}
