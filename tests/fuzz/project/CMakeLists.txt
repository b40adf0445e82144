# The libFuzzer harnesses: a project of its own, because it must be built by clang
# (-fsanitize=fuzzer) while the main build uses GCC. scripts/fuzz.sh configures it with
# -DCMAKE_CXX_COMPILER=clang++ into build/fuzz.
cmake_minimum_required(VERSION 3.20)
project(fmp_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "The fuzz harnesses need clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
get_filename_component(FMP_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../../.." ABSOLUTE)
set(FUZZ_DIR "${CMAKE_CURRENT_SOURCE_DIR}/..")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# -O1 -g: the sanitizers' usual trade-off (readable stacks, still fast enough); no NDEBUG, so
# asserts (Eigen's bounds checks included) stay on. Every UB report is fatal.
set(FUZZ_SANITIZERS address,undefined)
set(FUZZ_COMMON_FLAGS -g -fno-omit-frame-pointer -fno-sanitize-recover=all)

# The code under test: coverage instrumentation without libFuzzer's main().
add_library(fuzz_instrumented INTERFACE)
target_compile_options(fuzz_instrumented INTERFACE ${FUZZ_COMMON_FLAGS}
                       -fsanitize=fuzzer-no-link,${FUZZ_SANITIZERS}
                       -fsanitize-coverage-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/coverage_ignorelist.txt)
target_compile_definitions(fuzz_instrumented INTERFACE EIGEN_MPL2_ONLY)
target_include_directories(fuzz_instrumented INTERFACE
  ${FMP_ROOT}/firmware/include ${FMP_ROOT}/firmware/models ${FMP_ROOT}/host_tools ${FUZZ_DIR})
target_link_libraries(fuzz_instrumented INTERFACE Eigen3::Eigen)

# The host readers, compiled from their sources here (the main build's targets are GCC's). The
# robot reader's compiled-in default is generated as in the main build.
file(READ ${FMP_ROOT}/robots/aslip-paper.json FMP_BUILTIN_ROBOT_JSON)
set(FMP_BUILTIN_ROBOT_FILE aslip-paper.json)
configure_file(${FMP_ROOT}/host_tools/robot/builtin_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_text.cpp @ONLY)
add_library(fuzz_host_readers STATIC
  ${FMP_ROOT}/host_tools/common/csv.cpp
  ${FMP_ROOT}/host_tools/qp_io/qp_io.cpp
  ${FMP_ROOT}/host_tools/data/npy.cpp
  ${FMP_ROOT}/host_tools/train/model.cpp
  ${FMP_ROOT}/host_tools/robot/description.cpp
  ${FMP_ROOT}/host_tools/sim/aslip.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_text.cpp)
target_link_libraries(fuzz_host_readers PUBLIC fuzz_instrumented)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(fuzz_host_readers PUBLIC nlohmann_json::nlohmann_json)
target_compile_options(fuzz_host_readers PRIVATE -O1)

find_package(Threads REQUIRED)

# fuzz_<name> from tests/fuzz/fuzz_<name>.cpp, at -O1 unless OPT says otherwise.
function(fmp_add_fuzzer name)
  cmake_parse_arguments(F "" "OPT" "" ${ARGN})
  if(NOT F_OPT)
    set(F_OPT -O1)
  endif()
  add_executable(${name} ${FUZZ_DIR}/${name}.cpp)
  target_compile_options(${name} PRIVATE ${F_OPT})
  target_link_libraries(${name} PRIVATE fuzz_host_readers Threads::Threads)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,${FUZZ_SANITIZERS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${FUZZ_SANITIZERS})
endfunction()

fmp_add_fuzzer(fuzz_can_decode)
# -O2: halves the time of the node's MLP evaluations under the sanitizers (a fallback search:
# 4 -> 2 ms) and compiles no slower than -O1. The node is firmware: no heap inside Eigen (as
# fmp::firmware_strict).
fmp_add_fuzzer(fuzz_node OPT -O2)
target_compile_definitions(fuzz_node PRIVATE EIGEN_NO_MALLOC)
fmp_add_fuzzer(fuzz_csv)
fmp_add_fuzzer(fuzz_qp_file)
fmp_add_fuzzer(fuzz_model_file)
fmp_add_fuzzer(fuzz_npy)
fmp_add_fuzzer(fuzz_robot)
