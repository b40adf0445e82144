# Firmware networks: self-test vectors of generated headers, Jacobian vs finite differences.
# generated/ holds committed tiny test models; regenerate with
#   build/<dir>/bin/export_model --test-models --root .
fmp_add_test(test_mlp SOURCES test_mlp.cpp LIBS fmp::firmware_strict)
target_include_directories(test_mlp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/generated)
