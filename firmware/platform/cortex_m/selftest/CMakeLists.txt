# The runner shared by the bare-metal test images (selftest and planner_image): command
# line, checks, -icount calibration and measurements, stack high-water mark.
add_library(fmp_selftest_runner OBJECT runner.cpp)
target_link_libraries(fmp_selftest_runner PUBLIC fmp::cortex_m fmp::firmware_strict)
target_include_directories(fmp_selftest_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
fmp_warnings(fmp_selftest_runner)

# The self-test image: fmp_selftest.elf, run under qemu-system-arm by tests/cross.
# Add checks / measurements in a new .cpp here (see selftest.hpp) and list it below.
add_executable(fmp_selftest
  selftest_main.cpp
  checks_basic.cpp
  checks_mlp.cpp
  checks_qp.cpp
  checks_models.cpp
  checks_planner.cpp)
target_link_libraries(fmp_selftest PRIVATE fmp_selftest_runner fmp::firmware_strict fmp::cortex_m)
target_include_directories(fmp_selftest PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
fmp_warnings(fmp_selftest)
# 256 KiB stack: the planner objects of the checks live on the stack (a double N = 4 planner
# is ~134 KiB); the measured high-water mark is what the run really needed.
fmp_cortex_m_image(fmp_selftest STACK_SIZE 262144)
# cmake --build --preset cortex-m7 --target fmp_size_report
fmp_cortex_m_size_report(fmp_selftest NAME fmp_size_report)
