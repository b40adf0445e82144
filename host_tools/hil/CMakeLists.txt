# The HIL harness: the aSLIP plant on a CAN bus (scenarios, faults, logs, summary) and the
# candump log decoder. Linux only (SocketCAN). The guest runner run-in-guest.sh lives here too.
if(NOT TARGET fmp::socketcan)
  return()
endif()
add_library(fmp_hil plant.cpp candump.cpp)
add_library(fmp::hil ALIAS fmp_hil)
target_include_directories(fmp_hil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fmp_hil PUBLIC fmp::sim fmp::robot fmp::socketcan fmp::firmware fmp::common)
fmp_warnings(fmp_hil)
