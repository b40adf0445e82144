# fmp::Status is [[nodiscard]] and the project builds with -Werror=unused-result: a dropped
# status is a compile error. The same snippet with the status used compiles, so the failure
# is the discard and nothing else.
get_target_property(fmp_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(fmp_snippet_cmd ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -Werror=unused-result
    -I${PROJECT_SOURCE_DIR}/firmware/include -I${fmp_eigen_inc} ${CMAKE_CURRENT_SOURCE_DIR}/discarded_status.cpp)
add_test(NAME status_discarded_is_a_compile_error COMMAND ${fmp_snippet_cmd} -DFMP_DISCARD)
add_test(NAME status_used_compiles COMMAND ${fmp_snippet_cmd})
set_tests_properties(status_discarded_is_a_compile_error PROPERTIES WILL_FAIL TRUE LABELS unit)
set_tests_properties(status_used_compiles PROPERTIES LABELS unit)

# Sizes known at compile time are checked at compile time.
set(fmp_sizes_cmd ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -I${PROJECT_SOURCE_DIR}/firmware/include
    -I${PROJECT_SOURCE_DIR}/firmware/models -I${fmp_eigen_inc} ${CMAKE_CURRENT_SOURCE_DIR}/static_sizes.cpp)
add_test(NAME static_sizes_valid_compile COMMAND ${fmp_sizes_cmd} -DFMP_NODE_N=15 -DFMP_SQP_NX=1)
add_test(NAME static_sizes_node_horizon_16_is_a_compile_error COMMAND ${fmp_sizes_cmd} -DFMP_NODE_N=16 -DFMP_SQP_NX=1)
add_test(NAME static_sizes_sqp_without_variables_is_a_compile_error COMMAND ${fmp_sizes_cmd} -DFMP_SQP_NX=0)
set_tests_properties(static_sizes_valid_compile PROPERTIES LABELS unit)
set_tests_properties(static_sizes_node_horizon_16_is_a_compile_error PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "GoalCommand.Horizon")
set_tests_properties(static_sizes_sqp_without_variables_is_a_compile_error PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "at least one variable")
