// The QP text reader: real files parse, malformed ones give errors naming file and token.
#include <catch2/catch.hpp>
#include <sstream>

#include "qp_io/qp_io.hpp"

namespace {
std::string error_of(const std::string& text) {
  std::istringstream in(text);
  try {
    fmp::host::parse_qp(in, "mem.txt");
  } catch (const fmp::host::QpReadError& e) {
    return e.what();
  }
  return "";
}
const char* kGood = "T 2 1 -1\n1 0\n0 1\n1 2\n0.5\n1 1\n-inf\n1\n0 -inf\ninf inf\n";
}  // namespace

TEST_CASE("qp_io parses the format", "[qp][io]") {
  std::istringstream in(kGood);
  const fmp::host::QpData d = fmp::host::parse_qp(in, "mem.txt");
  CHECK(d.name == "T");
  CHECK(d.n == 2);
  CHECK(d.m == 1);
  CHECK(d.f_opt == -1);
  CHECK(d.q[1] == 2);
  CHECK(d.r == 0.5);
  CHECK(std::isinf(d.l[0]));
  CHECK(d.u[0] == 1);
  CHECK(std::isinf(d.lb[1]));
  CHECK(d.equality_rows() == 0);
  const double x[2] = {1, 1};
  CHECK(fmp::host::objective(d, x) == Approx(0.5 * 2 + 3 + 0.5));
  CHECK(fmp::host::max_violation(d, x) == Approx(1.0));
  fmp::QpProblem<double, 2, 0, 1> p;
  REQUIRE(fmp::host::to_problem(d, p));
  CHECK(p.ni == 1);
  fmp::QpProblem<double, 1, 0, 1> too_small;
  CHECK_FALSE(fmp::host::to_problem(d, too_small));
}

TEST_CASE("qp_io reads the QP files of tests/data/qp", "[qp][io]") {
  const std::string dir = std::string(FMP_SOURCE_DIR) + "/tests/data/qp/";
  for (const char* f : {"HS21.txt", "QAFIRO.txt", "many-rows/DUALC8.txt"}) {
    const fmp::host::QpData d = fmp::host::read_qp_file(dir + f);
    CHECK(d.n > 0);
  }
}

TEST_CASE("qp_io errors name the file and the token", "[qp][io]") {
  CHECK_THAT(error_of("T 2 1 -1\n1 0\n0 x1\n"),
             Catch::Contains("mem.txt") && Catch::Contains("token 8 ('x1')") && Catch::Contains("bad number for P"));
  CHECK_THAT(error_of("T 2 1 -1\n1 0\n0 1\n"), Catch::Contains("mem.txt") && Catch::Contains("missing tokens: expected q"));
  CHECK_THAT(error_of("T two 1 0"), Catch::Contains("token 2 ('two')") && Catch::Contains("bad count for n"));
  CHECK_THAT(error_of("T 0 1 0"), Catch::Contains("n must be at least 1"));
  CHECK_THAT(error_of(std::string(kGood) + " 7"), Catch::Contains("extra token") && Catch::Contains("'7'"));
  // m says 2 but only one row follows: runs out of tokens.
  CHECK_THAT(error_of("T 2 2 -1\n1 0\n0 1\n1 2\n0.5\n1 1\n-inf\n1\n0 -inf\ninf inf\n"),
             Catch::Contains("token 14") && Catch::Contains("A"));
  CHECK_THAT(error_of("T 2 1 -1\n1 0\n0 1\n1 nan\n"), Catch::Contains("NaN for q"));
  CHECK_THAT(error_of("T 2 1 -1\n1 0\n0 1\n1 inf\n"), Catch::Contains("non-finite value for q") && Catch::Contains("'inf'"));
  CHECK_THAT(error_of("T 2 1 -1\n1 2\n0 1\n"), Catch::Contains("not symmetric"));
  CHECK_THAT(error_of("T 2 1 -1\n1 0\n0 1\n1 2\n0.5\n1 1\ninf\n"), Catch::Contains("lower row bound +inf"));
  try {
    fmp::host::read_qp_file("/nonexistent/q.txt");
    FAIL("no error");
  } catch (const fmp::host::QpReadError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("/nonexistent/q.txt") && Catch::Contains("cannot open"));
  }
}

TEST_CASE("qp_io does not allocate from the header's counts", "[qp][io]") {
  // Found by fuzz_qp_file (tests/fuzz/corpus/qp_file/regression_huge_n): the reader sized P
  // from n before reading it, so a 20-byte file with n = 1e6 asked for 8 TB.
  CHECK(error_of("BIG 1000000 0 0\n1 2 3\n").find("missing tokens: expected P") != std::string::npos);
}

TEST_CASE("qp_io refuses numbers with an embedded NUL", "[qp][io]") {
  // The reader's strtod stopped at a NUL as at the end of the token ("1\0x" read as 1); seen
  // in the CSV reader by fuzz_csv, the same check was here. (what() ends at the NUL it quotes,
  // so the token index is what is checked.)
  auto failing_token = [](const std::string& text) -> std::size_t {
    std::istringstream in(text);
    try {
      fmp::host::parse_qp(in, "mem.txt");
    } catch (const fmp::host::QpReadError& e) {
      return e.token();
    }
    return 0;
  };
  std::string number = kGood;
  number.replace(number.find("0.5"), 3, std::string("0.5\0x", 5));
  CHECK(failing_token(number) == 11);  // r
  std::string count = kGood;
  count.replace(count.find(" 1 -1"), 2, std::string(" 1\0", 3));
  CHECK(failing_token(count) == 3);  // m
}
