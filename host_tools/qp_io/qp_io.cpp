#include "qp_io/qp_io.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <istream>
#include <sstream>

namespace fmp::host {

namespace {
std::string describe(const std::string& file, std::size_t token, const std::string& text,
                     const std::string& why) {
  std::string s = file + ": ";
  if (token > 0) s += "token " + std::to_string(token) + " ('" + text + "'): ";
  return s + why;
}

class Tokens {
 public:
  Tokens(std::istream& in, const std::string& file) : in_(in), file_(file) {}
  std::string next(const char* what) {
    std::string t;
    if (!(in_ >> t)) fail(0, "", std::string("missing tokens: expected ") + what + " after token " +
                                     std::to_string(count_));
    ++count_;
    last_ = t;
    return t;
  }
  double number(const char* what) {
    const std::string t = next(what);
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    // strtod stops at an embedded NUL as at the end: compare with the token's real end.
    if (end == t.c_str() || end != t.c_str() + t.size()) fail(count_, t, std::string("bad number for ") + what);
    if (std::isnan(v)) fail(count_, t, std::string("NaN for ") + what);
    return v;
  }
  double finite(const char* what) {
    const double v = number(what);
    if (!std::isfinite(v)) fail(count_, last_text(), std::string("non-finite value for ") + what);
    return v;
  }
  int count(const char* what) {
    const std::string t = next(what);
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(t.c_str(), &end, 10);
    if (end == t.c_str() || end != t.c_str() + t.size() || errno != 0 || v < 0 || v > 1000000)
      fail(count_, t, std::string("bad count for ") + what);
    return static_cast<int>(v);
  }
  [[noreturn]] void fail(std::size_t token, const std::string& text, const std::string& why) {
    throw QpReadError(file_, token, text, why);
  }
  std::size_t index() const { return count_; }
  std::string last_text() const { return last_; }
  std::istream& in_;

 private:
  const std::string& file_;
  std::size_t count_ = 0;
  std::string last_;
};
}  // namespace

QpReadError::QpReadError(const std::string& file, std::size_t token, const std::string& text,
                         const std::string& why)
    : std::runtime_error(describe(file, token, text, why)), file_(file), token_(token) {}

int QpData::equality_rows() const {
  int k = 0;
  for (int i = 0; i < m; ++i) k += (l[i] == u[i]) ? 1 : 0;
  return k;
}

QpData parse_qp(std::istream& in, const std::string& file) {
  Tokens t(in, file);
  QpData d;
  d.name = t.next("NAME");
  d.n = t.count("n");
  if (d.n < 1) t.fail(t.index(), std::to_string(d.n), "n must be at least 1");
  d.m = t.count("m");
  d.f_opt = t.number("f_opt");
  const auto nn = static_cast<std::size_t>(d.n), mm = static_cast<std::size_t>(d.m);
  // The vectors grow as their tokens arrive: the header's counts must not size an allocation
  // (n = 1e6 would ask for 8 TB for P before the first missing token is noticed).
  auto read_values = [](std::vector<double>& v, std::size_t count, auto&& read_one) {
    v.clear();
    for (std::size_t k = 0; k < count; ++k) v.push_back(read_one());
  };
  read_values(d.P, nn * nn, [&] { return t.finite("P"); });
  for (std::size_t i = 0; i < nn; ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (d.P[i * nn + j] != d.P[j * nn + i])
        t.fail(0, "", "P is not symmetric (row " + std::to_string(i + 1) + ", column " +
                          std::to_string(j + 1) + ")");
  read_values(d.q, nn, [&] { return t.finite("q"); });
  d.r = t.finite("r");
  read_values(d.A, mm * nn, [&] { return t.finite("A"); });
  read_values(d.l, mm, [&] {
    const double v = t.number("l");
    if (v == INFINITY) t.fail(t.index(), "inf", "lower row bound +inf");
    return v;
  });
  read_values(d.u, mm, [&] {
    const double v = t.number("u");
    if (v == -INFINITY) t.fail(t.index(), "-inf", "upper row bound -inf");
    return v;
  });
  read_values(d.lb, nn, [&] {
    const double v = t.number("lb");
    if (v == INFINITY) t.fail(t.index(), "inf", "lower bound +inf");
    return v;
  });
  read_values(d.ub, nn, [&] {
    const double v = t.number("ub");
    if (v == -INFINITY) t.fail(t.index(), "-inf", "upper bound -inf");
    return v;
  });
  std::string extra;
  if (t.in_ >> extra)
    t.fail(t.index() + 1, extra, "extra token after the data (n=" + std::to_string(d.n) +
                                     ", m=" + std::to_string(d.m) + " do not match the data?)");
  return d;
}

QpData read_qp_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw QpReadError(path, 0, "", "cannot open file");
  return parse_qp(f, path);
}

double max_violation(const QpData& d, const double* x) {
  double v = 0;
  for (int r = 0; r < d.m; ++r) {
    double ax = 0;
    for (int j = 0; j < d.n; ++j) ax += d.A[r * d.n + j] * x[j];
    v = std::max({v, d.l[r] - ax, ax - d.u[r]});
  }
  for (int j = 0; j < d.n; ++j) v = std::max({v, d.lb[j] - x[j], x[j] - d.ub[j]});
  return v;
}

double objective(const QpData& d, const double* x) {
  double f = d.r;
  for (int i = 0; i < d.n; ++i) {
    double px = 0;
    for (int j = 0; j < d.n; ++j) px += d.P[i * d.n + j] * x[j];
    f += x[i] * (0.5 * px + d.q[i]);
  }
  return f;
}

}  // namespace fmp::host
