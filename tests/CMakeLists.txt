# Catch2 2.13 (Debian). Each subfolder mirrors a part of the tree and owns its CMakeLists.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(fmp_test_main STATIC test_main.cpp)
target_link_libraries(fmp_test_main PUBLIC Catch2::Catch2)

# fmp_add_test(NAME SOURCES a.cpp b.cpp LIBS x y [LABELS l1 l2]): a Catch2 executable whose
# test cases are registered one by one with ctest.
function(fmp_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE fmp_test_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE
    FMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FMP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  fmp_warnings(${name})
  set(labels unit ${T_LABELS})
  catch_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()

fmp_add_subdirectories()
