# Robot descriptions (robots/*.json): parsing, checking, nondimensionalising. The paper's robot
# is compiled in from robots/aslip-paper.json, as every tool's default.
set(fmp_paper_robot_json ${PROJECT_SOURCE_DIR}/robots/aslip-paper.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${fmp_paper_robot_json})
file(READ ${fmp_paper_robot_json} FMP_PAPER_ROBOT_JSON)
configure_file(paper_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/paper_text.cpp @ONLY)
add_library(fmp_robot description.cpp ${CMAKE_CURRENT_BINARY_DIR}/paper_text.cpp)
add_library(fmp::robot ALIAS fmp_robot)
target_include_directories(fmp_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(fmp_robot PUBLIC fmp::sim fmp::firmware PRIVATE nlohmann_json::nlohmann_json)
fmp_warnings(fmp_robot)
set_target_properties(fmp_robot PROPERTIES POSITION_INDEPENDENT_CODE ON)
