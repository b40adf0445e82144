# The learned-models pipeline: data -> labels -> training -> export -> report.
add_library(fmp_models pipeline.cpp aggregation.cpp report.cpp)
add_library(fmp::models ALIAS fmp_models)
target_include_directories(fmp_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(fmp_models PUBLIC fmp::data fmp::train fmp::codegen fmp::firmware fmp::common PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(fmp_models PRIVATE FMP_VERSION="${PROJECT_VERSION}")
fmp_warnings(fmp_models)
