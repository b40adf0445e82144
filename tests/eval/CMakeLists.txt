fmp_add_test(test_eval SOURCES test_eval.cpp LIBS fmp::eval LABELS eval)
# The SQP iteration gate on the Table I tasks: numbers of the host Release build (label gate,
# which the sanitizer preset leaves out; it is not built there).
if(NOT FMP_SANITIZE)
  fmp_add_test(test_iteration_gate SOURCES test_iteration_gate.cpp LIBS fmp::eval LABELS eval gate)
endif()

# The Hock-Schittkowski transcriptions of tests/sqp checked against Ipopt (when it is found):
# a check of test data, so not repeated under the sanitizers (whose build runs the solver on
# the same transcriptions, tests/sqp).
find_package(PkgConfig QUIET)
if(FMP_WITH_IPOPT AND PKG_CONFIG_FOUND AND NOT FMP_SANITIZE)
  pkg_check_modules(FMP_HS_IPOPT QUIET IMPORTED_TARGET ipopt)
  if(FMP_HS_IPOPT_FOUND)
    fmp_add_test(test_hs_ipopt SOURCES test_hs_ipopt.cpp LIBS fmp::firmware PkgConfig::FMP_HS_IPOPT LABELS eval sqp)
  endif()
endif()
