// The one status vocabulary of the firmware: every layer (QP, SQP, planner, node)
// returns one of these. Integer values are stable (they go on the CAN bus).
#pragma once
#include <cstdint>

namespace fmp {

// [[nodiscard]]: a status is never dropped; the build turns a discarded one into an error.
enum class [[nodiscard]] Status : std::uint8_t {
  solved = 0,             // converged to the requested tolerances
  infeasible = 1,         // proven or declared infeasible (least-violation point returned)
  unbounded = 2,          // objective unbounded below on the feasible set (QP only)
  iteration_limit = 3,    // iteration cap reached before convergence
  time_limit = 4,         // time budget spent before convergence
  bad_input = 5,          // non-finite or out-of-range problem data
  bad_settings = 6,       // an invalid setting (negative tolerance, zero cap, ...)
  numerical_failure = 7,  // a factorisation broke down or a value became non-finite
  capacity_exceeded = 8,  // the problem does not fit the compile-time capacity
};

constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::solved: return "solved";
    case Status::infeasible: return "infeasible";
    case Status::unbounded: return "unbounded";
    case Status::iteration_limit: return "iteration_limit";
    case Status::time_limit: return "time_limit";
    case Status::bad_input: return "bad_input";
    case Status::bad_settings: return "bad_settings";
    case Status::numerical_failure: return "numerical_failure";
    case Status::capacity_exceeded: return "capacity_exceeded";
  }
  return "unknown";
}

constexpr bool is_ok(Status s) noexcept { return s == Status::solved; }

}  // namespace fmp
