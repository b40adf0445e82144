# Robot descriptions (robots/*.json): parsing, checking, nondimensionalising. The build's robot
# (FMP_ROBOT, by default robots/aslip-paper.json) is compiled in, as every tool's default.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${FMP_ROBOT})
file(READ ${FMP_ROBOT} FMP_BUILTIN_ROBOT_JSON)
get_filename_component(FMP_BUILTIN_ROBOT_FILE ${FMP_ROBOT} NAME)
configure_file(builtin_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_text.cpp @ONLY)
add_library(fmp_robot description.cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_text.cpp)
add_library(fmp::robot ALIAS fmp_robot)
target_include_directories(fmp_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(fmp_robot PUBLIC fmp::sim fmp::firmware PRIVATE nlohmann_json::nlohmann_json)
fmp_warnings(fmp_robot)
set_target_properties(fmp_robot PROPERTIES POSITION_INDEPENDENT_CODE ON)
