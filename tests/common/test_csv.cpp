#include <catch2/catch.hpp>

#include <atomic>
#include <sstream>

#include "common/csv.hpp"

using namespace fmp::host;

namespace {
const std::vector<std::string> kNames{"y", "xd", "alpha", "dL"};

std::string sum_row(const std::vector<double>& r) {
  double s = 0;
  for (double v : r) s += v;
  return format_double(s);
}
}  // namespace

TEST_CASE("format_double round-trips doubles", "[csv]") {
  for (double v : {0.1, 1.0 / 3.0, -2.5e-300, 6.02214076e23, 0.0}) {
    const std::string s = format_double(v);
    REQUIRE(std::strtod(s.c_str(), nullptr) == v);
  }
}

TEST_CASE("reader accepts a header and skips blank lines", "[csv]") {
  std::istringstream in("y,xd,alpha,dL\r\n1,2,3,4\n\n 5 , 6,7,8\n");
  CsvNumberReader r(in, kNames);
  std::vector<double> row;
  REQUIRE(r.next(row));
  REQUIRE(row == std::vector<double>{1, 2, 3, 4});
  REQUIRE(r.next(row));
  REQUIRE(row == std::vector<double>{5, 6, 7, 8});
  REQUIRE(r.line() == 4);
  REQUIRE_FALSE(r.next(row));
}

TEST_CASE("reader errors name the line and the field", "[csv]") {
  std::vector<double> row;
  auto first_error = [&](const std::string& text) -> CsvError {
    std::istringstream in(text);
    CsvNumberReader r(in, kNames);
    try {
      while (r.next(row)) {
      }
    } catch (const CsvError& e) {
      return e;
    }
    FAIL("no error for: " << text);
    return CsvError(0, "", "");
  };
  SECTION("wrong field count") {
    CsvError e = first_error("1,2,3,4\n1,2,3\n");
    CHECK(e.line() == 2);
    CHECK(std::string(e.what()).find("expected 4 fields") != std::string::npos);
  }
  SECTION("not a number") {
    CsvError e = first_error("1,2,3,4\n1,2,abc,4\n");
    CHECK(e.line() == 2);
    CHECK(e.field() == "alpha");
    CHECK(std::string(e.what()) == "line 2, field 'alpha': 'abc' is not a number");
  }
  SECTION("NaN and infinity") {
    CHECK(first_error("nan,2,3,4\n").field() == "y");
    CHECK(first_error("1,inf,3,4\n").field() == "xd");
  }
  SECTION("trailing garbage") { CHECK(first_error("1,2,3,4x\n").field() == "dL"); }
  SECTION("wrong header") {
    CsvError e = first_error("y,xd,angle,dL\n1,2,3,4\n");
    CHECK(e.line() == 1);
    CHECK(std::string(e.what()).find("header must be exactly 'y,xd,alpha,dL'") != std::string::npos);
  }
}

TEST_CASE("run_csv_filter keeps input order across threads and writes rows before an error",
          "[csv]") {
  std::ostringstream text;
  const int n = 20000;
  for (int i = 0; i < n; ++i) text << i << ",0,0,0\n";
  text << "1,2,x,4\n";
  std::istringstream in(text.str());
  std::ostringstream out, err;
  const int rc = run_csv_filter(in, out, err, "tool", kNames, "sum", sum_row, 2);
  REQUIRE(rc == 1);
  REQUIRE(err.str() == "tool: line 20001, field 'alpha': 'x' is not a number\n");
  std::istringstream lines(out.str());
  std::string line;
  std::getline(lines, line);
  REQUIRE(line == "sum");
  for (int i = 0; i < n; ++i) {
    REQUIRE(std::getline(lines, line));
    REQUIRE(line == std::to_string(i));
  }
  REQUIRE_FALSE(std::getline(lines, line));
}

TEST_CASE("parallel_for visits each index exactly once", "[csv]") {
  std::vector<std::atomic<int>> hits(5000);
  parallel_for(hits.size(), 2, [&](std::size_t i) { hits[i].fetch_add(1); });
  for (auto& h : hits) REQUIRE(h.load() == 1);
}

TEST_CASE("a field with an embedded NUL is not a number", "[csv]") {
  // Found by fuzz_csv (tests/fuzz/corpus/csv/regression_nul_in_field): strtod stops at a NUL
  // as at the end of the text, so "9\0x" was read as 9.
  CHECK_THROWS_AS(parse_finite(std::string("9\0x", 3), 1, "y"), CsvError);
  std::istringstream in(std::string("9\0\n", 3));
  CsvNumberReader r(in, {"y"});
  std::vector<double> row;
  CHECK_THROWS_AS(r.next(row), CsvError);
}
