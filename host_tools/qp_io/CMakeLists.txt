# Reader for the dense QP text format of tests/data/qp (see tests/data/README.md).
add_library(fmp_qp_io qp_io.cpp)
add_library(fmp::qp_io ALIAS fmp_qp_io)
target_include_directories(fmp_qp_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fmp_qp_io PUBLIC fmp::firmware)
fmp_warnings(fmp_qp_io)
