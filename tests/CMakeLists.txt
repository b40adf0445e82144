# Catch2 2.13 (Debian). Each subfolder mirrors a part of the tree and owns its CMakeLists.

# Bare metal (the cortex-m7 preset): Catch2 needs a heap, exceptions and a hosted C library,
# so only tests/cross is added; its tests are images run under qemu-system-arm.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cross/CMakeLists.txt)
    add_subdirectory(cross)
  endif()
  return()
endif()

find_package(Catch2 2 REQUIRED)
include(Catch)

# The test drivers are compiled at -O1: they cost their instantiations, and -O1 builds them
# 20-30 % faster than -O3. What they call through fmp::planner_instances, the tools, the HIL
# binaries, the benchmarks and the bare-metal images keep the build type's level.
option(FMP_TEST_DRIVERS_O1 "Compile the test drivers at -O1 in optimized builds" ON)

add_library(fmp_test_main STATIC test_main.cpp)
target_link_libraries(fmp_test_main PUBLIC Catch2::Catch2)

# fmp_add_test(NAME SOURCES a.cpp b.cpp LIBS x y [LABELS l1 l2] [PREFIX p]): a Catch2
# executable whose test cases are registered one by one with ctest (names prefixed by p, for
# a second build of the same sources).
function(fmp_add_test name)
  cmake_parse_arguments(T "" "PREFIX" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE fmp_test_main ${T_LIBS})
  if(FMP_TEST_DRIVERS_O1)
    target_compile_options(${name} PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O1>)
  endif()
  target_compile_definitions(${name} PRIVATE
    FMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FMP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  fmp_warnings(${name})
  catch_discover_tests(${name} TEST_PREFIX "${T_PREFIX}")
  # Labels are set by a script of our own, included after the discovered tests: Catch2 2.13
  # passes PROPERTIES through a command line that splits a list, so only the first label
  # would survive there. Its discovery script names the tests in ${name}_TESTS.
  set(labels unit ${T_LABELS})
  set(labels_script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE "${labels_script}"
       "if(DEFINED ${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${labels}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_script}")
  set_property(GLOBAL APPEND PROPERTY FMP_TEST_TARGETS ${name})
endfunction()

# Firmware-only builds (the cross presets, FMP_BUILD_HOST_TOOLS=OFF) skip what needs the
# host tools, in two steps; with host tools ON everything is added and nothing is dropped.
#  1. tests/<X> is not added when host_tools/<X> exists: it tests a host tool (the tests
#     mirror the tree: common, sim, data, hil, ...).
#  2. A test in the remaining folders that links a namespaced target which does not exist in
#     this build (e.g. fmp::qp_io) is dropped: that link is removed, the test is not built
#     (EXCLUDE_FROM_ALL) and not registered with ctest.
if(FMP_BUILD_HOST_TOOLS)
  fmp_add_subdirectories()
else()
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
       ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child ${children})
    if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/host_tools/${child})
      message(STATUS "tests: skipping tests/${child} (tests host_tools/${child}; FMP_BUILD_HOST_TOOLS is OFF)")
    elseif(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child}
           AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
  get_property(fmp_tests GLOBAL PROPERTY FMP_TEST_TARGETS)
  foreach(t IN LISTS fmp_tests)
    get_target_property(t_libs ${t} LINK_LIBRARIES)
    set(missing "")
    set(kept "")
    foreach(lib IN LISTS t_libs)
      if(lib MATCHES "^[A-Za-z0-9_]+::[A-Za-z0-9_]+$" AND NOT TARGET ${lib})
        list(APPEND missing ${lib})
      else()
        list(APPEND kept ${lib})
      endif()
    endforeach()
    if(missing)
      message(STATUS "tests: not building ${t} (needs ${missing}; FMP_BUILD_HOST_TOOLS is OFF)")
      set_target_properties(${t} PROPERTIES LINK_LIBRARIES "${kept}" EXCLUDE_FROM_ALL ON)
      get_target_property(t_dir ${t} SOURCE_DIR)
      get_property(includes DIRECTORY ${t_dir} PROPERTY TEST_INCLUDE_FILES)
      list(FILTER includes EXCLUDE REGEX "/${t}_include-[^/]*\\.cmake$")
      set_property(DIRECTORY ${t_dir} PROPERTY TEST_INCLUDE_FILES "${includes}")
    endif()
  endforeach()
endif()

# A Catch2 test's labels reach ctest (only the first one did once, so `-L gate` matched
# nothing and the sanitizer preset's exclusion did not exclude): the SQP tests carry `sqp`.
add_test(NAME ctest_labels_reach_catch_tests
         COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${PROJECT_BINARY_DIR} -N -L "^sqp$")
set_tests_properties(ctest_labels_reach_catch_tests PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "Total Tests: [1-9]")
