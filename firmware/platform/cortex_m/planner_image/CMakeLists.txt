# The planner-only image: FootstepPlanner<float, 4> on the self-test's fixed tasks
# (fmp_planner_image.elf). Its size report is the product's footprint against the budgets
# (flash <= FMP_FLASH_BUDGET, RAM = .data + .bss + stack high-water mark <= FMP_RAM_BUDGET):
#   - printed (static part: text/data/bss, weights) after every link of the image,
#   - in full (with the stack high-water mark of a QEMU run) by the target
#     fmp_planner_size_report and by ctest cortex_m7.planner_image.size, which FAILS when
#     a budget is exceeded (tests/cross/cortex_m_tests.cmake).
add_executable(fmp_planner_image planner_main.cpp)
target_link_libraries(fmp_planner_image PRIVATE fmp_selftest_runner fmp::firmware_strict fmp::cortex_m)
fmp_warnings(fmp_planner_image)
# 64 KiB of stack reserved, well above what plan() needs (the planner itself is static), so
# that the painted high-water mark measures the real need; the RAM figure of the size report
# is .data + .bss + that mark, not the reservation (the board model has 4 MiB of RAM).
fmp_cortex_m_image(fmp_planner_image STACK_SIZE 65536)
fmp_cortex_m_size_report(fmp_planner_image NAME fmp_planner_size_report POST_BUILD)
