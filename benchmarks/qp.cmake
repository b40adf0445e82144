fmp_add_benchmark(bench_qp SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/qp_bench.cpp
                  LIBS fmp::firmware_strict)
target_include_directories(bench_qp PRIVATE ${PROJECT_SOURCE_DIR}/tests/sqp)
