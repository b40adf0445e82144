# Bare-metal tests (cortex-m7 preset), run by ctest:
#   cortex_m7.selftest          the self-test image under qemu-system-arm (exit status 0),
#                               all checks but the planner's
#   cortex_m7.selftest.planner  the planner checks (fixed tasks, N = 3, 4, float, double)
#   cortex_m7.selftest.icount   the same image under -icount: calibration + measurements
#   cortex_m7.selftest.qp_icount_gate   the QP's counts on random QPs against qp_icount_baseline.txt
#                               (FAILS when one grows by more than 2 %)
#   cortex_m7.planner_image     the planner-only image (FootstepPlanner<float, 4>): its tasks
#   cortex_m7.planner_image.icount   instructions per cold plan() / warm replan()
#   cortex_m7.planner_image.deadline  worst overshoot of instruction budgets, 1000 tasks each
#   cortex_m7.planner_image.icount_gate   those counts against planner_icount_baseline.txt
#                               (FAILS when one grows by more than 2 %)
#   cortex_m7.planner_image.size     size report; FAILS when flash > FMP_FLASH_BUDGET or
#                               RAM (.data + .bss + stack high-water mark) > FMP_RAM_BUDGET
#   cortex_m7.node_image        PlannerNode<float, 4> on a recorded HIL frame sequence: the same
#                               apexes answered as by the HIL run's node
#   cortex_m7.node_image.icount instructions per answered frame, the fallback search
#   cortex_m7.node_image.size   its size report against the flash and RAM budgets
#   cortex_m7.no_heap.*         the no-heap link check: clean code links, allocations don't
# fmp_icount_gate(NAME LOG BASELINE FIXTURE LABELS): no count in the -icount run's LOG may
# grow by more than 2 % over the committed BASELINE (icount_gate.py; deterministic under
# -icount); NAME_rejects_growth shows the gate failing (exit 1) against the baseline x 0.97.
find_program(FMP_PYTHON3 python3)
function(fmp_icount_gate name log baseline fixture labels)
  if(NOT FMP_PYTHON3)
    return()
  endif()
  set(_gate ${FMP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/icount_gate.py ${CMAKE_CURRENT_BINARY_DIR}/${log}
            ${CMAKE_CURRENT_SOURCE_DIR}/${baseline})
  add_test(NAME ${name} COMMAND ${_gate})
  string(REPLACE ";" " " _gate_sh "${_gate}")
  add_test(NAME ${name}_rejects_growth COMMAND /bin/sh -c "${_gate_sh} --scale-baseline 0.97; test $? -eq 1")
  set_tests_properties(${name} ${name}_rejects_growth PROPERTIES FIXTURES_REQUIRED ${fixture} LABELS "${labels}")
endfunction()

set(FMP_QEMU_SYSTEM_ARM qemu-system-arm CACHE STRING "qemu-system-arm for the bare-metal tests")
set(FMP_ICOUNT_SHIFT 3 CACHE STRING "QEMU -icount shift for instruction counts (2^S ns/insn)")
set(_qemu ${FMP_QEMU_SYSTEM_ARM} -M mps2-an500 -nographic -monitor none -serial none)

if(TARGET fmp_selftest)
  string(REPLACE ";" "|" _qemu_arg "${_qemu}")
  set(_run ${CMAKE_CURRENT_SOURCE_DIR}/run_qemu_image.cmake)
  # Everything but the planner: platform, Status, Eigen, MLP, QP, generated models.
  add_test(NAME cortex_m7.selftest
    COMMAND ${CMAKE_COMMAND} "-DQEMU=${_qemu_arg}" -DIMAGE=$<TARGET_FILE:fmp_selftest>
            -DSEMIHOSTING_ARGS=skip=planner "-DREQUIRE=RESULT: PASS"
            -DLOG=${CMAKE_CURRENT_BINARY_DIR}/fmp_selftest.log -DTIMEOUT=240 -P ${_run})
  set_tests_properties(cortex_m7.selftest PROPERTIES TIMEOUT 300 LABELS "cross;qemu")
  # The planner on its fixed tasks (N = 3, 4; float, double).
  add_test(NAME cortex_m7.selftest.planner
    COMMAND ${CMAKE_COMMAND} "-DQEMU=${_qemu_arg}" -DIMAGE=$<TARGET_FILE:fmp_selftest>
            -DSEMIHOSTING_ARGS=only=planner "-DREQUIRE=RESULT: PASS"
            -DLOG=${CMAKE_CURRENT_BINARY_DIR}/fmp_selftest.planner.log -DTIMEOUT=240 -P ${_run})
  set_tests_properties(cortex_m7.selftest.planner PROPERTIES TIMEOUT 300
    LABELS "cross;qemu;planner")
  # Instruction counts (-icount): calibration, then every measurement; no checks.
  add_test(NAME cortex_m7.selftest.icount
    COMMAND ${CMAKE_COMMAND}
            "-DQEMU=${_qemu_arg}|-icount|shift=${FMP_ICOUNT_SHIFT},align=off"
            -DIMAGE=$<TARGET_FILE:fmp_selftest>
            -DSEMIHOSTING_ARGS=nochecks,icount=${FMP_ICOUNT_SHIFT}
            "-DREQUIRE=PASS icount.calibration.*RESULT: PASS"
            -DLOG=${CMAKE_CURRENT_BINARY_DIR}/fmp_selftest.icount.log -DTIMEOUT=240 -P ${_run})
  set_tests_properties(cortex_m7.selftest.icount PROPERTIES TIMEOUT 300
    LABELS "cross;qemu;icount" FIXTURES_SETUP fmp_m7_selftest_icount_log)
  # The same 2 % gate for the QP's counts on its random dense QPs (qp_icount_baseline.txt).
  fmp_icount_gate(cortex_m7.selftest.qp_icount_gate fmp_selftest.icount.log qp_icount_baseline.txt
                  fmp_m7_selftest_icount_log "cross;icount;gate")
endif()

# fmp_m7_image_tests(NAME TARGET LABEL ICOUNT_REQUIRE): the three tests every product image has:
#   NAME         the image's checks (exit status 0, "RESULT: PASS")
#   NAME.icount  -icount: calibration and measurements; ICOUNT_REQUIRE must appear in the log
#   NAME.size    the size report, FAILS over FMP_FLASH_BUDGET or FMP_RAM_BUDGET
# Logs: <build>/tests/cross/TARGET.log, TARGET.icount.log, TARGET.size.txt.
function(fmp_m7_image_tests name target label icount_require)
  string(REPLACE ";" "|" qemu_arg "${_qemu}")
  set(run ${CMAKE_CURRENT_SOURCE_DIR}/run_qemu_image.cmake)
  set(img $<TARGET_FILE:${target}>)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${target})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} "-DQEMU=${qemu_arg}" -DIMAGE=${img} "-DREQUIRE=RESULT: PASS"
            -DLOG=${out}.log -DTIMEOUT=240 -P ${run})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300 LABELS "cross;qemu;${label}")
  add_test(NAME ${name}.icount
    COMMAND ${CMAKE_COMMAND}
            "-DQEMU=${qemu_arg}|-icount|shift=${FMP_ICOUNT_SHIFT},align=off"
            -DIMAGE=${img} -DSEMIHOSTING_ARGS=nochecks,icount=${FMP_ICOUNT_SHIFT}
            "-DREQUIRE=PASS icount.calibration.*${icount_require}.*RESULT: PASS"
            -DLOG=${out}.icount.log -DTIMEOUT=240 -P ${run})
  set_tests_properties(${name}.icount PROPERTIES TIMEOUT 300 LABELS "cross;qemu;icount;${label}")
  add_test(NAME ${name}.size
    COMMAND ${CMAKE_COMMAND} -DELF=${img} -DSIZE=${CMAKE_SIZE} -DNM=${CMAKE_NM}
            "-DQEMU=${qemu_arg}" -DENFORCE=ON
            -DFLASH_BUDGET=${FMP_FLASH_BUDGET} -DRAM_BUDGET=${FMP_RAM_BUDGET}
            -DOUT=${out}.size.txt -P ${FMP_CORTEX_M_DIR}/cmake/fmp_size_report.cmake)
  set_tests_properties(${name}.size PROPERTIES TIMEOUT 300 LABELS "cross;qemu;size;${label}")
