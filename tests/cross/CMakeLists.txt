# Cross-target tests.
#  - Hosted targets (host, aarch64 under qemu-aarch64): a Catch2 smoke test of the firmware's
#    dependencies on the target.
#  - Bare metal (cortex-m7): the self-test image under qemu-system-arm, its instruction-count
#    run, and the no-heap link check with its negative test (cortex_m_tests.cmake).
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  include(${CMAKE_CURRENT_SOURCE_DIR}/cortex_m_tests.cmake)
else()
  fmp_add_test(test_cross_smoke SOURCES test_cross_smoke.cpp LIBS fmp::firmware_strict
               LABELS cross)
endif()
