cmake_minimum_required(VERSION 3.20)
project(fmp VERSION 0.2.0 LANGUAGES CXX C
        DESCRIPTION "Failure-margin footstep planner firmware for an aSLIP hopper")

# Targets:
#   firmware/    header-only planner library (fmp::firmware), no heap, Eigen fixed-size
#   host_tools/  simulator, data, training, evaluation, HIL harness, command-line tools
#   codegen/     exporter that writes the constexpr model headers into firmware/models
#   python/      the Python module fmp (pybind11): plan, simulate, predict on numpy arrays
#   examples/    small programs built against the package (tests/consumer builds them)
#   tests/       Catch2 tests, registered with ctest
option(FMP_BUILD_HOST_TOOLS "Build the host tools (simulator, training, CLIs)" ON)
option(FMP_BUILD_TESTS "Build the tests" ON)
option(FMP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FMP_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FMP_WITH_IPOPT "Build the Ipopt reference solver for the evaluation" ON)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(fmp_is_top_level ON)
else()
  set(fmp_is_top_level OFF)
endif()
option(FMP_INSTALL "Generate the install rules (headers, CMake package, pkg-config file)" ${fmp_is_top_level})
# The robot: its description (the tools' built-in default) and the directory of its generated
# model headers (fmp/models/*.hpp). A build plans for one robot; the headers name the
# description they were trained from, and a test checks that the two agree.
set(FMP_ROBOT "${PROJECT_SOURCE_DIR}/robots/aslip-paper.json" CACHE FILEPATH "Robot description compiled in as the default")
set(FMP_MODELS_DIR "${PROJECT_SOURCE_DIR}/firmware/models" CACHE PATH "Directory holding fmp/models/return_map.hpp and failure_margin.hpp")
option(FMP_HOST_X86_64_V3 "Build host code with -march=x86-64-v3 (AVX2+FMA); the result needs such a CPU" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FmpWarnings)
if(FMP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Opt-in: AVX2 + FMA roughly halve the networks' forward + Jacobian time, but the binaries then
# need an x86-64-v3 CPU. Project-wide on purpose: mixing flags across translation units changes
# Eigen's alignment and breaks the ODR, so a consumer must build its own code with the same flag.
if(FMP_HOST_X86_64_V3)
  if(CMAKE_CROSSCOMPILING OR NOT CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    message(FATAL_ERROR "FMP_HOST_X86_64_V3=ON is for x86-64 host builds; this build targets ${CMAKE_SYSTEM_PROCESSOR}")
  endif()
  add_compile_options(-march=x86-64-v3)
  message(STATUS "fmp: host code built for x86-64-v3 (AVX2, FMA); it will not run on older CPUs")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(firmware)
if(FMP_INSTALL)
  include(FmpInstall)
endif()
if(FMP_BUILD_HOST_TOOLS)
  add_subdirectory(host_tools)
  add_subdirectory(codegen)
  add_subdirectory(python)  # the Python module, when pybind11 and the Python headers are present
endif()
if(FMP_BUILD_TESTS)
  enable_testing()
endif()
if(NOT CMAKE_CROSSCOMPILING AND NOT FMP_SANITIZE)
  include(FmpDocs)  # target docs: the API reference (Doxygen)
endif()
if(FMP_BUILD_TESTS)
  add_subdirectory(tests)
  add_subdirectory(examples)
endif()
if(FMP_BUILD_BENCHMARKS AND FMP_BUILD_HOST_TOOLS)
  add_subdirectory(benchmarks)
endif()
