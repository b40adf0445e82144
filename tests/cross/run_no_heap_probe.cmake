# The no-heap test: builds one probe image of tests/cross/no_heap_probe with the cortex-m7
# toolchain. PROBE=clean must link; PROBE=malloc / new must fail at link time, with the
# no-heap check's message (not for some other reason).
#   -DPROBE= -DSOURCE_DIR= -DBINARY_DIR= -DTOOLCHAIN= -DPLATFORM_DIR= -P run_no_heap_probe.cmake
if(NOT EXISTS ${BINARY_DIR}/build.ninja)
  execute_process(
    COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${BINARY_DIR} -G Ninja
            -DCMAKE_TOOLCHAIN_FILE=${TOOLCHAIN} -DFMP_CORTEX_M_DIR=${PLATFORM_DIR}
            -DCMAKE_BUILD_TYPE=Release
    OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "configuring the probe project failed:\n${out}${err}")
  endif()
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BINARY_DIR} --target probe_${PROBE} -j1
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
message("${out}${err}")
if(PROBE STREQUAL "clean")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "probe_clean (no allocation) failed to link")
  endif()
else()
  if(rc EQUAL 0)
    message(FATAL_ERROR "probe_${PROBE} allocates but LINKED: the no-heap check is broken")
  endif()
  if(NOT "${out}${err}" MATCHES "fmp no-heap: (malloc|operator new)")
    message(FATAL_ERROR "probe_${PROBE} failed, but not with the no-heap message")
  endif()
  message("probe_${PROBE}: link failed as required (allocation rejected)")
endif()
