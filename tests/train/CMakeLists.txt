fmp_add_test(test_train SOURCES test_train.cpp LIBS fmp::train)
