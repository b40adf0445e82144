# cmake -DDOXYGEN=.. -DDOXYFILE=.. -DLOG=.. -P fmp_check_docs.cmake: runs Doxygen and fails if
# it exits non-zero or writes any warning.
file(REMOVE ${LOG})
get_filename_component(dir ${DOXYFILE} DIRECTORY)
execute_process(COMMAND ${DOXYGEN} ${DOXYFILE} WORKING_DIRECTORY ${dir} RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "doxygen failed (${rc}):\n${out}${err}")
endif()
set(warnings "")
if(EXISTS ${LOG})
  file(READ ${LOG} warnings)
endif()
string(STRIP "${warnings}${err}" warnings)
if(NOT warnings STREQUAL "")
  message(FATAL_ERROR "doxygen warnings:\n${warnings}")
endif()
message("doxygen: no warnings")
