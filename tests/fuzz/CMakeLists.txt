# The libFuzzer harnesses need clang, so they are a project of their own (project/), built and
# run by scripts/fuzz.sh into build/fuzz. This (GCC) build only registers its smoke run:
# a fixed set of inputs per target (--smoke). Not in cross builds (host code), sanitizer builds (the harnesses carry their
# own sanitizers) or firmware-only builds (the harnesses read host_tools sources).
if(CMAKE_CROSSCOMPILING OR FMP_SANITIZE OR NOT FMP_BUILD_HOST_TOOLS)
  return()
endif()

find_program(FMP_CLANGXX clang++)
if(NOT FMP_CLANGXX)
  message(STATUS "tests/fuzz: no clang++, fuzz_smoke not registered")
  return()
endif()
# The libFuzzer runtime lives in clang's resource directory (Debian: libfuzzer-14-dev).
execute_process(COMMAND ${FMP_CLANGXX} -print-resource-dir
                OUTPUT_VARIABLE fmp_clang_resource_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE fmp_clang_rc ERROR_QUIET)
set(fmp_fuzzer_runtime "")
if(fmp_clang_rc EQUAL 0)
  file(GLOB fmp_fuzzer_runtime "${fmp_clang_resource_dir}/lib/*/libclang_rt.fuzzer*.a"
       "${fmp_clang_resource_dir}/lib/*/*/libclang_rt.fuzzer.a")
endif()
if(NOT fmp_fuzzer_runtime)
  message(STATUS "tests/fuzz: no libFuzzer runtime for ${FMP_CLANGXX}, fuzz_smoke not registered")
  return()
endif()

find_program(FMP_BASH bash REQUIRED)
add_test(NAME fuzz_smoke COMMAND ${FMP_BASH} scripts/fuzz.sh --smoke
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The first run compiles the harnesses with two jobs: PROCESSORS 2 gives it both slots of a
# `ctest -j2`, and COST starts it first instead of last.
set_tests_properties(fuzz_smoke PROPERTIES LABELS fuzz TIMEOUT 900 PROCESSORS 2 COST 60)
