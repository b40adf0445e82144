# The Python module (python/): unittest (no pytest), run with the interpreter that the module
# was built for, which finds it through PYTHONPATH.
if(NOT TARGET fmp_python)
  return()
endif()
add_test(NAME python_module
         COMMAND $<TARGET_PROPERTY:fmp_python,FMP_PYTHON_EXECUTABLE> ${CMAKE_CURRENT_SOURCE_DIR}/test_fmp.py -v)
set_tests_properties(python_module PROPERTIES
  LABELS "unit;python"
  ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:fmp_python>"
  TIMEOUT 300)
