# The API reference (Doxygen, Debian's package): target `docs` writes <build>/docs/html, and
# the test docs_doxygen_warning_free fails on any Doxygen warning. Skipped without doxygen.
find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "fmp: doxygen not found, no docs target")
  return()
endif()
set(FMP_DOCS_DIR ${PROJECT_BINARY_DIR}/docs)
configure_file(${PROJECT_SOURCE_DIR}/docs/Doxyfile.in ${FMP_DOCS_DIR}/Doxyfile @ONLY)
add_custom_target(docs COMMAND ${DOXYGEN_EXECUTABLE} ${FMP_DOCS_DIR}/Doxyfile
                  WORKING_DIRECTORY ${FMP_DOCS_DIR} COMMENT "API reference: ${FMP_DOCS_DIR}/html/index.html" VERBATIM)
if(FMP_BUILD_TESTS)
  add_test(NAME docs_doxygen_warning_free
           COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN_EXECUTABLE} -DDOXYFILE=${FMP_DOCS_DIR}/Doxyfile
                   -DLOG=${FMP_DOCS_DIR}/warnings.log -P ${PROJECT_SOURCE_DIR}/cmake/fmp_check_docs.cmake)
  set_tests_properties(docs_doxygen_warning_free PROPERTIES LABELS "docs" TIMEOUT 300)
endif()
