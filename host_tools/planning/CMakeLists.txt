add_library(fmp_planning planning.cpp planning_goal_box.cpp)
add_library(fmp::planning ALIAS fmp_planning)
target_include_directories(fmp_planning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fmp_planning PUBLIC fmp::firmware fmp::common PRIVATE fmp::planner_instances)
fmp_warnings(fmp_planning)
# Position-independent so that the Python module (python/) can link it into a shared object.
set_target_properties(fmp_planning PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The sanitizer build's instances hold only the planners its tests run (firmware/instances).
if(FMP_SANITIZE)
  target_compile_definitions(fmp_planning PRIVATE FMP_TESTED_PLANNERS_ONLY=1)
endif()
