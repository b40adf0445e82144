fmp_add_test(test_feasibility SOURCES test_feasibility.cpp LIBS fmp::feasibility)