endfunction()

if(TARGET fmp_planner_image)
  string(REPLACE ";" "|" _qemu_arg "${_qemu}")
  set(_run ${CMAKE_CURRENT_SOURCE_DIR}/run_qemu_image.cmake)
  set(_img $<TARGET_FILE:fmp_planner_image>)
  fmp_m7_image_tests(cortex_m7.planner_image fmp_planner_image planner "measure planner.n4.float/plan")
  set_tests_properties(cortex_m7.planner_image.icount PROPERTIES FIXTURES_SETUP fmp_m7_icount_log)
  # Deadlines that hold on the instruction clock: 1000 random cold plans per budget (0.5-4 M
  # instructions); the image FAILS a budget whose worst overshoot exceeds 10 % + 50 000.
  add_test(NAME cortex_m7.planner_image.deadline
    COMMAND ${CMAKE_COMMAND}
            "-DQEMU=${_qemu_arg}|-icount|shift=${FMP_ICOUNT_SHIFT},align=off"
            -DIMAGE=${_img} -DSEMIHOSTING_ARGS=nochecks,icount=${FMP_ICOUNT_SHIFT},only=deadline,tasks=1000
            "-DREQUIRE=budget 4000000 instructions.*RESULT: PASS"
            -DLOG=${CMAKE_CURRENT_BINARY_DIR}/fmp_planner_image.deadline.log -DTIMEOUT=540 -P ${_run})
  set_tests_properties(cortex_m7.planner_image.deadline PROPERTIES TIMEOUT 600
    LABELS "cross;qemu;icount;planner")
  # The instruction-count gate on the planner image's counts.
  fmp_icount_gate(cortex_m7.planner_image.icount_gate fmp_planner_image.icount.log planner_icount_baseline.txt
                  fmp_m7_icount_log "cross;icount;gate;planner")
endif()

if(TARGET fmp_node_image)
  fmp_m7_image_tests(cortex_m7.node_image fmp_node_image node "fallback search")
endif()

# The no-heap check, both ways: a separate small project (tests/cross/no_heap_probe) built
# with the same toolchain and fmp_cortex_m_image(); see run_no_heap_probe.cmake.
foreach(probe clean malloc new)
  add_test(NAME cortex_m7.no_heap.${probe}
    COMMAND ${CMAKE_COMMAND}
            -DPROBE=${probe}
            -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/no_heap_probe
            -DBINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/no_heap_probe
            -DTOOLCHAIN=${CMAKE_TOOLCHAIN_FILE}
            -DPLATFORM_DIR=${FMP_CORTEX_M_DIR}
            -DFIRMWARE_INCLUDE=${PROJECT_SOURCE_DIR}/firmware/include
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_no_heap_probe.cmake)
  set_tests_properties(cortex_m7.no_heap.${probe} PROPERTIES TIMEOUT 120 LABELS "cross"
    RESOURCE_LOCK no_heap_probe)
endforeach()
