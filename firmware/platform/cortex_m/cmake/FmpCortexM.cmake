# fmp_cortex_m_image(<target>) — turn an executable target into a bare-metal image for the
# QEMU mps2-an500 Cortex-M7 board:
#   - links the startup/runtime (fmp::cortex_m_startup), -nostartfiles, the linker script,
#     a map file (<target>.map) and an .elf suffix;
#   - NO HEAP: the linker script ASSERTs fail the link if any allocator (malloc/free/calloc/
#     realloc, _sbrk, operator new/delete) is linked, and a post-link nm check
#     (fmp_check_no_heap.cmake) fails the build if one is referenced at all;
#   - optional STACK_SIZE <bytes> (default 16 KiB, the linker script's).
get_filename_component(FMP_CORTEX_M_DIR ${CMAKE_CURRENT_LIST_DIR}/.. ABSOLUTE)
set(FMP_CORTEX_M_DIR ${FMP_CORTEX_M_DIR} CACHE INTERNAL "firmware/platform/cortex_m")

# Header-only helpers (semihosting, text output, stack, instruction counter) and the startup
# + runtime hooks (an object library, linked into every image by fmp_cortex_m_image()).
if(NOT TARGET fmp_cortex_m)
  add_library(fmp_cortex_m INTERFACE)
  add_library(fmp::cortex_m ALIAS fmp_cortex_m)
  target_include_directories(fmp_cortex_m INTERFACE ${FMP_CORTEX_M_DIR}/include)
  add_library(fmp_cortex_m_startup OBJECT ${FMP_CORTEX_M_DIR}/src/startup.cpp)
  add_library(fmp::cortex_m_startup ALIAS fmp_cortex_m_startup)
  target_link_libraries(fmp_cortex_m_startup PUBLIC fmp::cortex_m)
  if(COMMAND fmp_warnings)
    fmp_warnings(fmp_cortex_m_startup)
  endif()
endif()

function(fmp_cortex_m_image target)
  cmake_parse_arguments(I "" "STACK_SIZE" "" ${ARGN})
  set(ld ${FMP_CORTEX_M_DIR}/mps2_an500.ld)
  target_link_libraries(${target} PRIVATE fmp::cortex_m_startup)
  target_link_options(${target} PRIVATE -nostartfiles -T${ld}
                      -Wl,-Map=$<TARGET_FILE_DIR:${target}>/${target}.map
                      -Wl,--print-memory-usage)
  if(I_STACK_SIZE)
    target_link_options(${target} PRIVATE -Wl,--defsym=__stack_size__=${I_STACK_SIZE})
  endif()
  set_target_properties(${target} PROPERTIES SUFFIX .elf LINK_DEPENDS ${ld})
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DELF=$<TARGET_FILE:${target}>
            -P ${FMP_CORTEX_M_DIR}/cmake/fmp_check_no_heap.cmake
    COMMENT "no-heap check: ${target}" VERBATIM)
endfunction()

# fmp_cortex_m_size_report(<image target> [NAME <custom target>] [WEIGHTS_REGEX <re>]
#                           [POST_BUILD])
# adds a custom target (default <image>_size) that prints text/data/bss, flash and RAM
# against the budgets (FMP_FLASH_BUDGET, FMP_RAM_BUDGET), the weights separately and the
# stack high-water mark of one run under QEMU (cmake/fmp_size_report.cmake); the report is
# also written to <image dir>/<image>.size.txt.
# POST_BUILD: also print the static part (no QEMU run: the reserved stack stands in for the
# high-water mark) after every link of the image, into <image>.size-static.txt.
# The enforcing form (fails over budget) is a ctest: see tests/cross/cortex_m_tests.cmake.
set(FMP_FLASH_BUDGET 262144 CACHE STRING "Flash budget of the planner image (bytes)")
set(FMP_RAM_BUDGET 65536 CACHE STRING "RAM budget (static + stack) of the planner image (bytes)")
set(FMP_CORTEX_M_QEMU "qemu-system-arm|-M|mps2-an500|-nographic|-monitor|none|-serial|none"
    CACHE INTERNAL "qemu-system-arm command line for the size reports ('|'-separated)")
function(fmp_cortex_m_size_report target)
  cmake_parse_arguments(S "POST_BUILD" "NAME;WEIGHTS_REGEX" "" ${ARGN})
  if(NOT S_NAME)
    set(S_NAME ${target}_size)
  endif()
  set(common -DELF=$<TARGET_FILE:${target}> -DSIZE=${CMAKE_SIZE} -DNM=${CMAKE_NM}
             "-DWEIGHTS_REGEX=${S_WEIGHTS_REGEX}"
             -DFLASH_BUDGET=${FMP_FLASH_BUDGET} -DRAM_BUDGET=${FMP_RAM_BUDGET})
  add_custom_target(${S_NAME}
    COMMAND ${CMAKE_COMMAND} ${common} -DQEMU=${FMP_CORTEX_M_QEMU}
            -DOUT=$<TARGET_FILE_DIR:${target}>/${target}.size.txt
            -P ${FMP_CORTEX_M_DIR}/cmake/fmp_size_report.cmake
    DEPENDS ${target} VERBATIM USES_TERMINAL
    COMMENT "size report: ${target}")
  if(S_POST_BUILD)
    add_custom_command(TARGET ${target} POST_BUILD
      COMMAND ${CMAKE_COMMAND} ${common} -DTOP=8
              -DOUT=$<TARGET_FILE_DIR:${target}>/${target}.size-static.txt
              -P ${FMP_CORTEX_M_DIR}/cmake/fmp_size_report.cmake
      COMMENT "size report (static): ${target}" VERBATIM)
  endif()
endfunction()
