fmp_add_test(test_planner SOURCES test_planner.cpp test_planner_properties.cpp test_goal_box.cpp LIBS fmp::planner_instances)
# Overrides the global allocation functions: its own executable. Not in the sanitizer build:
# the sanitizer owns malloc there (clang's ASan aborts at start-up when a program interposes
# it through dlsym), and the no-heap guarantee is shown by this test in the other host builds,
# by test_eigen_checks and by the Cortex-M7 link check.
if(NOT FMP_SANITIZE)
  fmp_add_test(test_planner_no_alloc SOURCES test_planner_no_alloc.cpp LIBS fmp::planner_instances)
endif()
fmp_add_test(test_symmetric_eigen SOURCES test_symmetric_eigen.cpp LIBS fmp::firmware_strict)
# Defines eigen_assert itself (Eigen's checks live under NDEBUG): its own executable. Not in
# the sanitizer build: its point is Eigen's allocation and bounds checks, which the other host
# builds run, and the planner it compiles runs under the sanitizers in test_planner.
if(NOT FMP_SANITIZE)
  fmp_add_test(test_eigen_checks SOURCES test_eigen_checks.cpp LIBS fmp::firmware_strict)
endif()
