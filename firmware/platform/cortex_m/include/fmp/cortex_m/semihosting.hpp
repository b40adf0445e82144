// Arm semihosting (AArch32, `bkpt 0xab`): text output, the command line and the exit status
// of a bare-metal image run under QEMU (-semihosting-config enable=on,target=native) or a
// debugger. Without a semihosting host, `bkpt` faults: semihosting is for test images only.
#pragma once
#include <cstddef>
#include <cstdint>

namespace fmp::cortex_m::semihosting {

enum class Op : std::uint32_t {
  write0 = 0x04,         // SYS_WRITE0: r1 -> NUL-terminated string
  get_cmdline = 0x15,    // SYS_GET_CMDLINE: r1 -> {char* buf, int len}
  exit = 0x18,           // SYS_EXIT: r1 = reason (AArch32: no status code)
  exit_extended = 0x20,  // SYS_EXIT_EXTENDED: r1 -> {reason, status}
};

// ADP_Stopped_ApplicationExit / ADP_Stopped_RunTimeErrorUnknown.
constexpr std::uint32_t kApplicationExit = 0x20026;
constexpr std::uint32_t kRunTimeErrorUnknown = 0x20023;

inline std::uint32_t call(Op op, const void* arg) noexcept {
  std::uint32_t result;
  __asm__ volatile(
      "mov r0, %1\n\t"
      "mov r1, %2\n\t"
      "bkpt 0xab\n\t"
      "mov %0, r0"
      : "=r"(result)
      : "r"(static_cast<std::uint32_t>(op)), "r"(arg)
      : "r0", "r1", "memory");
  return result;
}

inline void write0(const char* text) noexcept { call(Op::write0, text); }

// The command line given to the host (QEMU: the arg= items of -semihosting-config, joined by
// spaces). Returns false if the host has none or it does not fit.
inline bool get_cmdline(char* buf, std::size_t len) noexcept {
  struct Block {
    char* buf;
    std::uint32_t len;
  } block{buf, static_cast<std::uint32_t>(len)};
  if (len == 0) return false;
  buf[0] = '\0';
  return call(Op::get_cmdline, &block) == 0;
}

// Ends the run with `status` as the host process's exit status (QEMU exits with it).
[[noreturn]] inline void exit(int status) noexcept {
  const std::uint32_t block[2] = {kApplicationExit, static_cast<std::uint32_t>(status)};
  call(Op::exit_extended, block);
  // Host without SYS_EXIT_EXTENDED: only success / failure.
  const std::uintptr_t reason = status == 0 ? kApplicationExit : kRunTimeErrorUnknown;
  call(Op::exit, reinterpret_cast<const void*>(reason));
  for (;;) {
    __asm__ volatile("wfi");
  }
}

}  // namespace fmp::cortex_m::semihosting
