# The tools' contract (exit codes, --help, --version, rejected arguments): one ctest per tool,
# run by Python (tests/cli/test_tool_contract.py); run_tool's own mapping in test_tool.cpp.
fmp_add_test(test_tool SOURCES test_tool.cpp LIBS fmp::firmware)
target_include_directories(test_tool PRIVATE ${PROJECT_SOURCE_DIR}/host_tools)
fmp_add_test(test_predict SOURCES test_predict.cpp LIBS fmp::common fmp::firmware)
add_dependencies(test_predict predict)
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "tests/cli: no python3, the tool contract tests are skipped")
  return()
endif()
foreach(tool "aslip step" "aslip trajectory" plan predict feasibility build_models evaluate qp_solve candump_decode planner_node hil_plant)
  string(REPLACE " " "_" test_name "${tool}")
  add_test(NAME tool_contract.${test_name}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_tool_contract.py
                   ${PROJECT_BINARY_DIR}/bin ${PROJECT_VERSION} ${PROJECT_SOURCE_DIR} "${tool}")
  set_tests_properties(tool_contract.${test_name} PROPERTIES LABELS "cli" TIMEOUT 300)
endforeach()
