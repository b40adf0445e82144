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

# Two processes over vcan0 (node + plant) with injected faults, junk frames by count and
# a candump log decoded afterwards. Exit 77 (skipped) when neither vcan nor UML is available.
add_test(NAME hil_can_two_process
  COMMAND ${FMP_HIL_RUN} --timeout 600 --rw ${hil_out} --
          /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/hil_can_test.sh $<TARGET_FILE:hil_can_peer> ${hil_out})
# Not RUN_SERIAL: each guest has its own kernel and vcan0, every outcome is lockstep, and a
# run on the host's vcan0 waits for the others (run-in-guest.sh). COST starts the long ones first.
set_tests_properties(hil_can_two_process PROPERTIES
  LABELS hil TIMEOUT 660 SKIP_RETURN_CODE 77 COST 15)

# The guest script on its own: boots, brings up vcan0, passes back output and exit status.
add_test(NAME hil_guest_exit_status
  COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/guest_selftest.sh ${FMP_HIL_RUN})
set_tests_properties(hil_guest_exit_status PROPERTIES
  LABELS hil TIMEOUT 300 SKIP_RETURN_CODE 77 COST 4)

# ---- closed loop: the firmware planner node (planner_node) against the aSLIP plant
# (hil_plant), two processes on vcan0 in the guest; candump log decoded with the protocol
# decoder (candump_decode); summaries judged by hil_check.py; plots in out/NAME.png.
# Wall time on this 2-core machine: ~45 s for 10,000 lockstep steps + ~5 s guest boot idle,
# ~2.3x that with both cores busy. The timeouts only catch a hang: they are ~8x the idle time.
if(TARGET planner_node AND TARGET hil_plant AND TARGET candump_decode)
  set(hil_bin $<TARGET_FILE_DIR:hil_plant>)
  set(hil_models ${PROJECT_SOURCE_DIR}/firmware/models/fmp/models)
  set(hil_scn /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/hil_scenario.sh ${FMP_HIL_RUN})

  # Every closed-loop test runs in lockstep: the plant owns the bus clock (hil_plant, lockstep;
  # planner_node --clock plant), faults and junk are drawn per frame from the seeded generator,
  # and each step ends on the node's acknowledgement, so the outcome is a function of the seed
  # and not of the machine's load. Wall-clock runs are measurements (scripts/hil-bench.sh).
  set(node_lockstep --clock plant --horizon 4 --budget-us 20000)
  string(REPLACE ";" " " node_lockstep "${node_lockstep}")

  # 10,000 steps, random goals every 20 steps, no faults, margin planner (N = 4): every apex
  # answered, the log holds every frame sent, no fall (asserted once the models are trained).
  add_test(NAME hil_closed_loop_margin
    COMMAND ${hil_scn} 900 ${hil_bin} ${hil_out} margin_10k
            "--all-answered --max-misses 0 --exact-log --max-falls 0 --models ${hil_models}"
            --node "${node_lockstep} --margin on"
            -- --steps 10000 --seed 1 --goal-every 20)
  # The same scenario (shorter) with the no-margin planner: falls reported beside it.
  add_test(NAME hil_closed_loop_nomargin
    COMMAND ${hil_scn} 600 ${hil_bin} ${hil_out} nomargin_3k
            "--all-answered --max-misses 0 --exact-log"
            --node "${node_lockstep} --margin off"
            -- --steps 3000 --seed 1 --goal-every 20)
  # The goal-box node (planner_node --goal-tolerance: the exact goal first, then an end within
  # +-0.005, +-0.01 of it) on harder goals: anywhere in the state box above y = 0.92 (lower
  # goal apexes leave no valid next action), a new one every 4 steps. Every apex answered, no
  # fall, and a plan made to the goal box (1 in this run).
  add_test(NAME hil_closed_loop_goal_box
    COMMAND ${hil_scn} 600 ${hil_bin} ${hil_out} goalbox_3k
            "--all-answered --max-misses 0 --exact-log --max-falls 0 --min-goal-box 1 --models ${hil_models}"
            --node "${node_lockstep} --margin on --goal-tolerance 0.005,0.01"
            -- --steps 3000 --seed 1 --goal-every 4 --goal-box 0.92,1.2,-1,1)
  # Faults on the plant's ApexState and GoalCommand frames (5 % dropped, 2 % corrupted, 2 %
  # duplicated, 2 % delayed behind 3 later frames), 40 junk frames per step (5 % of them on the
  # node's identifiers with a bad CRC; 40 of ~47 frames a step, the share of a bus at ~85 %
  # junk), sensor noise and three pushes. The node answers a lost ApexState from the predicted
  # state 25 ms (bus time) after it was due; the check accounts for every injected fault
  # exactly (hil_check.py --exact-faults).
  add_test(NAME hil_faults
    COMMAND ${hil_scn} 600 ${hil_bin} ${hil_out} faults_3k
            "--all-answered --max-misses 0 --exact-faults --exact-log --max-falls 0 --models ${hil_models}"
            --node "${node_lockstep} --margin on --missing-timeout-ms 25"
            -- --steps 3000 --seed 2 --goal-every 20
               --drop-pct 5 --corrupt-pct 2 --duplicate-pct 2 --delay-pct 2 --delay-frames 3
               --junk-per-step 40 --junk-protocol-pct 5
               --noise-y 0.002 --noise-xd 0.005 --push 500:0.3,1500:-0.3,2500:0.25)
  # Bus-off-like silences: in three windows of 3 steps every ApexState and GoalCommand the
  # plant sends is lost. The node answers each silenced apex from its predicted state with a
  # fallback (at most 3 in a row, its default), and plans again from the first measured apex
  # after the silence; no fall.
  add_test(NAME hil_silence
    COMMAND ${hil_scn} 600 ${hil_bin} ${hil_out} silence_1k
            "--all-answered --max-misses 0 --exact-faults --exact-log --max-falls 0 --max-handback 1 --models ${hil_models}"
            --node "${node_lockstep} --margin on --missing-timeout-ms 25"
            -- --steps 1000 --seed 3 --goal-every 20 --silence 100:3,400:3,700:3)
  # Faults beyond the bus. A node restart: the plant SIGKILLs the node at steps 150 and 400;
  # for 3 and 1 steps nothing answers (misses: the plant holds its action); then the harness
  # starts a new node, which must answer the first apex after the outage.
  add_test(NAME hil_node_restart
    COMMAND ${hil_scn} 600 ${hil_bin} ${hil_out} restart_600
            "--max-misses 4 --max-outage-answer 0 --max-falls 0 --models ${hil_models}"
            --node "${node_lockstep} --margin on --missing-timeout-ms 25" --restartable
            -- --steps 600 --seed 4 --goal-every 20 --node-restart 150:3,400:1)
  # The interface goes down (SIOCSIFFLAGS, as `ip link set vcan0 down`) for 3 and 2 steps; both
  # processes keep their sockets and go on once it is up. The node answers the apexes it missed
  # from predictions when the bus is back (late: the plant ignores them).
  add_test(NAME hil_iface_down_up
    COMMAND ${hil_scn} 600 ${hil_bin} ${hil_out} ifdown_600
            "--max-misses 5 --max-outage-answer 0 --max-late 6 --exact-log --max-falls 0 --models ${hil_models}"
            --node "${node_lockstep} --margin on --missing-timeout-ms 25"
            -- --steps 600 --seed 5 --goal-every 20 --iface-down 200:3,450:2)
  # Clock steps: the bus clock, which is the node's, jumps 10 s forward before step 150 and
  # 20 s back before step 350. No timer may fire because of a jump: every apex answered,
  # no fall, no spurious prediction (it would be a late answer).
  add_test(NAME hil_clock_step
    COMMAND ${hil_scn} 600 ${hil_bin} ${hil_out} clockstep_600
            "--all-answered --max-misses 0 --exact-log --max-falls 0 --clock-steps 2 --models ${hil_models}"
            --node "${node_lockstep} --margin on --missing-timeout-ms 25"
            -- --steps 600 --seed 6 --goal-every 20 --clock-step 150:10000,350:-20000)
  set_tests_properties(hil_closed_loop_nomargin hil_closed_loop_goal_box hil_faults hil_silence hil_node_restart
                       hil_iface_down_up hil_clock_step PROPERTIES
    LABELS hil TIMEOUT 660 SKIP_RETURN_CODE 77 COST 10)
  set_tests_properties(hil_faults PROPERTIES COST 45)
  set_tests_properties(hil_closed_loop_margin PROPERTIES
    LABELS hil TIMEOUT 960 SKIP_RETURN_CODE 77 COST 45)
endif()
