# The whole Hock-Schittkowski set instantiates the SQP 58 times (29 shapes, two precisions; four
# parts of one to three minutes each); the sanitizer and aarch64 presets run one problem per
# shape class instead (hs_shapes.cpp).
option(FMP_HS_FULL_SET "Run the SQP tests on the whole Hock-Schittkowski set" ON)
if(FMP_HS_FULL_SET)
  set(fmp_hs_sources hs_part0.cpp hs_part1.cpp hs_part2.cpp hs_part3.cpp)
else()
  set(fmp_hs_sources hs_shapes.cpp)
endif()
fmp_add_test(test_sqp SOURCES test_sqp_hs.cpp ${fmp_hs_sources} test_sqp_api.cpp LIBS fmp::firmware_strict LABELS sqp)
target_compile_definitions(test_sqp PRIVATE FMP_HS_FULL_SET=$<BOOL:${FMP_HS_FULL_SET}>)
