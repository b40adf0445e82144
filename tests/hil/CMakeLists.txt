# Guest-kernel tests (label hil): need a kernel with CAN. host_tools/hil/run-in-guest.sh runs
# them on the host when vcan0 can be created there, else inside a user-mode-linux guest.
if(NOT TARGET fmp::socketcan)
  return()
endif()

add_executable(hil_can_peer hil_can_peer.cpp)
target_link_libraries(hil_can_peer PRIVATE fmp::socketcan fmp::firmware_strict)
fmp_warnings(hil_can_peer)

set(FMP_HIL_RUN ${PROJECT_SOURCE_DIR}/host_tools/hil/run-in-guest.sh)
set(hil_out ${CMAKE_CURRENT_BINARY_DIR}/out)

# Two processes over vcan0 (node + plant) with injected faults, cangen junk at high load and
# a candump log decoded afterwards. Exit 77 (skipped) when neither vcan nor UML is available.
add_test(NAME hil_can_two_process
  COMMAND ${FMP_HIL_RUN} --timeout 240 --rw ${hil_out} --
          /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/hil_can_test.sh $<TARGET_FILE:hil_can_peer> ${hil_out})
set_tests_properties(hil_can_two_process PROPERTIES
  LABELS hil TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

# The guest script on its own: boots, brings up vcan0, passes back output and exit status.
add_test(NAME hil_guest_exit_status
  COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/guest_selftest.sh ${FMP_HIL_RUN})
set_tests_properties(hil_guest_exit_status PROPERTIES
  LABELS hil TIMEOUT 90 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
