fmp_add_test(test_sqp SOURCES test_sqp_hs.cpp test_sqp_api.cpp LIBS fmp::firmware_strict LABELS sqp)
