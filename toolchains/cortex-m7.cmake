# Cross toolchain: Arm Cortex-M7 with the double-precision FPU (fpv5-d16), bare metal,
# Debian's gcc-arm-none-eabi + newlib (nano). Images for the QEMU mps2-an500 board are built
# by firmware/platform/cortex_m (startup, linker script, no-heap check, semihosting).
#
#   cmake --preset cortex-m7 && cmake --build --preset cortex-m7 && ctest --preset cortex-m7
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m7)

set(FMP_CROSS_TRIPLE arm-none-eabi)
set(CMAKE_C_COMPILER ${FMP_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${FMP_CROSS_TRIPLE}-g++)
set(CMAKE_ASM_COMPILER ${FMP_CROSS_TRIPLE}-gcc)
set(CMAKE_OBJCOPY ${FMP_CROSS_TRIPLE}-objcopy CACHE FILEPATH "objcopy")
set(CMAKE_SIZE ${FMP_CROSS_TRIPLE}-size CACHE FILEPATH "size")
set(CMAKE_NM ${FMP_CROSS_TRIPLE}-nm CACHE FILEPATH "nm")

# No hosted C library to link a test program against: compiler checks build a static library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Cortex-M7, FPv5 double-precision FPU with 16 D registers, hard-float ABI, Thumb-2.
set(FMP_CM7_CPU_FLAGS "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb")
# Section per function/object so --gc-sections drops everything unused. -fno-math-errno:
# nothing reads errno on bare metal; without it every sqrt/sqrtf is the VSQRT instruction
# plus a compare and a call into newlib's sqrtf/sqrt (and errno) for the domain-error path.
# (Results are unchanged: VSQRT is correctly rounded either way.)
set(_fmp_common "${FMP_CM7_CPU_FLAGS} -ffunction-sections -fdata-sections -fno-math-errno")
set(CMAKE_C_FLAGS_INIT "${_fmp_common}")
set(CMAKE_ASM_FLAGS_INIT "${FMP_CM7_CPU_FLAGS}")
# No exceptions, no RTTI; no thread-safe statics (single core, no RTOS: no __cxa_guard_*).
set(CMAKE_CXX_FLAGS_INIT "${_fmp_common} -fno-exceptions -fno-rtti -fno-threadsafe-statics")
# newlib-nano; unused sections collected. The startup code, linker script and the no-heap
# check are added per image by fmp_cortex_m_image() (firmware/platform/cortex_m).
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=nano.specs -Wl,--gc-sections")

# Run bare-metal images with `add_test(NAME x COMMAND <image target>)`: QEMU's Cortex-M7
# board model, semihosting for output and the exit status (the image path follows -kernel).
set(CMAKE_CROSSCOMPILING_EMULATOR
    qemu-system-arm;-M;mps2-an500;-nographic;-monitor;none;-serial;none;-semihosting-config;enable=on,target=native;-kernel)

# Only the toolchain's own libraries/headers; programs from the host.
set(CMAKE_FIND_ROOT_PATH /usr/lib/${FMP_CROSS_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# Eigen is header-only and architecture-independent: the host's copy, by explicit config dir.
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen3 (header-only, arch-independent)")
