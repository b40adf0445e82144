# Bare-metal Cortex-M7 platform (QEMU mps2-an500): startup, linker script, semihosting,
# stack high-water mark, instruction counting, the no-heap link check and the self-test image.
# Added by firmware/platform/CMakeLists.txt only when CMAKE_SYSTEM_NAME is Generic.
#   fmp::cortex_m           header-only helpers (include/fmp/cortex_m/*.hpp)
#   fmp::cortex_m_startup   vector table, reset handler, runtime hooks
#   fmp_cortex_m_image(t)   makes executable t a no-heap mps2-an500 image (cmake/FmpCortexM.cmake)
#   fmp_selftest            the self-test image (selftest/)
#   fmp_size_report         text/data/bss, weights, stack high-water mark of fmp_selftest
#   fmp_planner_image       the planner-only image (planner_image/): FootstepPlanner<float, 4>
#   fmp_planner_size_report its size report against the flash and RAM budgets
#   fmp_node_image          the planner node on a recorded HIL frame sequence (node_image/)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/FmpCortexM.cmake)
add_subdirectory(selftest)
add_subdirectory(planner_image)
add_subdirectory(node_image)
