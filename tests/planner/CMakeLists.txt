fmp_add_test(test_planner SOURCES test_planner.cpp LIBS fmp::firmware_strict)
# Overrides the global allocation functions: its own executable.
fmp_add_test(test_planner_no_alloc SOURCES test_planner_no_alloc.cpp LIBS fmp::firmware_strict)
fmp_add_test(test_symmetric_eigen SOURCES test_symmetric_eigen.cpp LIBS fmp::firmware_strict)
