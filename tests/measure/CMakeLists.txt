# scripts/measure.sh, the one command that writes docs/results.md (label docs):
#   measure_quick                 a --quick run into this build tree: small task counts, short
#                                 benchmark times, the `tiny` model configuration unless the
#                                 committed models' report is at hand; about 15 s on 2 cores
#   measure_quick_layout          its output has the stamp header, and every section its stamp,
#                                 its commands and its figures in the format the script writes
#   docs_results_is_measure_output  the committed docs/results.md is the output of a full run
# Host builds with tools and benchmarks only: the script runs both.
if(CMAKE_CROSSCOMPILING OR FMP_SANITIZE OR NOT FMP_BUILD_HOST_TOOLS OR NOT FMP_BUILD_BENCHMARKS)
  return()
endif()
find_program(FMP_BASH bash REQUIRED)
set(fmp_measure ${PROJECT_SOURCE_DIR}/scripts/measure.sh)
set(fmp_measure_out ${CMAKE_CURRENT_BINARY_DIR}/quick)

add_test(NAME measure_quick
  COMMAND ${FMP_BASH} ${fmp_measure} --quick --no-build --build-dir ${PROJECT_BINARY_DIR} --models-config tiny
          --out ${fmp_measure_out}/results.md --work ${fmp_measure_out}/raw
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(measure_quick PROPERTIES LABELS docs TIMEOUT 300 FIXTURES_SETUP fmp_measure_quick)

add_test(NAME measure_quick_layout
  COMMAND ${FMP_BASH} ${fmp_measure} --check-quick ${fmp_measure_out}/results.md
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(measure_quick_layout PROPERTIES LABELS docs TIMEOUT 60 FIXTURES_REQUIRED fmp_measure_quick)

add_test(NAME docs_results_is_measure_output
  COMMAND ${FMP_BASH} ${fmp_measure} --check ${PROJECT_SOURCE_DIR}/docs/results.md
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_results_is_measure_output PROPERTIES LABELS docs TIMEOUT 60)
