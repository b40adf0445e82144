add_library(fmp_sim aslip.cpp)
add_library(fmp::sim ALIAS fmp_sim)
target_include_directories(fmp_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
fmp_warnings(fmp_sim)
# Position-independent so that the Python module (python/) can link it into a shared object.
set_target_properties(fmp_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
