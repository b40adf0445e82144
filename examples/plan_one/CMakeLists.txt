# An example project that uses fmp the way another team would: against an installed package
# (-DCMAKE_PREFIX_PATH=<prefix>) or, with -DFMP_SOURCE=<fmp checkout>, through add_subdirectory.
cmake_minimum_required(VERSION 3.20)
project(fmp_consumer LANGUAGES CXX)

if(FMP_SOURCE)
  set(FMP_BUILD_HOST_TOOLS OFF CACHE BOOL "" FORCE)
  set(FMP_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(FMP_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
  add_subdirectory(${FMP_SOURCE} fmp EXCLUDE_FROM_ALL)
else()
  find_package(fmp 0.2 REQUIRED)
endif()

add_executable(plan_one main.cpp)
target_link_libraries(plan_one PRIVATE fmp::firmware)
