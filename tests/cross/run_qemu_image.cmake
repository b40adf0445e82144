# Runs a bare-metal image under qemu-system-arm and checks it (used by cortex_m_tests.cmake):
#   -DQEMU=<qemu-system-arm;args...> -DIMAGE=<elf> [-DSEMIHOSTING_ARGS=a,b] -DREQUIRE=<regex>
#   -DLOG=<file> [-DTIMEOUT=<s>]
# Passes when QEMU exits 0 (the image's status), the output matches REQUIRE and contains no
# FAIL / FATAL line. The output is kept in LOG (the size report reads the stack mark there).
if(NOT TIMEOUT)
  set(TIMEOUT 60)
endif()
set(semi "enable=on,target=native,arg=${IMAGE}")
if(SEMIHOSTING_ARGS)
  string(REPLACE "," ",arg=" extra "${SEMIHOSTING_ARGS}")
  string(APPEND semi ",arg=${extra}")
endif()
string(REPLACE "|" ";" QEMU "${QEMU}")
string(TIMESTAMP t0 "%s")
execute_process(COMMAND ${QEMU} -semihosting-config ${semi} -kernel ${IMAGE}
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc TIMEOUT ${TIMEOUT})
string(TIMESTAMP t1 "%s")
math(EXPR secs "${t1} - ${t0}")
# QEMU writes semihosting output to stderr (target=native without a chardev).
set(out "${out}${err}")
message("${out}")
message("qemu exit status ${rc}, ~${secs} s")
if(LOG)
  file(WRITE ${LOG} "${out}")
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "image exited with status ${rc}")
endif()
if(out MATCHES "(^|\n)(FAIL|FATAL|  FAIL)")
  message(FATAL_ERROR "a check failed")
endif()
if(REQUIRE AND NOT out MATCHES "${REQUIRE}")
  message(FATAL_ERROR "output does not match: ${REQUIRE}")
endif()
