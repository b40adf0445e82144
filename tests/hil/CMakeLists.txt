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

# ---- closed loop: the firmware planner node (planner_node) against the aSLIP plant
# (hil_plant), two processes on vcan0 in the guest; candump log decoded with the protocol
# decoder (candump_decode); summaries judged by hil_check.py; plots in out/NAME.png.
# Budgets on this 2-core machine: ~60 s for 10,000 lockstep steps + ~5 s guest boot.
if(TARGET planner_node AND TARGET hil_plant AND TARGET candump_decode)
  set(hil_bin $<TARGET_FILE_DIR:hil_plant>)
  set(hil_models ${PROJECT_SOURCE_DIR}/firmware/models/fmp/models)
  set(hil_scn /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/hil_scenario.sh ${FMP_HIL_RUN})

  # 10,000 steps, random goals every 20 steps, no faults, margin planner (N = 4):
  # 0 deadline misses, every apex answered; falls <= 0.5 % asserted once the models are trained.
  add_test(NAME hil_closed_loop_margin
    COMMAND ${hil_scn} 280 ${hil_bin} ${hil_out} margin_10k
            "--all-answered --max-misses 0 --max-fall-pct 0.5 --models ${hil_models}"
            --node "--horizon 4 --margin on --budget-us 20000"
            -- --steps 10000 --seed 1 --goal-every 20 --timeout-ms 1000)
  # The same scenario (shorter) with the no-margin planner: falls reported beside it.
  add_test(NAME hil_closed_loop_nomargin
    COMMAND ${hil_scn} 200 ${hil_bin} ${hil_out} nomargin_3k
            "--all-answered --max-misses 0"
            --node "--horizon 4 --margin off --budget-us 20000"
            -- --steps 3000 --seed 1 --goal-every 20 --timeout-ms 1000)
  # Faults on the plant's frames (5 % dropped, 2 % corrupted, 2 % duplicated, 2 % delayed by
  # 5 ms), junk from 3 cangen processes (>= 1500 frames/s measured on the bus = >= 37 % of a
  # 500 kbit/s classical CAN bus, ~4000 frames/s; the guest's one CPU bounds it: 1850-2400
  # frames/s over 6 runs on this 2-core machine, so 2000 failed about one run in two, and a
  # fourth cangen process only lowered it),
  # sensor noise and pushes. The node answers a missing apex after 30 ms from the predicted
  # state; misses (the plant holds the previous action) <= 1 % of the steps. candump itself
  # drops frames under this junk load, the more the busier the host (46-75 % of the run logged
  # on a quiet machine, 24 % while a 2-core host also ran an Ipopt evaluation), so here the log
  # need only decode and hold 5 % of the run; the fault-free runs check the log in full.
  add_test(NAME hil_faults
    COMMAND ${hil_scn} 240 ${hil_bin} ${hil_out} faults_3k
            "--max-miss-pct 1 --min-junk-fps 1500 --min-rejected 1 --max-fall-pct 2 --min-logged-share 0.05 --models ${hil_models}"
            --junk 0.25 --junk-procs 3 --node "--horizon 4 --margin on --budget-us 20000 --missing-timeout-ms 30"
            -- --steps 3000 --seed 2 --goal-every 20 --timeout-ms 200
               --drop-pct 5 --corrupt-pct 2 --duplicate-pct 2 --delay-pct 2 --delay-ms 5
               --noise-y 0.002 --noise-xd 0.005 --push 500:0.3,1500:-0.3,2500:0.25)
  set_tests_properties(hil_closed_loop_margin hil_closed_loop_nomargin hil_faults PROPERTIES
    LABELS hil TIMEOUT 320 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()
