# Cross toolchain: 64-bit Arm Linux (the hopper's onboard computer: a Cortex-A72/A53-class
# single-board computer), Debian's g++-aarch64-linux-gnu. Tests run under qemu-aarch64.
#
#   cmake --preset aarch64 && cmake --build --preset aarch64 && ctest --preset aarch64
#
# Tuning: -march=armv8-a -mtune=cortex-a72 (override with FMP_AARCH64_ARCH_FLAGS).
#   The ISA baseline is plain Armv8.0-A, which every 64-bit Arm Linux board runs (A53, A55,
#   A72, A76, ...), so one binary serves a Raspberry Pi 3 (A53) as well as a Pi 4 (A72);
#   the planner uses nothing beyond Armv8.0 (AdvSIMD/NEON is part of the baseline and Eigen
#   uses it). Scheduling is tuned for the A72, the faster board we expect to fly; tuning
#   never changes results or compatibility. For an A53-only board use
#   -DFMP_AARCH64_ARCH_FLAGS="-mcpu=cortex-a53".
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(FMP_CROSS_TRIPLE aarch64-linux-gnu)
set(FMP_CROSS_SYSROOT /usr/${FMP_CROSS_TRIPLE})  # Debian's multiarch cross "sysroot"

set(CMAKE_C_COMPILER ${FMP_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${FMP_CROSS_TRIPLE}-g++)

set(FMP_AARCH64_ARCH_FLAGS "-march=armv8-a -mtune=cortex-a72" CACHE STRING
    "Target CPU flags for the aarch64 build")
set(CMAKE_C_FLAGS_INIT "${FMP_AARCH64_ARCH_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${FMP_AARCH64_ARCH_FLAGS}")

# ctest (and Catch2's catch_discover_tests, at build time) run the cross-built executables
# through user-mode QEMU, with the aarch64 glibc/libstdc++ of the cross packages as prefix.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64;-L;${FMP_CROSS_SYSROOT})

# Libraries and headers come only from the aarch64 prefix, programs from the host: no x86
# library or config package can leak into the link.
set(CMAKE_FIND_ROOT_PATH ${FMP_CROSS_SYSROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# The two exceptions: Eigen and Catch2 are header-only and architecture-independent, so the
# host's copies in /usr/include are the right ones. They are found through their config
# files by explicit <Pkg>_DIR (explicit _DIR paths are not re-rooted), never by searching
# host prefixes. Catch2's own config would put the whole of /usr/include on the include
# path (host glibc headers ahead of the aarch64 ones), so Catch2 goes through a small shim
# (toolchains/cross-pkgs/Catch2Config.cmake) that exposes only the catch2/ directory.
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen3 (header-only, arch-independent)")
set(Catch2_DIR ${CMAKE_CURRENT_LIST_DIR}/cross-pkgs CACHE PATH
    "Catch2 shim (header-only, arch-independent)")
