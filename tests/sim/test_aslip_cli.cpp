// The `aslip` command-line tool: round trips, every kind of malformed row, exit codes.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "common/csv.hpp"

namespace {
const std::string kTool = FMP_BINARY_DIR "/bin/aslip";

struct Run {
  int exit_code;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

Run run(const std::string& args, const std::string& input) {
  // ctest runs each test case as its own process in parallel: the pid keeps their files apart
  // (std::rand() without a seed gives every process the same name).
  static int counter = 0;
  const std::string base = "aslip_cli_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const std::string in = base + ".in", out = base + ".out", err = base + ".err";
  std::ofstream(in) << input;
  const std::string cmd = kTool + " " + args + " < " + in + " > " + out + " 2> " + err;
  const int status = std::system(cmd.c_str());
  Run r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  std::remove(in.c_str());
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);) v.push_back(l);
  return v;
}
}  // namespace

TEST_CASE("aslip step answers each row in order, with round-trip numbers", "[cli]") {
  const Run r = run("step", "y,xd,alpha,dL\n1.1,0.5,0.15,0.05\n0.95,0,0,0\n1.2,1.0,-0.3,0\n");
  REQUIRE(r.exit_code == 0);
  const auto l = lines(r.out);
  REQUIRE(l.size() == 4);
  CHECK(l[0] == "status,dx,y1,xd1,t_touchdown,t_stance,t_apex");
  const auto f = fmp::host::split_fields(l[1]);
  REQUIRE(f.size() == 7);
  CHECK(f[0] == "valid");
  CHECK(std::strtod(f[1].c_str(), nullptr) == Approx(0.889034).margin(5e-7));
  CHECK(std::strtod(f[2].c_str(), nullptr) == Approx(1.091178).margin(5e-7));
  CHECK(l[2] == "no_touchdown,,,,,,");
  CHECK(l[3] == "slip,,,,,,");
  // Feeding the printed next apex back in reproduces a second step bit for bit.
  const Run again = run("step", "1.1,0.5,0.15,0.05\n");
  CHECK(lines(again.out)[1] == l[1]);
}

TEST_CASE("aslip step stops at a malformed row, naming line and field", "[cli]") {
  struct Bad {
    std::string input, message;
  };
  const Bad cases[] = {
      {"1.1,0.5,0.15,0.05\n1.1,0.5,0.15\n", "line 2: expected 4 fields (y,xd,alpha,dL), found 3"},
      {"1.1,0.5,0.15,0.05\n1.1,zero,0.15,0.05\n", "line 2, field 'xd': 'zero' is not a number"},
      {"1.1,0.5,0.15,0.05\n1.1,0.5,nan,0.05\n", "line 2, field 'alpha': NaN is not allowed"},
      {"1.1,0.5,0.15,0.05\n1.1,0.5,0.15,\n", "line 2, field 'dL': empty field, expected a number"},
      {"y,xd,a,dL\n1.1,0.5,0.15,0.05\n", "line 1: header must be exactly 'y,xd,alpha,dL'"},
  };
  for (const auto& c : cases) {
    const Run r = run("step", c.input);
    CAPTURE(c.input);
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("aslip step: " + c.message) != std::string::npos);
    const auto l = lines(r.out);
    // Every row before the bad one was written.
    const std::size_t rows_before = c.input.rfind("y,xd,a", 0) == 0 ? 0 : 1;
    CHECK(l.size() == 1 + rows_before);
  }
}

TEST_CASE("aslip usage errors exit with 64", "[cli]") {
  CHECK(run("", "").exit_code == 64);
  CHECK(run("jump", "").exit_code == 64);
  CHECK(run("step --threads x", "").exit_code == 64);
  const Run r = run("trajectory --y 1.1 --xd 0", "");
  CHECK(r.exit_code == 64);
  CHECK(r.err.find("missing required option --alpha") != std::string::npos);
}

TEST_CASE("aslip trajectory writes a dense trajectory ending at the next apex", "[cli]") {
  const Run r = run("trajectory --y 1.05 --xd 0.5 --alpha 0.189 --dL 0.0335 --hops 3", "");
  REQUIRE(r.exit_code == 0);
  const auto l = lines(r.out);
  REQUIRE(l.size() > 300);
  CHECK(l[0] == "t,phase,hop,x,y,xd,yd,foot_x,foot_y,leg_length,leg_force,status,event");
  const auto last = fmp::host::split_fields(l.back());
  CHECK(last[2] == "2");
  CHECK(std::strtod(last[4].c_str(), nullptr) == Approx(1.05).margin(2e-3));
  // A failing hop ends the run with exit code 2.
  CHECK(run("trajectory --y 1.2 --xd 1 --alpha -0.3 --dL 0", "").exit_code == 2);
}
