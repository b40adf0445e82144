# fmp::planner_instances: the planners that the host tools and tests use, FootstepPlanner<S, N>
# for S = double, float and N = 1..6 over the committed models and the goal-box planners,
# instantiated once per build (a build without the host tools compiles only the tests' ones).
# A unit that includes fmp/planner_instances.hpp and links this library does not compile the
# planner's solve itself (about 8 s of g++ per planner). Not installed: the firmware stays
# header-only for users, who may instantiate their own planners the same way.
set(instance_sources planners_double.cpp planners_float.cpp planners_goal_box.cpp)
if(FMP_BUILD_HOST_TOOLS)
  list(APPEND instance_sources planners_goal_box_tools.cpp)
  # The sanitizer build leaves out the tools' planners that its tests never run (the host tools
  # then refuse those precisions and horizons: FMP_TESTED_PLANNERS_ONLY in host_tools/planning).
  if(NOT FMP_SANITIZE)
    list(APPEND instance_sources planners_float_tools.cpp planners_goal_box_tools_long.cpp)
  endif()
endif()
add_library(fmp_planner_instances STATIC ${instance_sources})
add_library(fmp::planner_instances ALIAS fmp_planner_instances)
target_include_directories(fmp_planner_instances PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fmp_planner_instances PUBLIC fmp::firmware_strict)
fmp_warnings(fmp_planner_instances)
# Position-independent: fmp::planning links it, and the Python module links that.
set_target_properties(fmp_planner_instances PROPERTIES POSITION_INDEPENDENT_CODE ON)
