# Firmware networks: self-test vectors of generated headers, Jacobian vs finite differences.
# generated/ holds committed tiny test models; regenerate with
#   build/<dir>/bin/export_model --test-models --root .
fmp_add_test(test_mlp SOURCES test_mlp.cpp LIBS fmp::firmware_strict)
target_include_directories(test_mlp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/generated)
# The same tests on the scalar loop kernels that the firmware uses where Eigen has no SIMD
# (Cortex-M; see MlpNetwork::loop_kernels). Without auto-vectorisation, as on such a target:
# GCC may otherwise vectorise one inlined copy of a dot product as an in-order reduction of
# unfused products and another with fused multiply-adds, and the forward pass of the
# Jacobian overload would no longer be bit-identical to the forward-only one.
fmp_add_test(test_mlp_loops SOURCES test_mlp.cpp LIBS fmp::firmware_strict PREFIX "loop kernels: ")
target_include_directories(test_mlp_loops PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/generated)
target_compile_definitions(test_mlp_loops PRIVATE FMP_MLP_LOOP_KERNELS=1)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(test_mlp_loops PRIVATE -fno-tree-vectorize)
endif()
