// Instruction counting on the QEMU Cortex-M board model.
//
// QEMU is not cycle-accurate. Under `-icount shift=S` its virtual clock advances exactly
// 2^S ns per guest instruction, and the timers follow the virtual clock. A timer clocked at
// 25 MHz (one tick per 40 ns; mps2-an500's SYSCLK, which drives both SysTick with
// CLKSOURCE = 1 and the CMSDK APB timers) then counts instructions:
// instructions = ticks * 40 / 2^S. With S = 3 that is exactly 5 instructions per tick;
// with S = 0 it is 40 per tick.
//   SysTickCounter     architectural (every M7), 24 bits: 8.4e7 instructions at S = 3
//   CmsdkTimerCounter  the board's APB TIMER0 (0x40000000), 32 bits: 2.1e10 at S = 3;
//                      what the self-test uses (a cold planner solve exceeds 2^24 ticks)
// These are INSTRUCTIONS, not cycles of a real M7 (which is dual-issue, with caches and
// flash wait states). On hardware, use DWT->CYCCNT instead: QEMU 7.2 does not implement the
// DWT cycle counter (it does not count; checked by the self-test). Without -icount the
// counts follow host wall-clock time and mean nothing.
#pragma once
#include <cstdint>

namespace fmp::cortex_m {

struct SysTickRegs {
  std::uint32_t csr;    // 0xE000E010 control and status
  std::uint32_t rvr;    // reload value
  std::uint32_t cvr;    // current value (down counter)
  std::uint32_t calib;  // calibration
};

class SysTickCounter {
 public:
  static constexpr std::uint32_t kMask = 0x00FFFFFFu;
  static constexpr std::uint32_t kEnable = 1u << 0;
  static constexpr std::uint32_t kClkSourceCpu = 1u << 2;
  static constexpr std::uint32_t kCountFlag = 1u << 16;

  // Free-running at the processor clock, no interrupt.
  static void enable() noexcept {
    regs().csr = 0;
    regs().rvr = kMask;
    regs().cvr = 0;
    regs().csr = kEnable | kClkSourceCpu;
  }

  struct Span {
    std::uint32_t ticks;
    // Longer than one 2^24-tick period: ticks is not valid. Best effort only: after several
    // wraps end may be > start again and the span aliases silently (a cold N = 4 planner solve
    // did). Use for spans well below 2^24 ticks; CmsdkTimerCounter for anything longer.
    bool overflow;
  };

  // Ticks spent in f() (plus a few instructions of the reads themselves).
  template <typename F>
  static Span measure(F&& f) noexcept {
    static_cast<void>(regs().csr);  // reading clears COUNTFLAG
    const std::uint32_t start = regs().cvr;
    f();
    const std::uint32_t end = regs().cvr;
    const bool wrapped = (regs().csr & kCountFlag) != 0;
    // A down counter: end > start only after a wrap; a wrap with end <= start is > 1 period.
    const bool overflow = wrapped && end <= start;
    return Span{(start - end) & kMask, overflow};
  }

 private:
  static volatile SysTickRegs& regs() noexcept {
    return *reinterpret_cast<volatile SysTickRegs*>(0xE000E010u);
  }
};

// CMSDK APB timer 0 of the MPS2 boards: a 32-bit down counter at PCLK (25 MHz in QEMU).
struct CmsdkTimerRegs {
  std::uint32_t ctrl;       // 0x00: bit 0 enable
  std::uint32_t value;      // 0x04: current value
  std::uint32_t reload;     // 0x08
  std::uint32_t intstatus;  // 0x0C: bit 0 set when the counter reached 0; write 1 to clear
};

class CmsdkTimerCounter {
 public:
  struct Span {
    std::uint32_t ticks;
    bool overflow;  // longer than one 2^32-tick period: ticks is not valid
  };

  static void enable() noexcept {
    regs().ctrl = 0;
    regs().reload = 0xFFFFFFFFu;
    regs().value = 0xFFFFFFFFu;
    regs().intstatus = 1u;
    regs().ctrl = 1u;
  }

  static std::uint32_t value() noexcept { return regs().value; }

  template <typename F>
  static Span measure(F&& f) noexcept {
    regs().intstatus = 1u;  // clear "reached zero"
    const std::uint32_t start = regs().value;
    f();
    const std::uint32_t end = regs().value;
    const bool wrapped = (regs().intstatus & 1u) != 0;
    return Span{start - end, wrapped && end <= start};
  }

 private:
  static volatile CmsdkTimerRegs& regs() noexcept {
    return *reinterpret_cast<volatile CmsdkTimerRegs*>(0x40000000u);
  }
};

// TIMER0 as a clock for the firmware's time budgets (`std::uint64_t now_us() const`): under
// `-icount shift=S` it returns instructions, so a budget given in its units is an instruction
// budget. TIMER0 must run (CmsdkTimerCounter::enable()). Widened to 64 bits by polling, exact
// while consecutive reads are less than one 2^32-tick period (about 2e10 instructions) apart.
class InstructionClock {
 public:
  explicit InstructionClock(int icount_shift) noexcept : shift_(icount_shift) {}
  std::uint64_t now_us() const noexcept {
    const std::uint32_t v = CmsdkTimerCounter::value();
    if (!started_) {
      last_ = v;
      started_ = true;
    }
    ticks_ += static_cast<std::uint32_t>(last_ - v);  // a down counter; unsigned across a wrap
    last_ = v;
    return (ticks_ * 40u) >> shift_;
  }

 private:
  int shift_;
  mutable std::uint32_t last_ = 0;
  mutable std::uint64_t ticks_ = 0;
  mutable bool started_ = false;
};

// The DWT cycle counter (real hardware); returns false if it does not count (QEMU).
inline bool dwt_cycle_counter_works() noexcept {
  auto* demcr = reinterpret_cast<volatile std::uint32_t*>(0xE000EDFCu);
  auto* dwt_ctrl = reinterpret_cast<volatile std::uint32_t*>(0xE0001000u);
  auto* dwt_cyccnt = reinterpret_cast<volatile std::uint32_t*>(0xE0001004u);
  *demcr = *demcr | (1u << 24);  // TRCENA
  *dwt_cyccnt = 0;
  *dwt_ctrl = *dwt_ctrl | 1u;    // CYCCNTENA
  const std::uint32_t a = *dwt_cyccnt;
  for (int i = 0; i < 100; ++i) __asm__ volatile("nop");
  const std::uint32_t b = *dwt_cyccnt;
  return b != a;
}

}  // namespace fmp::cortex_m
