# A dedicated measurement tool, not a Google Benchmark: it reports tails per time budget.
add_executable(bench_deadline ${CMAKE_CURRENT_LIST_DIR}/deadline_bench.cpp)
target_link_libraries(bench_deadline PRIVATE fmp::planner_instances)
fmp_warnings(bench_deadline)
