# The ground truth of planning tasks from the true simulator alone (no learned model verdict).
add_library(fmp_feasibility feasibility.cpp)
add_library(fmp::feasibility ALIAS fmp_feasibility)
target_include_directories(fmp_feasibility PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fmp_feasibility PUBLIC fmp::sim fmp::robot fmp::planning)
fmp_warnings(fmp_feasibility)
