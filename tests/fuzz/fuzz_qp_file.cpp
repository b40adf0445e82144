// Fuzzes the QP text reader (host_tools/qp_io/qp_io.hpp). parse_qp reports bad input as
// QpReadError; any other exception escapes and is a finding, like a crash or a sanitizer report.
// A file that parses is written back in the same format and must parse to the same data.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "qp_io/qp_io.hpp"

using namespace fmp::host;

namespace {

void put(std::string& s, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, " %.17g", v);
  s += buf;
}
void put(std::string& s, const std::vector<double>& v) {
  for (double x : v) put(s, x);
  s += '\n';
}

std::string write_qp(const QpData& d) {
  std::string s = d.name + ' ' + std::to_string(d.n) + ' ' + std::to_string(d.m);
  put(s, d.f_opt);
  s += '\n';
  put(s, d.P);
  put(s, d.q);
  put(s, d.r);
  s += '\n';
  for (const auto* v : {&d.A, &d.l, &d.u, &d.lb, &d.ub}) put(s, *v);
  return s;
}

bool same_values(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i])) return false;
  return true;
}

void check_parsed(const QpData& d) {
  const auto n = static_cast<std::size_t>(d.n), m = static_cast<std::size_t>(d.m);
  FMP_FUZZ_CHECK(d.n >= 1 && d.m >= 0);
  FMP_FUZZ_CHECK(d.P.size() == n * n && d.q.size() == n && d.A.size() == m * n);
  FMP_FUZZ_CHECK(d.l.size() == m && d.u.size() == m && d.lb.size() == n && d.ub.size() == n);
  FMP_FUZZ_CHECK(!d.name.empty());
  for (const auto* v : {&d.P, &d.q, &d.A})
    for (double x : *v) FMP_FUZZ_CHECK(std::isfinite(x));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) FMP_FUZZ_CHECK(d.P[i * n + j] == d.P[j * n + i]);
  for (double x : d.l) FMP_FUZZ_CHECK(!std::isnan(x) && x != INFINITY);
  for (double x : d.u) FMP_FUZZ_CHECK(!std::isnan(x) && x != -INFINITY);
  for (double x : d.lb) FMP_FUZZ_CHECK(!std::isnan(x) && x != INFINITY);
  for (double x : d.ub) FMP_FUZZ_CHECK(!std::isnan(x) && x != -INFINITY);
  FMP_FUZZ_CHECK(d.equality_rows() >= 0 && d.equality_rows() <= d.m);

  std::istringstream again(write_qp(d));
  const QpData e = parse_qp(again, "rewritten");
  FMP_FUZZ_CHECK(e.name == d.name && e.n == d.n && e.m == d.m && e.r == d.r);
  FMP_FUZZ_CHECK(e.f_opt == d.f_opt || (std::isnan(e.f_opt) && std::isnan(d.f_opt)));
  FMP_FUZZ_CHECK(same_values(e.P, d.P) && same_values(e.q, d.q) && same_values(e.A, d.A));
  FMP_FUZZ_CHECK(same_values(e.l, d.l) && same_values(e.u, d.u));
  FMP_FUZZ_CHECK(same_values(e.lb, d.lb) && same_values(e.ub, d.ub));

  // The fixed-capacity copy the solvers take, for the small problems that fit.
  fmp::QpProblem<double, 4, 4, 4> p;
  if (to_problem(d, p)) FMP_FUZZ_CHECK(p.n == d.n && p.ne + p.ni == d.m);
  std::vector<double> x(n, 0.0);
  (void)max_violation(d, x.data());
  (void)objective(d, x.data());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  QpData d;
  try {
    d = parse_qp(in, "fuzz.txt");
  } catch (const QpReadError& e) {
    FMP_FUZZ_CHECK(e.file() == "fuzz.txt");
    return 0;
  }
  check_parsed(d);
  // Every token after the name was taken as a number: strtod must read each one whole.
  std::istringstream tokens(std::string(reinterpret_cast<const char*>(data), size));
  std::string token;
  tokens >> token;
  while (tokens >> token) {
    char* end = nullptr;
    (void)std::strtod(token.c_str(), &end);
    FMP_FUZZ_CHECK(end == token.c_str() + token.size());
  }
  return 0;
}
