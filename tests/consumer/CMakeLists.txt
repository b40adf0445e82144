# examples/plan_one, built as a separate project the way a user builds it: once against the
# installed package (find_package(fmp 0.2)), once through add_subdirectory. Host only: the
# example builds with the host compiler, and the sanitizer build adds nothing to it.
if(CMAKE_CROSSCOMPILING OR FMP_SANITIZE OR NOT FMP_INSTALL)
  return()
endif()
foreach(mode install subdirectory)
  add_test(NAME consumer_${mode}
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DFMP_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DFMP_BINARY_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${mode}
                   -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
  set_tests_properties(consumer_${mode} PROPERTIES LABELS "consumer" TIMEOUT 900)
endforeach()
add_test(NAME consumer_readme_example_is_the_built_one
         COMMAND ${CMAKE_COMMAND} -DFMP_SOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_example.cmake)
set_tests_properties(consumer_readme_example_is_the_built_one PROPERTIES LABELS "consumer")
