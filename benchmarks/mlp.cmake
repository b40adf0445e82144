# MLP forward / forward+Jacobian on the real-shaped (placeholder) models, float and double,
# for every activation (same weights, activation swapped).
fmp_add_benchmark(bench_mlp SOURCES ${CMAKE_CURRENT_LIST_DIR}/mlp_bench.cpp LIBS fmp::firmware_strict)
# The same for x86-64-v3 (AVX2 + FMA), what a host build with -march=x86-64-v3 gets (GCC 12
# warns inside its own AVX-512 intrinsics with -march=native). Default: baseline x86-64, SSE2.
fmp_add_benchmark(bench_mlp_avx2 SOURCES ${CMAKE_CURRENT_LIST_DIR}/mlp_bench.cpp LIBS fmp::firmware_strict)
target_compile_options(bench_mlp_avx2 PRIVATE -march=x86-64-v3)
# Trainer throughput (samples/s).
fmp_add_benchmark(bench_mlp_train SOURCES ${CMAKE_CURRENT_LIST_DIR}/mlp_train_bench.cpp LIBS fmp::codegen)
