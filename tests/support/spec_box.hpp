// The spec's state-action box (docs/model.md §2), written out as the tests' independent
// expectation: the code takes its box from the robot description, and these numbers check it.
#pragma once

namespace fmp::test {

struct SpecBox {
  static constexpr double y_min = 0.8, y_max = 1.2, xd_min = -1.0, xd_max = 1.0;
  static constexpr double alpha_min = -0.6, alpha_max = 0.6, dL_min = -0.05, dL_max = 0.15;
  static constexpr bool contains_state(double y, double xd) {
    return y >= y_min && y <= y_max && xd >= xd_min && xd <= xd_max;
  }
  static constexpr bool contains(double y, double xd, double alpha, double dL) {
    return contains_state(y, xd) && alpha >= alpha_min && alpha <= alpha_max && dL >= dL_min && dL <= dL_max;
  }
};

}  // namespace fmp::test
