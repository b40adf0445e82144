fmp_add_test(test_qp SOURCES test_qp_files.cpp test_qp_random.cpp test_qp_api.cpp
             LIBS fmp::firmware_strict LABELS qp)
target_link_libraries(test_qp PRIVATE fmp::qp_io)
fmp_add_test(test_qp_io SOURCES test_qp_io.cpp LIBS fmp::qp_io LABELS qp)
