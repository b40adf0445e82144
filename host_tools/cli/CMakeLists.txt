# Command-line tools. Each tool has NAME.cpp and NAME.cmake (which calls fmp_add_tool);
# built tools land in <build>/bin/.
function(fmp_add_tool name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE fmp::common fmp::firmware ${T_LIBS})  # fmp::firmware: fmp/version.hpp
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  fmp_warnings(${name})
endfunction()
file(GLOB tool_cmake ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT tool_cmake)
foreach(f ${tool_cmake})
  include(${f})
endforeach()
