// The `predict` tool against the generated headers' own self-test vectors: the outputs the
// trainer recorded in double when it exported the models.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "common/csv.hpp"
#include "fmp/models/failure_margin.hpp"
#include "fmp/models/return_map.hpp"

namespace {

struct Run {
  int exit_code = -1;
  std::vector<std::vector<double>> rows;  // parsed output rows (header dropped)
  std::string err;
};

Run predict(const std::string& args, const std::string& input) {
  const std::string base = "predict_test_" + std::to_string(::getpid());
  std::ofstream(base + ".in") << input;
  const std::string cmd = std::string(FMP_BINARY_DIR "/bin/predict ") + args + " < " + base + ".in > " + base +
                          ".out 2> " + base + ".err";
  const int status = std::system(cmd.c_str());
  Run r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream out(base + ".out"), err(base + ".err");
  std::string line;
  std::getline(out, line);
  CHECK(line == "dx,y1,xd1,margin");
  while (std::getline(out, line)) {
    std::vector<double> v;
    for (const std::string& f : fmp::host::split_fields(line)) v.push_back(std::strtod(f.c_str(), nullptr));
    r.rows.push_back(v);
  }
  std::stringstream e;
  e << err.rdbuf();
  r.err = e.str();
  for (const char* ext : {".in", ".out", ".err"}) std::remove((base + ext).c_str());
  return r;
}

// The self-test inputs of Model as CSV rows.
template <class Model>
std::string self_test_rows() {
  std::string s = "y,xd,alpha,dL\n";
  for (int i = 0; i < Model::self_test_count; ++i)
    for (int j = 0; j < 4; ++j) s += fmp::host::format_double(Model::self_test_inputs[i][j]) + (j < 3 ? "," : "\n");
  return s;
}

double rel_err(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

}  // namespace

TEST_CASE("predict reproduces the return map's self-test outputs", "[cli][predict]") {
  using M = fmp::models::ReturnMapModel;
  for (const char* precision : {"double", "float"}) {
    const Run r = predict(std::string("--precision ") + precision, self_test_rows<M>());
    REQUIRE(r.exit_code == 0);
    REQUIRE(int(r.rows.size()) == M::self_test_count);
    const double tol = std::string(precision) == "double" ? 1e-9 : 1e-4;  // the self-test contract (tests/mlp)
    for (int i = 0; i < M::self_test_count; ++i)
      for (int k = 0; k < 3; ++k) CHECK(rel_err(r.rows[std::size_t(i)][std::size_t(k)], M::self_test_outputs[i][k]) <= tol);
  }
}

TEST_CASE("predict reproduces the failure margin's self-test outputs", "[cli][predict]") {
  using M = fmp::models::FailureMarginModel;
  for (const char* precision : {"double", "float"}) {
    const Run r = predict(std::string("--precision ") + precision, self_test_rows<M>());
    REQUIRE(r.exit_code == 0);
    REQUIRE(int(r.rows.size()) == M::self_test_count);
    const double tol = std::string(precision) == "double" ? 1e-9 : 1e-4;  // the self-test contract (tests/mlp)
    for (int i = 0; i < M::self_test_count; ++i) CHECK(rel_err(r.rows[std::size_t(i)][3], M::self_test_outputs[i][0]) <= tol);
  }
}

TEST_CASE("predict stops at a bad row after writing the rows before it", "[cli][predict]") {
  const Run r = predict("", "1.05,0.3,0.0886,0.0414\n1.05,0.3,inf,0.0414\n");
  CHECK(r.exit_code == 1);
  CHECK(r.rows.size() == 1);
  CHECK(r.err.find("line 2, field 'alpha'") != std::string::npos);
}
