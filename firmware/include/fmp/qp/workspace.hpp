// All mutable state of the QP solver, in fixed-size storage (sizeof known at compile time).
// It is meant to live as a static or member object (for many rows it is tens of KiB).
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "fmp/deadline.hpp"

namespace fmp {

template <typename Scalar, int NV, int NE, int NI>
struct QpWorkspace {
  static_assert(NV < 32768, "row indices of J are stored as int16");
  static constexpr int NR = NE + NI;       // stored rows: equalities, general rows
  static constexpr int NC = NE + NI + NV;  // all rows; row NR + j is the bound on x_j (unit row, not stored)
  using Vec = Eigen::Matrix<Scalar, NV, 1>;
  using Mat = Eigen::Matrix<Scalar, NV, NV>;

  // Problem data after setup (rows normalised to unit length).
  int n = 0, ne = 0, ni = 0, nc = 0;
  // H is symmetric and, once factored, only needed for the objective and the proximal
  // stopping test, so it shares one matrix with the upper triangular L^{-T} (the starting J):
  // lower triangle with the diagonal = H; strict upper triangle = L^{-T}, whose diagonal
  // is Linv_diag.
  Mat HLt = Mat::Zero();
  Vec Linv_diag = Vec::Zero();
  Vec g = Vec::Zero();
  Eigen::Matrix<Scalar, NR, NV> A = Eigen::Matrix<Scalar, NR, NV>::Zero();  // general rows only
  Eigen::Matrix<Scalar, NC, 1> lo = Eigen::Matrix<Scalar, NC, 1>::Zero();
  Eigen::Matrix<Scalar, NC, 1> hi = Eigen::Matrix<Scalar, NC, 1>::Zero();
  Eigen::Matrix<Scalar, NR, 1> scale = Eigen::Matrix<Scalar, NR, 1>::Ones();  // row norms (bounds: 1)
  bool ready = false;       // setup succeeded
  bool trivially_infeasible = false;  // some l > u
  Scalar rho = Scalar(0);   // proximal weight (0: H positive definite, single solve)

  // Factors of the Goldfarb-Idnani method: G = H + rho I = L L', J = L^{-T} Q, and R upper
  // triangular with J' N = [R; 0] for the active normals N. (setup computes L in J as
  // scratch; only L^{-T} is kept.) R is packed by columns: only its upper triangle exists.
  Mat J = Mat::Zero();
  // Column c of J is zero outside rows jlo[c]..jhi[c] (a superset kept through the
  // rotations): J starts upper triangular, and block diagonal where H is (an elastic QP's
  // slacks), so early rotations touch few rows.
  std::array<std::int16_t, NV> jlo{}, jhi{};
  Eigen::Matrix<Scalar, NV*(NV + 1) / 2, 1> R_packed = Eigen::Matrix<Scalar, NV*(NV + 1) / 2, 1>::Zero();
  Scalar& R(int i, int j) { return R_packed(j * (j + 1) / 2 + i); }  // i <= j
  Scalar R(int i, int j) const { return R_packed(j * (j + 1) / 2 + i); }
  int q = 0;                           // active count
  std::array<int, NV> act{};           // active row index
  std::array<std::int8_t, NV> side{};  // +1: a'x >= lo, -1: a'x <= hi
  std::array<bool, NV> locked{};       // equality (free multiplier, never dropped)
  Vec u = Vec::Zero();                 // multipliers of active rows (>= 0 unless locked)
  // 0 free, +-1 active side, 2 equality active, 3 dependent equality, 4 redundant equality
  std::array<std::int8_t, NC> state{};

  // Iterates and scratch vectors.
  Vec x = Vec::Zero(), xprox = Vec::Zero(), g0 = Vec::Zero();
  Vec d = Vec::Zero(), z = Vec::Zero(), r = Vec::Zero(), np = Vec::Zero(), y = Vec::Zero();
  int iterations = 0;
  const Deadline* deadline = nullptr;  // set for the duration of one solve (nullptr: none)
};

}  // namespace fmp
