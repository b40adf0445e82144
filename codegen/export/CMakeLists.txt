# The exporter: trained host model -> constexpr C++ header (firmware/models, tests/mlp/generated).
add_library(fmp_codegen exporter.cpp presets.cpp)
add_library(fmp::codegen ALIAS fmp_codegen)
target_include_directories(fmp_codegen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fmp_codegen PUBLIC fmp::train)
fmp_warnings(fmp_codegen)

add_executable(export_model export_model.cpp)
target_link_libraries(export_model PRIVATE fmp::codegen)
target_compile_definitions(export_model PRIVATE FMP_PROJECT_VERSION="${PROJECT_VERSION}")
set_target_properties(export_model PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
fmp_warnings(export_model)
