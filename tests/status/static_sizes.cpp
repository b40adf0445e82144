// Compile-time facts are static_asserts: a node whose horizon the GoalCommand cannot name, and
// an SQP over zero variables, do not compile (tests/status/CMakeLists.txt matches the message).
#include "fmp/node.hpp"

#ifndef FMP_NODE_N
#define FMP_NODE_N 4
#endif

struct EmptyNlp {
  using Scalar = double;
  static constexpr int NX = FMP_SQP_NX, NE = 0, NI = 0;
};

int main() {
  static_assert(sizeof(fmp::PlannerNode<double, FMP_NODE_N>) > 0, "");
  static_assert(sizeof(fmp::SqpSolver<EmptyNlp>) > 0, "");
  return 0;
}
