# Catch2 2.x for cross builds: Debian installs it header-only in /usr/include/catch2, with a
# config whose include directory is /usr/include itself. In a cross build that directory
# must not be on the include path (it holds the host's C library headers), so this shim
# exposes a directory that contains only a link to catch2/, and reuses Debian's Catch.cmake
# (catch_discover_tests, which honours CMAKE_CROSSCOMPILING_EMULATOR).
set(_fmp_catch2_system_dir /usr/lib/cmake/Catch2)
set(_fmp_catch2_headers /usr/include/catch2)
if(NOT EXISTS ${_fmp_catch2_headers}/catch.hpp OR NOT EXISTS ${_fmp_catch2_system_dir}/Catch.cmake)
  set(Catch2_FOUND FALSE)
  set(Catch2_NOT_FOUND_MESSAGE "Catch2 2.x headers not found in ${_fmp_catch2_headers}")
  return()
endif()
file(STRINGS ${_fmp_catch2_headers}/catch.hpp _fmp_catch2_ver REGEX "^#define CATCH_VERSION_(MAJOR|MINOR|PATCH) ")
string(REGEX REPLACE ".*MAJOR ([0-9]+).*MINOR ([0-9]+).*PATCH ([0-9]+).*" "\\1.\\2.\\3"
       Catch2_VERSION "${_fmp_catch2_ver}")
set(_fmp_catch2_inc ${CMAKE_BINARY_DIR}/_cross_include/catch2-only)
if(NOT EXISTS ${_fmp_catch2_inc}/catch2)
  file(MAKE_DIRECTORY ${_fmp_catch2_inc})
  file(CREATE_LINK ${_fmp_catch2_headers} ${_fmp_catch2_inc}/catch2 SYMBOLIC)
endif()
if(NOT TARGET Catch2::Catch2)
  add_library(Catch2::Catch2 INTERFACE IMPORTED)
  set_target_properties(Catch2::Catch2 PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${_fmp_catch2_inc})
endif()
list(APPEND CMAKE_MODULE_PATH ${_fmp_catch2_system_dir})  # include(Catch)
set(Catch2_FOUND TRUE)
