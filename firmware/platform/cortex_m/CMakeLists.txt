# Bare-metal Cortex-M7 platform (QEMU mps2-an500): startup, linker script, semihosting,
# stack high-water mark, instruction counting, the no-heap link check and the self-test image.
# Added by firmware/platform/CMakeLists.txt only when CMAKE_SYSTEM_NAME is Generic.
#   fmp::cortex_m           header-only helpers (include/fmp/cortex_m/*.hpp)
#   fmp::cortex_m_startup   vector table, reset handler, runtime hooks
#   fmp_cortex_m_image(t)   makes executable t a no-heap mps2-an500 image (cmake/FmpCortexM.cmake)
#   fmp_selftest            the self-test image (selftest/)
#   fmp_size_report         text/data/bss, weights, stack high-water mark of fmp_selftest
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/FmpCortexM.cmake)
add_subdirectory(selftest)
