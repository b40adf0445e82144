# The examples that build inside fmp's own tree (plan_one is a separate project: tests/consumer
# builds it against the installed package and through add_subdirectory).
#   receding_horizon  host build: the planner against the host simulator (fmp::sim, not installed)
#   bare_metal_loop   cortex-m7 preset: the planner node with stub board drivers, run under QEMU
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  if(COMMAND fmp_cortex_m_image)
    add_executable(example_bare_metal_loop bare_metal_loop/main.cpp)
    target_link_libraries(example_bare_metal_loop PRIVATE fmp::firmware_strict fmp::cortex_m)
    fmp_warnings(example_bare_metal_loop)
    fmp_cortex_m_image(example_bare_metal_loop STACK_SIZE 65536)  # plan() runs on this stack
    # -icount: virtual time advances per instruction (shift 1: 2 ns, a 500 MHz M7), so the
    # node's time budgets see the same clock on every run, whatever the host's load.
    add_test(NAME example_bare_metal_loop
      COMMAND ${CMAKE_COMMAND}
              "-DQEMU=${FMP_QEMU_SYSTEM_ARM}|-M|mps2-an500|-nographic|-monitor|none|-serial|none|-icount|shift=1,align=off"
              -DIMAGE=$<TARGET_FILE:example_bare_metal_loop> "-DREQUIRE=apex 7 plan"
              -DLOG=${CMAKE_CURRENT_BINARY_DIR}/example_bare_metal_loop.log -DTIMEOUT=240
              -P ${PROJECT_SOURCE_DIR}/tests/cross/run_qemu_image.cmake)
    set_tests_properties(example_bare_metal_loop PROPERTIES TIMEOUT 300 LABELS "cross;qemu;example")
  endif()
elseif(TARGET fmp::sim AND NOT FMP_SANITIZE)  # user code: run by the host build, not re-checked under the sanitizers
  add_executable(example_receding_horizon receding_horizon/main.cpp)
  target_link_libraries(example_receding_horizon PRIVATE fmp::firmware fmp::sim)
  fmp_warnings(example_receding_horizon)
  add_test(NAME example_receding_horizon COMMAND example_receding_horizon)
  set_tests_properties(example_receding_horizon PROPERTIES LABELS "example"
                       PASS_REGULAR_EXPRESSION "reached")
endif()
