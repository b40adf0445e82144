// Host-side reader for the dense QP text format (tests/data/README.md, "The text format"):
//   NAME n m f_opt / P (n*n) / q (n) / r / A (m*n) / l (m) / u (m) / lb (n) / ub (n)
// Errors name the file and the token: "FILE: token K ('TEXT'): why".
#pragma once
#include <cstddef>
#include <iosfwd>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "fmp/qp.hpp"

namespace fmp::host {

class QpReadError : public std::runtime_error {
 public:
  QpReadError(const std::string& file, std::size_t token, const std::string& text,
              const std::string& why);
  const std::string& file() const noexcept { return file_; }
  std::size_t token() const noexcept { return token_; }  // 1-based token index (0: none)

 private:
  std::string file_;
  std::size_t token_;
};

struct QpData {
  std::string name;
  int n = 0, m = 0;
  double f_opt = 0;
  std::vector<double> P;  // n*n, row-major
  std::vector<double> q;  // n
  double r = 0;           // objective constant
  std::vector<double> A;  // m*n, row-major
  std::vector<double> l, u, lb, ub;
  int equality_rows() const;  // rows with l == u
};

// Parses a whole stream; `file` names the source in errors.
QpData parse_qp(std::istream& in, const std::string& file);
// Opens and parses a file (error "FILE: cannot open" when it cannot be read).
QpData read_qp_file(const std::string& path);

// Copies the data into a fixed-capacity problem: rows with l == u become equalities, the rest
// two-sided rows. Returns false when it does not fit NV/NE/NI.
template <typename Scalar, int NV, int NE, int NI>
bool to_problem(const QpData& d, QpProblem<Scalar, NV, NE, NI>& p) {
  const int ne = d.equality_rows();
  if (d.n > NV || ne > NE || d.m - ne > NI) return false;
  p = QpProblem<Scalar, NV, NE, NI>{};
  p.n = d.n;
  p.ne = ne;
  p.ni = d.m - ne;
  for (int i = 0; i < d.n; ++i) {
    p.g(i) = static_cast<Scalar>(d.q[i]);
    p.xl(i) = static_cast<Scalar>(d.lb[i]);
    p.xu(i) = static_cast<Scalar>(d.ub[i]);
    for (int j = 0; j < d.n; ++j) p.H(i, j) = static_cast<Scalar>(d.P[i * d.n + j]);
  }
  int ie = 0, ii = 0;
  for (int r = 0; r < d.m; ++r) {
    if (d.l[r] == d.u[r]) {
      for (int j = 0; j < d.n; ++j) p.A_eq(ie, j) = static_cast<Scalar>(d.A[r * d.n + j]);
      p.b_eq(ie++) = static_cast<Scalar>(d.l[r]);
    } else {
      for (int j = 0; j < d.n; ++j) p.C(ii, j) = static_cast<Scalar>(d.A[r * d.n + j]);
      p.l(ii) = static_cast<Scalar>(d.l[r]);
      p.u(ii++) = static_cast<Scalar>(d.u[r]);
    }
  }
  return true;
}

// Largest violation of the file's constraints at x (original rows and bounds).
double max_violation(const QpData& d, const double* x);
// 1/2 x'Px + q'x + r.
double objective(const QpData& d, const double* x);

}  // namespace fmp::host
