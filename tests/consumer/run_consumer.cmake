# cmake -DMODE=install|subdirectory -DFMP_SOURCE_DIR=.. -DFMP_BINARY_DIR=.. -DWORK_DIR=..
#       -DGENERATOR=.. -DCXX=.. -P run_consumer.cmake
# Configures, builds and runs examples/plan_one against fmp; any failing step fails the test.
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer ${MODE}: ${what} failed (${rc}):\n${err}")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
if(MODE STREQUAL "install")
  set(prefix ${WORK_DIR}/prefix)
  run("cmake --install" ${CMAKE_COMMAND} --install ${FMP_BINARY_DIR} --prefix ${prefix})
  foreach(f include/fmp/version.hpp include/fmp/footstep_planner.hpp include/fmp/models/return_map.hpp
            lib/cmake/fmp/fmpConfig.cmake lib/cmake/fmp/fmpConfigVersion.cmake lib/cmake/fmp/fmpTargets.cmake
            share/pkgconfig/fmp.pc share/fmp/fmp_hopper.dbc)
    if(NOT EXISTS ${prefix}/${f})
      message(FATAL_ERROR "consumer install: ${prefix}/${f} was not installed")
    endif()
  endforeach()
  # The Python module, when this build made one, is installed where Debian's python3 looks.
  file(GLOB built_module ${FMP_BINARY_DIR}/python/fmp*.so)
  file(GLOB installed_module ${prefix}/lib/python3/dist-packages/fmp*.so)
  if(built_module AND NOT installed_module)
    message(FATAL_ERROR "consumer install: the Python module was not installed under lib/python3/dist-packages")
  endif()
  file(READ ${prefix}/share/pkgconfig/fmp.pc pc)
  if(NOT pc MATCHES "Cflags: -I\\\${includedir}" OR NOT pc MATCHES "includedir=\\\${prefix}/include")
    message(FATAL_ERROR "consumer install: fmp.pc has no include path:\n${pc}")
  endif()
  set(how -DCMAKE_PREFIX_PATH=${prefix})
elseif(MODE STREQUAL "subdirectory")
  set(how -DFMP_SOURCE=${FMP_SOURCE_DIR})
else()
  message(FATAL_ERROR "MODE must be install or subdirectory, not '${MODE}'")
endif()
run("configure" ${CMAKE_COMMAND} -S ${FMP_SOURCE_DIR}/examples/plan_one -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} ${how})
run("build" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run("the example" ${WORK_DIR}/build/plan_one)
