fmp_add_test(test_csv SOURCES test_csv.cpp LIBS fmp::common)
