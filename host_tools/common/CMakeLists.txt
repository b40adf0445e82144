add_library(fmp_common csv.cpp)
add_library(fmp::common ALIAS fmp_common)
target_include_directories(fmp_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
find_package(Threads REQUIRED)
target_link_libraries(fmp_common PUBLIC Threads::Threads)
fmp_warnings(fmp_common)
# Position-independent so that the Python module (python/) can link it into a shared object.
set_target_properties(fmp_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
