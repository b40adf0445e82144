# The Python module `fmp` (pybind11): the firmware planner, the simulator step and the
# committed models' predictions on numpy arrays. Optional: skipped, with a message, when
# pybind11 or the Python headers are missing.
if(FMP_SANITIZE)
  # ASan in an extension module only works with libasan LD_PRELOADed into the interpreter.
  message(STATUS "fmp: Python module skipped (FMP_SANITIZE is ON)")
  return()
endif()
if(CMAKE_CROSSCOMPILING)
  message(STATUS "fmp: Python module skipped (cross compiling)")
  return()
endif()

# Debian's pybind11-dev and python3-numpy belong to /usr/bin/python3; an interpreter earlier
# on PATH (pyenv, a venv) may lack numpy. -DPython3_EXECUTABLE=... still chooses another.
if(NOT DEFINED Python3_EXECUTABLE AND NOT DEFINED Python3_ROOT_DIR AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
# Python3 first: pybind11 then uses it (FindPython mode) instead of its own FindPythonLibsNew.
find_package(Python3 COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "fmp: Python module skipped (needs pybind11-dev and python3-dev)")
  return()
endif()

# No -flto from pybind11: the planner and simulator libraries are not LTO-built, so it would
# only add a serial LTO link step (and its lto-wrapper warning). Directory scope: python/ only.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(fmp_python fmp_module.cpp)
target_link_libraries(fmp_python PRIVATE fmp::planning fmp::sim fmp::robot fmp::firmware)
set_target_properties(fmp_python PROPERTIES
  OUTPUT_NAME fmp
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python
  # tests/python runs the module with the interpreter it was built for.
  FMP_PYTHON_EXECUTABLE ${Python3_EXECUTABLE})
fmp_warnings(fmp_python)
message(STATUS "fmp: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

if(FMP_INSTALL)
  # Not CMAKE_INSTALL_LIBDIR: on Debian that is lib/<multiarch>, which Python does not search.
  set(FMP_PYTHON_INSTALL_DIR lib/python3/dist-packages
      CACHE STRING "Where the Python module fmp is installed")
  install(TARGETS fmp_python LIBRARY DESTINATION ${FMP_PYTHON_INSTALL_DIR} COMPONENT python)
endif()
