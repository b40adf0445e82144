# A tiny bare-metal project for the no-heap test: three images built with the same toolchain
# and fmp_cortex_m_image() as the firmware images. probe_clean must link; probe_malloc and
# probe_new must fail to link (run_no_heap_probe.cmake checks the error).
cmake_minimum_required(VERSION 3.20)
project(fmp_no_heap_probe LANGUAGES CXX C)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
include(${FMP_CORTEX_M_DIR}/cmake/FmpCortexM.cmake)
foreach(probe clean malloc new)
  add_executable(probe_${probe} probe_${probe}.cpp)
  target_link_libraries(probe_${probe} PRIVATE fmp::cortex_m)
  target_compile_options(probe_${probe} PRIVATE -Wall -Wextra -Wpedantic)
  set_target_properties(probe_${probe} PROPERTIES EXCLUDE_FROM_ALL ON)
  fmp_cortex_m_image(probe_${probe})
endforeach()
