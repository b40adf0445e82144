fmp_add_test(test_aslip SOURCES test_aslip.cpp LIBS fmp::sim)
fmp_add_test(test_aslip_cli SOURCES test_aslip_cli.cpp LIBS fmp::common)
add_dependencies(test_aslip_cli aslip)
