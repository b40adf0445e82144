fmp_add_test(test_codegen SOURCES test_codegen.cpp LIBS fmp::codegen)
