// Checks of a solved plan against the models and the boxes directly, not through the
// planner's own bookkeeping (shared by the planner tests).
#pragma once
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

#include "fmp/footstep_planner.hpp"

namespace fmp_test {
using namespace fmp;

// A clock that advances by a fixed step on every reading (time budgets without real time).
struct TickClock {
  mutable std::uint64_t t = 0;
  std::uint64_t step = 0;
  std::uint64_t now_us() const { return t += step; }
};

// The plan ends at the goal, or within s.goal_tolerance_y, _xd of it when those are set.
template <typename Scalar, int N>
void check_plan(const Plan<Scalar, N>& p, const PlannerSettings<Scalar>& s, const Eigen::Matrix<Scalar, 2, 1>& s0,
                const Eigen::Matrix<Scalar, 2, 1>& goal, Scalar tol) {
  Mlp<Scalar, models::ReturnMapModel> P;
  Mlp<Scalar, models::FailureMarginModel> M;
  using Box = HopperBox<Scalar>;
  REQUIRE(p.states.col(0).isApprox(s0));
  CHECK(std::fabs(p.states(0, N) - goal(0)) <= s.goal_tolerance_y + tol);
  CHECK(std::fabs(p.states(1, N) - goal(1)) <= s.goal_tolerance_xd + tol);
  for (int n = 0; n < N; ++n) {
    typename Mlp<Scalar, models::ReturnMapModel>::Input in;
    in << p.states(0, n), p.states(1, n), p.actions(0, n), p.actions(1, n);
    typename Mlp<Scalar, models::ReturnMapModel>::Output y;
    typename Mlp<Scalar, models::FailureMarginModel>::Output m;
    REQUIRE(P.evaluate(in, y) == Status::solved);
    REQUIRE(M.evaluate(in, m) == Status::solved);
    CHECK(std::fabs(y(1) - p.states(0, n + 1)) <= tol);
    CHECK(std::fabs(y(2) - p.states(1, n + 1)) <= tol);
    CHECK(p.apex_x(n + 1) - p.apex_x(n) == Approx(y(0)).margin(tol));
    if (s.margin_constraints) CHECK(m(0) >= s.epsilon - tol);
    CHECK(p.margins(n) == Approx(m(0)).margin(tol));
    CHECK(p.actions(0, n) >= Box::alpha_min() - tol);
    CHECK(p.actions(0, n) <= Box::alpha_max() + tol);
    CHECK(p.actions(1, n) >= Box::dL_min() - tol);
    CHECK(p.actions(1, n) <= Box::dL_max() + tol);
    CHECK(p.states(0, n + 1) >= Box::y_min() - tol);
    CHECK(p.states(0, n + 1) <= Box::y_max() + tol);
    CHECK(p.states(1, n + 1) >= Box::xd_min() - tol);
    CHECK(p.states(1, n + 1) <= Box::xd_max() + tol);
  }
  CHECK(p.min_margin == Approx(p.margins.minCoeff()).margin(tol));
}

}  // namespace fmp_test
