fmp_add_benchmark(bench_planner SOURCES ${CMAKE_CURRENT_LIST_DIR}/planner_bench.cpp LIBS fmp::planner_instances)
